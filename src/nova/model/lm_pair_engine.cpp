#include "nova/model/lm_pair_engine.hpp"

#include <torch/torch.h>

#include "nova/core/error.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/pair_scoring_session.hpp"
#include "nova/model/torch_util.hpp"

namespace nova::model {

struct LmPairEngine::Impl {
  // Read-only after construction (options: set_bf16 only).
  std::shared_ptr<const NovaLm> model;
  ClassSplit split;
  ScorerOptions options;
  // What the calls change.
  PairScoringSession session;

  Impl(std::shared_ptr<const NovaLm> m, ClassSplit s, ScorerOptions o)
      : model(std::move(m)), split(std::move(s)), options(o), session(*model, split, options) {}
};

namespace {

ScorerOptions checked_options(ScorerOptions o, const NovaLm& model) {
  o.prompt.frame = model.geo->geometry_frame;  // the model's input definition, not a switch
  if (o.max_candidates_per_row < 1 || o.max_tokens_per_forward < 64)
    throw Error("lm scorer: max_candidates_per_row must be >= 1 and max_tokens_per_forward >= 64");
  return o;
}

}  // namespace

LmPairEngine::LmPairEngine(std::shared_ptr<const NovaLm> model, ClassSplit split, ScorerOptions options) {
  NOVA_ASSERT(model);
  // NovaLm::load and from_parts leave it in eval mode; training mode would apply LoRA dropout.
  if (model->lm->is_training() || model->geo->is_training())
    throw Error("lm scorer: " + model->source + ": the model is in training mode");
  const ScorerOptions checked = checked_options(options, *model);
  set_torch_threads(checked.threads);
  impl_ = std::make_unique<Impl>(std::move(model), std::move(split), checked);
}

LmPairEngine::~LmPairEngine() = default;

const ScorerOptions& LmPairEngine::options() const { return impl_->options; }
void LmPairEngine::set_bf16(bool on) { impl_->options.bf16 = on; }
const ScorerCounters& LmPairEngine::counters() const { return impl_->session.counters; }
void LmPairEngine::reset_counters() { impl_->session.counters = {}; }
const NovaLm& LmPairEngine::model() const { return *impl_->model; }

float LmPairEngine::score_one(std::span<const Detection> history, const Detection& candidate) {
  auto& I = *impl_;
  torch::NoGradGuard no_grad;
  const std::string text = serialize_prompt(history, candidate, I.split, I.options.prompt);
  const auto boxes = prompt_box_features(history, candidate, I.options.prompt);
  const float p = I.session.run_single_prompt(I.model->tokenizer->encode(text), boxes);
  I.session.counters.pairs += 1;
  return p;
}

// Every pair of the call: plan the batch layout (batch_plan.hpp), then fill and run each forward.
void LmPairEngine::score_batch(std::span<const std::span<const Detection>> histories,
                                 std::span<const Detection> candidates, std::span<const PairRef> pairs,
                                 std::vector<float>& p) {
  auto& I = *impl_;
  auto& S = I.session;
  p.assign(pairs.size(), 0.0f);
  if (pairs.empty()) return;
  torch::NoGradGuard no_grad;
  for (const auto& pr : pairs)
    NOVA_ASSERT(pr.history >= 0 && size_t(pr.history) < histories.size() && pr.candidate >= 0 &&
                size_t(pr.candidate) < candidates.size());
  group_pairs_by_history(pairs, histories.size(), S.plan);
  S.tokenize_sections(histories, candidates, pairs);
  plan_rows(S.history_tokens(), S.pair_tokens(), I.options.max_candidates_per_row, S.plan);
  plan_forwards(I.options.max_tokens_per_forward, S.plan);
  S.ensure_header();
  for (const PlannedForward& f : S.plan.forwards) {
    S.fill_forward(f, histories, candidates, pairs);
    S.run_forward(f, p);
  }
  S.counters.pairs += static_cast<long long>(pairs.size());
}

}  // namespace nova::model
