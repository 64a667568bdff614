#pragma once
// The `lm:` section of a dataset preset — settings of the language-model scorer (docs/design.md
// §1.2, §2.1). Every key is optional; unknown keys are errors. The tracker settings the scorer
// runs with are the preset's `tracker:` section with `lm.tracker:` on top.
//
//   lm:
//     model: DIR                   # model directory (config.json, model.safetensors, tokenizer.json,
//                                  #   geo_components.safetensors), or an ensemble of them
//                                  #   (ensemble.json, model_ensemble.hpp); `nova track --model` overrides
//     adapter: DIR                 # optional PEFT LoRA adapter; `--adapter` overrides
//     hybrid: true                 # hybrid prompting (Novel/unlisted labels shown as Unknown)
//     geometry: box                # box: <box> embeddings (the method); text: numbers in the prompt
//     bf16: false                  # bf16 autocast (CPU oneDNN); false = fp32 reference
//     threads: 0                   # torch intra-op threads, 0 = all cores
//     max_tokens_per_forward: 6144 # fast-path batch budget (rows × padded row length)
//     max_candidates_per_row: 48   # candidates of one track sharing one history row
//     kinematic_prior:             # optional (ours): the LM refines the kinematic scorer on the
//       weight: 0                  #   cells it accepts: p_yes < veto makes a cell infeasible, and
//       veto: 0.08                 #   weight > 0 shrinks the kinematic margin above its threshold by
//       veto_margin: 1             #   weight · (1 − p_yes); the veto applies only where that margin
//       suppress_vetoed: false     #   is <= veto_margin; suppress_vetoed: a vetoed detection left
//       rescue: 0                  #   unmatched starts no track; rescue > 0: a gated pair the kinematic
//                                  #   scorer rejects is accepted when p_yes >= rescue, below every pair
//                                  #   it accepts (assoc/prior_fused_scorer.hpp). The tracker
//                                  #   settings are then the kinematic scorer's (tracker: +
//                                  #   kinematic.tracker:), with lm.tracker: on top.
//     tracker: {...}               # overrides of the tracker section for this scorer
// Command-line scorer options (`--scorer-opt k=v,...`) override the same keys (bf16, threads,
// hybrid, geometry, max_tokens_per_forward, max_candidates_per_row).
#include <map>
#include <optional>
#include <string>

#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/data/preset.hpp"
#include "nova/model/lm_pair_engine.hpp"

namespace nova {

struct LmConfig {
  std::string model_dir;
  std::string adapter_dir;
  model::ScorerOptions scorer;
  std::optional<PriorFusion> kinematic_prior;  // none = the LM alone (the release)
};

LmConfig parse_lm_config(const DatasetPreset& preset, const std::map<std::string, std::string>& overrides);
std::string format_lm_config(const LmConfig& c);
// The section's keys as a Markdown table, from the key table that parses them (`nova config keys`).
std::string lm_config_reference();

}  // namespace nova
