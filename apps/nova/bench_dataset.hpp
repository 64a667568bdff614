#pragma once
// The detections of a dataset, read once for a tracking benchmark (labels not needed), with the
// frame and detection counts the benchmarks print.
#include <string>
#include <vector>

#include "nova/data/dataset_format.hpp"
#include "nova/data/preset.hpp"

namespace nova::cli {

struct BenchDataset {
  std::vector<Sequence> sequences;
  long frames = 0, detections = 0;
  double detections_per_frame() const { return frames ? static_cast<double>(detections) / frames : 0.0; }
};

// Reads `data_dir` in the preset's dataset format with `detector`'s detections; throws nova::Error
// naming the file and line on bad input.
BenchDataset read_bench_dataset(const DatasetPreset& preset, const std::string& data_dir, const std::string& detector);

}  // namespace nova::cli
