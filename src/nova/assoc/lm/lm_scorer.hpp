#pragma once
// LmScorer — the NOVA language-model PairScorer for the tracker (docs/design.md §1.5 steps 1–2):
// the tracker gates first; every gated (track, detection) cell of the frame goes into one
// LmPairEngine::score_batch call (the fast path: one history row per track, shared header),
// and p_yes fills the cell. Cost and the yes-threshold rule stay with the tracker.
//
// Ensemble (ours, model_ensemble.hpp): given several models (trainings of one recipe that differ
// only in their seed), a cell's p_yes is the mean of the members' p_yes — the same questions asked
// of each member, so K members cost K times the LM time. One model is the method as published.
#include <memory>
#include <string>
#include <vector>

#include "nova/model/lm_pair_engine.hpp"
#include "nova/track/pair_scorer.hpp"

namespace nova {

class LmScorer : public PairScorer {
 public:
  LmScorer(std::shared_ptr<model::NovaLm> model, ClassSplit split, model::ScorerOptions options);
  // members: one model or more (an ensemble, p_yes averaged); at least one.
  LmScorer(const std::vector<std::shared_ptr<model::NovaLm>>& members, ClassSplit split, model::ScorerOptions options);
  std::string name() const override { return "lm"; }
  void score(const ScoreRequest& request, PairScores& scores) override;
  model::LmPairEngine& engine() { return *engines_.front(); }  // the first member's
  int members() const { return static_cast<int>(engines_.size()); }

 private:
  std::vector<std::unique_ptr<model::LmPairEngine>> engines_;
  std::vector<std::span<const Detection>> histories_;
  std::vector<model::PairRef> pairs_;
  std::vector<float> p_, member_p_;  // [pairs]
};

}  // namespace nova
