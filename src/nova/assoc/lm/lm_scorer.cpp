#include "nova/assoc/lm/lm_scorer.hpp"

#include "nova/core/error.hpp"

namespace nova {

LmScorer::LmScorer(std::shared_ptr<model::NovaLm> model, ClassSplit split, model::ScorerOptions options)
    : LmScorer(std::vector<std::shared_ptr<model::NovaLm>>{std::move(model)}, std::move(split), options) {}

LmScorer::LmScorer(const std::vector<std::shared_ptr<model::NovaLm>>& members, ClassSplit split,
                   model::ScorerOptions options) {
  if (members.empty()) throw Error("LmScorer: no model");
  for (const auto& m : members) engines_.push_back(std::make_unique<model::LmPairEngine>(m, split, options));
}

void LmScorer::score(const ScoreRequest& req, PairScores& scores) {
  const int rows = static_cast<int>(req.tracks.size()), cols = static_cast<int>(req.detections.size());
  histories_.clear();
  pairs_.clear();
  for (int r = 0; r < rows; ++r) {
    histories_.emplace_back(req.tracks[r]->history);
    for (int c = 0; c < cols; ++c)
      if (!req.gate || req.gate->at(r, c)) pairs_.push_back({r, c});
  }
  if (pairs_.empty()) return;
  engines_.front()->score_batch(histories_, req.detections, pairs_, p_);
  if (engines_.size() > 1) {
    for (size_t k = 1; k < engines_.size(); ++k) {
      engines_[k]->score_batch(histories_, req.detections, pairs_, member_p_);
      for (size_t i = 0; i < p_.size(); ++i) p_[i] += member_p_[i];
    }
    const float inv = 1.0f / static_cast<float>(engines_.size());
    for (float& v : p_) v *= inv;
  }
  for (size_t i = 0; i < pairs_.size(); ++i) scores.set(pairs_[i].history, pairs_[i].candidate, p_[i]);
}

}  // namespace nova
