#include "nova/assoc/oracle_scorer.hpp"

#include "nova/core/error.hpp"

namespace nova {

namespace {
PairScorer& checked(const std::unique_ptr<PairScorer>& p) {
  if (!p) throw Error("OracleScorer: needs a scorer for motion and reporting");
  return *p;
}
}  // namespace

OracleScorer::OracleScorer(std::unique_ptr<PairScorer> motion)
    : ForwardingScorer(checked(motion)), motion_(std::move(motion)) {}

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
