#include "nova/assoc/lm/lm_scorer_factory.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nova/assoc/lm/lm_config.hpp"
#include "nova/assoc/lm/lm_scorer.hpp"
#include "nova/assoc/lm/model_ensemble.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/prompt.hpp"

namespace nova {
namespace {

std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return "[" + s + "]";
}

// A model sees Base labels by name and Novel ones as Unknown: used with another split its prompts
// are not the ones it was trained on. Its training.json records the split (models trained before
// that record have none, and are not checked).
void check_model_class_split(const std::string& model_dir, const nova::DatasetPreset& preset) {
  const std::filesystem::path p = std::filesystem::path(model_dir) / "training.json";
  if (!std::filesystem::exists(p)) return;
  const nlohmann::json j = nova::read_json_file(p.string());
  if (!j.is_object() || !j.contains("class_split")) return;
  std::vector<std::string> base, novel;
  try {
    base = j["class_split"].at("base").get<std::vector<std::string>>();
    novel = j["class_split"].at("novel").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception&) {
    throw nova::Error(p.string() + ": class_split: expected {base: [...], novel: [...]}");
  }
  auto same = [](std::vector<std::string> a, std::vector<std::string> b) {
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return a == b;
  };
  if (!same(base, preset.split.base()) || !same(novel, preset.split.novel()))
    throw nova::Error("model " + model_dir + " was trained with Base " + list(base) + " / Novel " + list(novel) +
                      ", but " + preset.path + " has Base " + list(preset.split.base()) + " / Novel " +
                      list(preset.split.novel()));  // kept short: two paths already fill most of a 300-character line
}

// The preset's train.geometry_frame, when it states one, must be the model's (saved with the model).
void check_model_geometry_frame(const nova::model::NovaLm& m, const std::string& model_dir, const nova::DatasetPreset& preset) {
  const std::optional<nova::model::GeometryFrame> want = nova::preset_geometry_frame(preset);
  if (!want) return;
  if (*want != m.geo->geometry_frame)
    throw nova::Error("model " + model_dir + " uses the " + nova::model::to_string(m.geo->geometry_frame) +
                      " geometry frame, but " + preset.path + " says train.geometry_frame: " +
                      nova::model::to_string(*want));
}

// The preset's train.geometry, when it states one, must be how the scorer writes boxes (lm.geometry):
// a model trained on numbers in the text has never seen a `<box>` embedding, and the reverse.
void check_prompt_geometry(nova::model::GeometryMode scoring, const nova::DatasetPreset& preset) {
  const YAML::Node train = preset.section("train");
  if (!train || !train.IsMap() || !train["geometry"] || !train["geometry"].IsScalar()) return;
  const std::string trained = train["geometry"].Scalar();
  const std::string used = scoring == nova::model::GeometryMode::Text ? "text" : "box";
  if (trained != used)
    throw nova::Error(preset.path + ": lm.geometry is " + used + " but train.geometry is " + trained +
                      " (the model must be scored as it was trained)");
}

}  // namespace

std::optional<model::GeometryFrame> preset_geometry_frame(const DatasetPreset& preset) {
  const YAML::Node train = preset.section("train");
  if (!train || !train.IsMap() || !train["geometry_frame"] || !train["geometry_frame"].IsScalar()) return std::nullopt;
  return model::parse_geometry_frame(train["geometry_frame"].Scalar(), preset.path + ": train.geometry_frame");
}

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
    nova::reject_motion_keys(ctx.preset, "lm");  // the prior's affinities need its motion model
    nova::apply_scorer_tracker_section(ctx.preset, "lm", s.tracker);
  } else {
    s.tracker = nova::tracker_config_from_preset(ctx.preset, "lm");
  }
  cfg.scorer.prompt.history_length = s.tracker.history_length;
  // One model, or an ensemble's members (model_ensemble.hpp), each checked against the preset.
  const std::vector<std::string> member_dirs = nova::model_member_dirs(cfg.model_dir);
  if (member_dirs.front() != cfg.model_dir && !cfg.adapter_dir.empty())
    throw nova::Error("model " + cfg.model_dir + " is an ensemble; an adapter applies to one model, not to an ensemble");
  std::vector<std::shared_ptr<nova::model::NovaLm>> members;
  for (const std::string& dir : member_dirs) {
    check_model_class_split(dir, ctx.preset);
    members.push_back(nova::model::NovaLm::load(dir, cfg.adapter_dir));
    check_model_geometry_frame(*members.back(), dir, ctx.preset);
  }
  check_prompt_geometry(cfg.scorer.prompt.geometry, ctx.preset);
  auto lm = std::make_unique<nova::LmScorer>(members, ctx.preset.split, cfg.scorer);
  s.description = nova::format_lm_config(cfg);
  if (members.size() > 1) s.description += "  ensemble: " + std::to_string(members.size()) + " members, p_yes averaged\n";
  if (cfg.kinematic_prior) {
    s.scorer = std::make_unique<nova::PriorFusedScorer>(std::move(kinematic.scorer), std::move(lm),
                                                        *cfg.kinematic_prior);
    s.description += kinematic.description;
  } else {
    s.scorer = std::move(lm);
  }
  return s;
}

}  // namespace nova
