#pragma once
// GT identity of detections — the training labels (docs/design.md §1.4, our rule — the release leaves
// it out) and the oracle scorer's input (assoc/oracle_scorer.hpp): per frame and class,
// detections are tied to ground-truth boxes by a Hungarian matching (3D IoU >= 0.25, or BEV
// centre distance <= 2 m for nuScenes-style presets); a matched detection inherits the GT track
// id in Detection::gt_id, unmatched ones keep −1 and serve as identity-less clutter negatives.
#include <vector>

#include "nova/data/detection.hpp"

namespace nova {

// How a detection is tied to a ground-truth box (per frame and class, Hungarian).
enum class MatchMetric {
  Iou3d,           // 3D IoU >= match_iou (KITTI, V2X)
  CentreDistance,  // BEV centre distance <= match_distance (nuScenes-style)
};

// How detections are tied to ground truth: the training labels' rule (train.match) and the
// oracle's (oracle:).
struct GtTie {
  MatchMetric metric = MatchMetric::Iou3d;
  double min_iou = 0.25;      // [IoU] for Iou3d
  double max_distance = 2.0;  // [m] for CentreDistance
  bool same_class = true;     // false: a detection ties to GT of any label (a flipped label stays the object)
};

struct MatchStats {
  long detections = 0;  // detections seen
  long matched = 0;     // detections given a gt_id
  long gt_boxes = 0;    // GT boxes with an identity (track_id >= 0) and a label
};

// One frame: sets dets[i].gt_id (−1 first) from `gt` (DontCare / id −1 / unlabelled rows never
// match). Cost = 1 − IoU (Iou3d) or the distance (CentreDistance); infeasible beyond the threshold.
// same_class: a detection ties only to GT of its own label (training labels); false ties across
// labels (the oracle of label-robust association: a car called "truck" is still that car).
MatchStats tie_frame_to_gt(std::vector<Detection>& dets, const std::vector<GtObject>& gt,
                           MatchMetric metric, double min_iou, double max_distance, bool same_class = true);

// Every frame of a sequence. Throws nova::Error "sequence NAME: no ground truth ..." when the
// sequence has none.
MatchStats tie_sequence_to_gt(Sequence& seq, MatchMetric metric, double min_iou, double max_distance,
                              bool same_class = true);
// Every sequence, by `tie` (throws nova::Error naming a sequence without ground truth).
void tie_sequences_to_gt(std::vector<Sequence>& sequences, const GtTie& tie);

}  // namespace nova
