#pragma once
// OracleScorer — association decided by ground-truth identity, to measure the headroom of any
// associator on the same detections: p = 1 when the candidate and the track's last detection are
// tied to the same ground-truth object (Detection::gt_id, track/gt_matching.hpp), else 0. Untied
// detections (gt_id −1, clutter) never continue a track; they start tracks of their own under the
// same lifecycle. Motion, gating, the lifecycle and the reported box are the tracker's; `nova track
// --scorer oracle` runs it with the kinematic scorer's settings, so the two differ in the decision
// alone.
//
// The caller ties the sequences to ground truth before tracking (ScorerSetup::gt_tie).
#include "nova/track/pair_scorer.hpp"

namespace nova {

class OracleScorer : public PairScorer {
 public:
  std::string name() const override { return "oracle"; }
  void score(const ScoreRequest& request, PairScores& scores) override;
  // p is 0 or 1, so any threshold inside (0, 1] separates them.
  std::optional<double> yes_threshold(const std::string&) const override { return 0.5; }
};

}  // namespace nova
