#pragma once
// HOTA for the AB3DMOT-style protocols (KITTI, V2X-Seq-SPD): the protocol's frames turned into
// HotaFrames after removing what the protocol ignores, then TrackEval's HOTA (eval/hota.hpp).
//   * ignored GT (truncated, occluded, neighbouring class) are removed;
//   * a prediction is removed when the per-frame matching of the unfiltered pass (minimum cost on
//     1 − IoU, pairs below the IoU threshold gated) pairs it with an ignored GT, or when it stays
//     unmatched and is ignorable (DontCare region, ≤ min height, neighbouring class);
//   * all remaining predictions take part whatever their score (HOTA has no score threshold);
//   * similarity = 3D IoU clipped to [0, 1]; ids are renumbered densely per sequence.
#include <string>
#include <vector>

#include "nova/eval/clear_mot.hpp"
#include "nova/eval/hota.hpp"

namespace nova {

std::vector<std::vector<HotaFrame>> clear_mot_hota_frames(const std::vector<ClearMotSequence>& sequences,
                                                          double iou_threshold);
// The same for one sequence.
std::vector<HotaFrame> clear_mot_hota_sequence(const ClearMotSequence& sequence, double iou_threshold);

// One class's evaluation under an AB3DMOT-style protocol (KITTI, V2X-Seq-SPD).
struct ClassEvaluation {
  std::string cls;                           // canonical label, "car", …
  ClearMotResult result;                     // over all sequences
  std::vector<ClearMotResult> per_sequence;  // in sequence order (empty unless per_sequence)
  HotaResult hota;                           // when hota
  std::vector<HotaResult> per_sequence_hota;
  long num_predictions = 0;                  // result rows loaded for this class
};

// Runs the CLEAR-MOT sweep (and HOTA) over one class's prepared sequences.
ClassEvaluation evaluate_class_sequences(std::string cls, std::vector<ClearMotSequence> sequences,
                                         const ClearMotOptions& options, bool hota, bool per_sequence);

}  // namespace nova
