#include "nova/assoc/lm/lm_config.hpp"

#include <filesystem>
#include <sstream>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/config_keys.hpp"

namespace nova {

namespace {

using L = LmConfig;
using F = PriorFusion;

// The keys of `lm:` (besides kinematic_prior and tracker). Table order is the dump's order. The
// command line's `--scorer-opt key=value` reads the same table.
const ConfigKeys<L>& lm_keys() {
  static const ConfigKeys<L> keys = {
      string_key<L>("model", [](L& c) -> std::string& { return c.model_dir; }, "directory", "none",
                    "model directory (config.json, model.safetensors, tokenizer.json, geo_components.safetensors) "
                    "or an ensemble of them (ensemble.json), relative to the preset's folder's parent; "
                    "`nova track --model` overrides"),
      string_key<L>("adapter", [](L& c) -> std::string& { return c.adapter_dir; }, "directory", "none",
                    "optional PEFT LoRA adapter; `--adapter` overrides"),
      bool_key<L>("hybrid", [](L& c) -> bool& { return c.scorer.prompt.hybrid; },
                  "hybrid prompting: Novel and unlisted labels shown as Unknown"),
      enum_key<L, model::GeometryMode>("geometry", [](L& c) -> model::GeometryMode& { return c.scorer.prompt.geometry; },
                                       {{"box", model::GeometryMode::BoxToken}, {"text", model::GeometryMode::Text}},
                                       "boxes as <box> embeddings of the Geometry Encoder (the method), or numbers in the text"),
      bool_key<L>("bf16", [](L& c) -> bool& { return c.scorer.bf16; },
                  "score on a bf16 copy of the decoder (weights cast once); false = the fp32 reference"),
      int_key<L>("threads", [](L& c) -> int& { return c.scorer.threads; }, 0, "torch intra-op threads, 0 = all cores"),
      int_key<L>("max_tokens_per_forward", [](L& c) -> int& { return c.scorer.max_tokens_per_forward; }, 64,
                 "fast-path batch budget (rows × padded row length) [tokens]"),
      int_key<L>("max_candidates_per_row", [](L& c) -> int& { return c.scorer.max_candidates_per_row; }, 1,
                 "candidates of one track sharing one history row"),
  };
  return keys;
}

// lm.kinematic_prior: {...} (assoc/prior_fused_scorer.hpp).
const ConfigKeys<F>& prior_keys() {
  static const ConfigKeys<F> keys = {
      number_key<F>("weight", [](F& f) -> double& { return f.weight; }, 0, kNoMax,
                    "share of the kinematic margin taken off per unit of (1 − p_yes); 0 = veto only"),
      number_key<F>("veto", [](F& f) -> double& { return f.veto; }, 0, 1, "p_yes below this makes an accepted pair infeasible"),
      number_key<F>("veto_margin", [](F& f) -> double& { return f.veto_margin; }, 0, 1,
                    "the veto applies only where the kinematic margin is <= this; 1 = everywhere"),
      bool_key<F>("suppress_vetoed", [](F& f) -> bool& { return f.suppress_vetoed; },
                  "a vetoed detection left unmatched starts no track"),
      number_key<F>("rescue", [](F& f) -> double& { return f.rescue; }, 0, 1,
                    "ours: a gated pair the kinematic scorer rejects is accepted when p_yes >= this; 0 = off"),
      number_key<F>("rescue_distance", [](F& f) -> double& { return f.rescue_distance; }, 0, kNoMax,
                    "[m] rescue only pairs this close (BEV centre distance to the track's prediction); 0 = every gated pair"),
  };
  return keys;
}

std::string format_prior(const PriorFusion& f) {
  std::string s;
  for (const auto& k : prior_keys().keys()) s += (s.empty() ? "" : ", ") + k.name + ": " + *k.write(f);
  std::map<std::string, std::string> per_class;  // label → "veto: V, weight: W"
  auto add = [&](const std::map<std::string, double>& m, const char* key) {
    for (const auto& [label, v] : m)
      per_class[label] += std::string(per_class[label].empty() ? "" : ", ") + key + ": " + format_config_number(v);
  };
  add(f.class_veto, "veto");
  add(f.class_weight, "weight");
  if (!per_class.empty()) {
    std::string c;
    for (const auto& [label, kv] : per_class) c += (c.empty() ? "" : ", ") + label + ": {" + kv + "}";
    s += ", classes: {" + c + "}";
  }
  return "{" + s + "}";
}

// One class's own value of `key` (veto or weight), from lm.kinematic_prior.classes.<label>.<key>
// or --scorer-opt <key>.<label>=V; `label` must be one of the preset's classes, the value is
// checked as the key's own.
void set_class_value(const DatasetPreset& preset, const std::string& where, const std::string& label,
                     const std::string& key, const YAML::Node& value, PriorFusion& f) {
  if (!preset.split.is_known(label)) throw Error(where + ": '" + label + "' is not one of the preset's classes");
  PriorFusion one;
  YAML::Node m;
  m[key] = value;
  prior_keys().apply(m, where, "", one);
  (key == "veto" ? f.class_veto : f.class_weight)[label] = key == "veto" ? one.veto : one.weight;
}

}  // namespace

LmConfig parse_lm_config(const DatasetPreset& preset, const std::map<std::string, std::string>& overrides) {
  LmConfig c;
  const YAML::Node n = preset.section("lm");
  const std::string& path = preset.path;
  check_known_keys(n, path, "lm", joined_names({lm_keys().names(), {"kinematic_prior", "tracker"}}));
  if (n) lm_keys().apply(n, path, "lm", c);
  if (const YAML::Node kp = n ? n["kinematic_prior"] : YAML::Node(); kp && !kp.IsNull()) {
    const std::string where = "lm.kinematic_prior";
    if (!kp.IsMap()) throw Error(path + ": " + where + ": expected a map {weight, veto, veto_margin, suppress_vetoed, rescue, rescue_distance}");
    check_known_keys(kp, path, where, joined_names({prior_keys().names(), {"classes"}}));
    PriorFusion f;
    prior_keys().apply(kp, path, where, f);  // the table's keys; classes: below
    if (const YAML::Node cls = kp["classes"]; cls && !cls.IsNull()) {
      if (!cls.IsMap()) throw Error(path + ": " + where + ".classes: expected a map {class: {veto: V, weight: W}}");
      for (const auto& it : cls) {
        const std::string label = it.first.as<std::string>();
        const std::string cw = path + ": " + where + ".classes." + label;
        if (!it.second.IsMap()) throw Error(cw + ": expected a map {veto: V, weight: W}");
        check_known_keys(it.second, path, where + ".classes." + label, {"veto", "weight"});
        for (const char* key : {"veto", "weight"})
          if (it.second[key]) set_class_value(preset, cw, label, key, it.second[key], f);
      }
    }
    c.kinematic_prior = f;
  }
  // A relative model path in a preset is relative to the repository root the preset lives in
  // (configs/..), so `nova track` works from any directory.
  auto anchor = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative())
      p = (std::filesystem::path(path).parent_path().parent_path() / p).lexically_normal().string();
  };
  anchor(c.model_dir);
  anchor(c.adapter_dir);
  // `--scorer-opt key=value`: the same keys, read by the same table (a value is a YAML scalar).
  for (const auto& [k, v] : overrides) {
    const YAML::Node value(v);
    if (lm_keys().has(k)) {
      YAML::Node m;
      m[k] = value;
      lm_keys().apply(m, "--scorer-opt", "", c);
    } else if (prior_keys().has(k) && c.kinematic_prior) {  // grids without editing the preset
      YAML::Node m;
      m[k] = value;
      prior_keys().apply(m, "--scorer-opt", "", *c.kinematic_prior);
    } else if ((k.rfind("veto.", 0) == 0 || k.rfind("weight.", 0) == 0) && c.kinematic_prior) {
      const std::string key = k.substr(0, k.find('.'));  // veto.<class>=V: that class's veto
      set_class_value(preset, "--scorer-opt " + k, k.substr(key.size() + 1), key, value, *c.kinematic_prior);
    } else {
      throw Error("--scorer-opt " + k + ": unknown lm scorer option");
    }
  }
  if (c.model_dir.empty()) throw Error(path + ": lm.model: no model directory (give --model DIR)");
  return c;
}

std::string lm_config_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + lm_keys().reference_rows() +
         "| `kinematic_prior` | mapping \\| none | (none) | the LM refines the kinematic scorer on the pairs it accepts "
         "(assoc/prior_fused_scorer.hpp); none = the LM alone (the release) |\n" +
         prior_keys().reference_rows("kinematic_prior.") +
         "| `kinematic_prior.classes` | {class: {veto: V, weight: W}} | (none) | a class's own veto / weight in place "
         "of `veto` / `weight` (`--scorer-opt veto.<class>=V`; `nova crossval --choose veto=...` chooses them "
         "out-of-fold) |\n" +
         "| `tracker` | tracker keys | (none) | overrides of the `tracker:` section for this scorer |\n";
}

std::string format_lm_config(const LmConfig& c) {
  return "lm:\n" + lm_keys().write(c, "  ") + "  history: " + std::to_string(c.scorer.prompt.history_length) +
         "\n  kinematic_prior: " + (c.kinematic_prior ? format_prior(*c.kinematic_prior) : std::string("none")) + "\n";
}

}  // namespace nova
