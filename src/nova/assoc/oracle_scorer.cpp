#include "nova/assoc/oracle_scorer.hpp"

namespace nova {

void OracleScorer::score(const ScoreRequest& req, PairScores& scores) {
  for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r) {
    const int identity = req.tracks[r]->last.gt_id;
    for (int c = 0; c < static_cast<int>(req.detections.size()); ++c) {
      if (!req.gate->at(r, c)) continue;
      const int candidate = req.detections[c].gt_id;
      scores.set(r, c, identity >= 0 && candidate == identity ? 1.0f : 0.0f);
    }
  }
}

}  // namespace nova
