#include "nova/data/dataset_format.hpp"

#include <algorithm>

#include "nova/core/error.hpp"
#include "nova/data/kitti_format.hpp"
#include "nova/data/json_sequence.hpp"
#include "nova/data/nuscenes_format.hpp"
#include "nova/data/v2x_dataset.hpp"

namespace nova {

namespace {

// Results kept until commit, then written by the format's write_results.
class CollectingResultSink : public ResultSink {
 public:
  CollectingResultSink(DatasetFormat& format, std::string out_dir, std::string data_dir)
      : format_(format), out_dir_(std::move(out_dir)), data_dir_(std::move(data_dir)) {}
  void begin_sequence(const std::string& name) override { results_.push_back(SequenceResult{name, {}}); }
  void add_frame(const std::vector<TrackedObject>& objects) override { results_.back().frames.push_back(objects); }
  void end_sequence() override {}
  void commit() override { format_.write_results(out_dir_, data_dir_, results_); }

 private:
  DatasetFormat& format_;
  std::string out_dir_, data_dir_;
  std::vector<SequenceResult> results_;
};

}  // namespace

std::unique_ptr<SequenceSource> DatasetFormat::open(const std::string& dir, const DatasetPreset& preset,
                                                    const DatasetReadOptions& options) {
  return make_in_memory_source(read(dir, preset, options));
}

std::unique_ptr<ResultSink> DatasetFormat::result_sink(const std::string& out_dir, const std::string& data_dir) {
  return std::make_unique<CollectingResultSink>(*this, out_dir, data_dir);
}

const std::map<std::string, DatasetFormatFactory>& dataset_formats() {
  // Explicit list rather than self-registration: static registrars in a static library are
  // dropped by the linker when nothing references their object file.
  static const std::map<std::string, DatasetFormatFactory> r = {
      {"kitti", make_kitti_format},
      {"nuscenes", make_nuscenes_format},
      {"json", make_json_format},
      {"v2x", make_v2x_format},
  };
  return r;
}

std::unique_ptr<DatasetFormat> make_dataset_format(const std::string& name) {
  const auto& r = dataset_formats();
  auto it = r.find(name);
  if (it == r.end()) {
    std::string known;
    for (const auto& [n, f] : r) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown dataset format '" + name + "' (known: " + known + ")");
  }
  return it->second();
}

std::vector<std::string> split_name_list(const std::string& text, const std::string& where) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    if (item.empty()) throw Error(where + ": empty name in '" + text.substr(0, 200) + "'");
    if (std::find(out.begin(), out.end(), item) != out.end()) throw Error(where + ": '" + item + "' is listed twice");
    out.push_back(item);
    start = end + 1;
  }
  return out;
}

std::vector<Sequence> select_sequences(std::vector<Sequence> all, const std::vector<std::string>& names,
                                       const std::string& where) {
  for (const std::string& n : names)
    if (std::none_of(all.begin(), all.end(), [&](const Sequence& s) { return s.name == n; }))
      throw Error(where + ": sequence '" + n + "' is not in the dataset");
  std::vector<Sequence> out;
  for (Sequence& s : all)
    if (std::find(names.begin(), names.end(), s.name) != names.end()) out.push_back(std::move(s));
  return out;
}

}  // namespace nova
