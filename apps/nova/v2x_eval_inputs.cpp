#include "v2x_eval_inputs.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "nova/core/error.hpp"

namespace nova::cli {
namespace fs = std::filesystem;

// V2X results as `nova track --dataset v2x` writes them: RESULTS/<sequence_id>/<frame_id>.json,
// label objects with "track_id" and "score". A missing frame file has no predictions.
SequenceResult read_v2x_result_sequence(const std::string& dir, const V2xSequence& g, const ClassSplit& split,
                                        std::vector<std::string>& notes) {
  SequenceResult r;
  r.name = g.sequence.name;
  r.frames.resize(g.frames.size());
  if (!fs::is_directory(fs::path(dir) / r.name))
    notes.push_back("sequence " + r.name + ": no result folder " + (fs::path(dir) / r.name).string() +
                    " (evaluated as a sequence without predictions)");
  std::map<std::string, int> named_ids;
  for (size_t t = 0; t < g.frames.size(); ++t) {
    const std::string path = (fs::path(dir) / r.name / (g.frames[t].frame_id + ".json")).string();
    if (!fs::exists(path)) continue;
    const auto ids = read_v2x_labels(path, split, static_cast<int>(t), named_ids);
    const auto dets = read_v2x_detections(path, split, static_cast<int>(t));
    for (size_t k = 0; k < dets.size() && k < ids.size(); ++k) r.frames[t].push_back({ids[k].track_id, dets[k]});
  }
  return r;
}

std::vector<SequenceResult> read_v2x_results(const std::string& dir, const std::vector<V2xSequence>& gt,
                                             const ClassSplit& split, std::vector<std::string>& notes) {
  std::vector<SequenceResult> out;
  for (const auto& g : gt) out.push_back(read_v2x_result_sequence(dir, g, split, notes));
  return out;
}

std::vector<V2xGroundTruthFiles> index_v2x_ground_truth(const std::string& dir) {
  const fs::path side(v2x_vehicle_side_dir(dir));
  const std::string info_path = (side / "data_info.json").string();
  auto info = read_v2x_data_info(info_path);
  if (info.empty()) throw Error(info_path + ": lists no frames");
  std::stable_sort(info.begin(), info.end(), [](const V2xFrameInfo& a, const V2xFrameInfo& b) {
    if (a.sequence_id != b.sequence_id) return a.sequence_id < b.sequence_id;
    if (a.pointcloud_timestamp != b.pointcloud_timestamp) return a.pointcloud_timestamp < b.pointcloud_timestamp;
    return a.frame_id < b.frame_id;
  });
  std::vector<V2xGroundTruthFiles> out;
  for (const auto& f : info) {
    if (out.empty() || out.back().name != f.sequence_id) {
      out.emplace_back();
      out.back().name = f.sequence_id;
    }
    const std::string rel = f.label_lidar_std_path.empty() ? "label/lidar/" + f.frame_id + ".json" : f.label_lidar_std_path;
    const std::string path = (side / rel).string();
    if (!fs::exists(path)) throw Error(info_path + ": frame " + f.frame_id + ": missing label file " + path);
    out.back().frames.push_back(f);
    out.back().label_paths.push_back(path);
  }
  return out;
}

V2xSequence read_v2x_ground_truth_sequence(const V2xGroundTruthFiles& files, const ClassSplit& split) {
  V2xSequence vs;
  vs.sequence.name = files.name;
  vs.sequence.has_gt = true;
  vs.frames = files.frames;
  std::map<std::string, int> named_ids;
  for (size_t t = 0; t < files.frames.size(); ++t) {
    vs.sequence.gt.push_back(read_v2x_labels(files.label_paths[t], split, static_cast<int>(t), named_ids));
    vs.sequence.frames.push_back(Frame{static_cast<int>(t), {}});
  }
  vs.sequence.num_frames = static_cast<int>(files.frames.size());
  return vs;
}

std::vector<V2xSequence> read_v2x_ground_truth(const std::string& dir, const ClassSplit& split) {
  std::vector<V2xSequence> out;
  for (const auto& f : index_v2x_ground_truth(dir)) out.push_back(read_v2x_ground_truth_sequence(f, split));
  return out;
}

}  // namespace nova::cli
