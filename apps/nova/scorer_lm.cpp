// Registers the language-model scorer "lm" for `nova track --scorer lm --model DIR [--adapter DIR]`
// (and the benchmarks): loads the model, merges the adapter, and takes the preset's `tracker:`
// section with `lm.tracker:` on top (DESIGN.md §1.5 — gating, cost and thresholds stay with the
// tracker). With `lm.kinematic_prior:` the LM refines the kinematic scorer instead
// (assoc/prior_fused_scorer.hpp) and the tracker settings are the kinematic scorer's, with
// `lm.tracker:` on top. Compiled into the binary so static registration survives.
#include <memory>

#include "nova/assoc/lm/lm_config.hpp"
#include "nova/assoc/lm/lm_scorer.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/model/nova_head_lm.hpp"

namespace {

nova::ScorerSetup make_lm_scorer(const nova::ScorerContext& ctx) {
  std::map<std::string, std::string> overrides;
  for (const auto& [k, v] : ctx.options)
    if (!v.empty()) overrides[k] = v;
  nova::LmConfig cfg = nova::parse_lm_config(ctx.preset, overrides);
  nova::ScorerSetup s, kinematic;
  if (cfg.kinematic_prior) {
    // The LM refines the kinematic scorer, which keeps its own lifecycle; lm.tracker goes on top.
    kinematic = nova::make_kinematic_scorer(ctx);
    s.tracker = kinematic.tracker;
    nova::apply_scorer_tracker_section(ctx.preset, "lm", s.tracker);
  } else {
    s.tracker = nova::tracker_config_from_preset(ctx.preset, "lm");
  }
  cfg.scorer.prompt.history_length = s.tracker.history_length;
  auto model = nova::model::NovaLm::load(cfg.model_dir, cfg.adapter_dir);
  auto lm = std::make_unique<nova::LmScorer>(model, ctx.preset.split, cfg.scorer);
  s.description = nova::format_lm_config(cfg);
  if (cfg.kinematic_prior) {
    s.scorer = std::make_unique<nova::PriorFusedScorer>(std::move(kinematic.scorer), std::move(lm),
                                                        *cfg.kinematic_prior);
    s.description += kinematic.description;
  } else {
    s.scorer = std::move(lm);
  }
  return s;
}

}  // namespace

NOVA_REGISTER_SCORER("lm", make_lm_scorer);
