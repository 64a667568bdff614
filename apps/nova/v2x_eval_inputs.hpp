#pragma once
// The V2X-Seq-SPD evaluation inputs as `nova eval --protocol v2x` and `nova viz --protocol v2x`
// read them: ground truth without detections, and results as `nova track --dataset v2x` writes them.
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/tracking_result.hpp"
#include "nova/data/v2x_dataset.hpp"

namespace nova::cli {

// RESULTS/<sequence_id>/<frame_id>.json, label objects with "track_id" and "score". A missing
// frame file has no predictions; a missing sequence folder adds a note.
SequenceResult read_v2x_result_sequence(const std::string& dir, const V2xSequence& gt, const ClassSplit& split,
                                        std::vector<std::string>& notes);
std::vector<SequenceResult> read_v2x_results(const std::string& dir, const std::vector<V2xSequence>& gt,
                                             const ClassSplit& split, std::vector<std::string>& notes);

// data_info.json grouped by sequence (frames ordered by point-cloud timestamp, then frame id, as
// the V2X reader orders them) and the label files: found (each must exist) by the index, read a
// sequence at a time (nova eval streams) or all at once.
struct V2xGroundTruthFiles {
  std::string name;
  std::vector<V2xFrameInfo> frames;
  std::vector<std::string> label_paths;  // per frame
};
std::vector<V2xGroundTruthFiles> index_v2x_ground_truth(const std::string& dir);
V2xSequence read_v2x_ground_truth_sequence(const V2xGroundTruthFiles& files, const ClassSplit& split);
std::vector<V2xSequence> read_v2x_ground_truth(const std::string& dir, const ClassSplit& split);

}  // namespace nova::cli
