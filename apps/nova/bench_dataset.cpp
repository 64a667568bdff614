#include "bench_dataset.hpp"

namespace nova::cli {

BenchDataset read_bench_dataset(const DatasetPreset& preset, const std::string& data_dir, const std::string& detector) {
  auto format = make_dataset_format(preset.dataset);
  DatasetReadOptions ro;
  ro.detector = detector;
  ro.load_labels = false;
  BenchDataset d;
  d.sequences = format->read(data_dir, preset, ro);
  for (const auto& s : d.sequences) {
    d.frames += static_cast<long>(s.frames.size());
    for (const auto& f : s.frames) d.detections += static_cast<long>(f.detections.size());
  }
  return d;
}

}  // namespace nova::cli
