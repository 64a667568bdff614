#pragma once
// LmScorer — the NOVA language-model PairScorer for the tracker (docs/design.md §1.5 steps 1–2):
// the tracker gates first; every gated (track, detection) cell of the frame goes into one
// LmPairEngine::score_batch call (the fast path: one history row per track, shared header),
// and p_yes fills the cell. Cost and the yes-threshold rule stay with the tracker.
#include <memory>
#include <string>
#include <vector>

#include "nova/model/lm_pair_engine.hpp"
#include "nova/track/pair_scorer.hpp"

namespace nova {

class LmScorer : public PairScorer {
 public:
  LmScorer(std::shared_ptr<model::NovaLm> model, ClassSplit split, model::ScorerOptions options);
  std::string name() const override { return "lm"; }
  void score(const ScoreRequest& request, PairScores& scores) override;
  model::LmPairEngine& engine() { return engine_; }

 private:
  model::LmPairEngine engine_;
  std::vector<std::span<const Detection>> histories_;
  std::vector<model::PairRef> pairs_;
  std::vector<float> p_;
};

}  // namespace nova
