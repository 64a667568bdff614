#include "nova/assoc/scorer_registry.hpp"

#include <sstream>

#include "nova/assoc/kinematic_scorer.hpp"
#include "nova/assoc/oracle_config.hpp"
#include "nova/assoc/oracle_scorer.hpp"
#include "nova/core/error.hpp"

namespace nova {

std::string ScorerContext::option(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end() || it->second.empty()) throw Error("scorer option --" + name + " is required");
  return it->second;
}

bool ScorerContext::has_option(const std::string& name) const {
  auto it = options.find(name);
  return it != options.end() && !it->second.empty();
}

std::map<std::string, ScorerFactory>& scorer_registry() {
  static std::map<std::string, ScorerFactory> r = {
      {"kinematic", make_kinematic_scorer},
      {"oracle", make_oracle_scorer},
  };
  return r;
}

void register_scorer(const std::string& name, ScorerFactory factory) { scorer_registry()[name] = std::move(factory); }

namespace {
ScorerLoader& scorer_loader() {
  static ScorerLoader loader;
  return loader;
}
// The loader's outcome: "" when it ran and succeeded (or none is set), else its reason.
const std::string& run_scorer_loader_once() {
  static const std::string outcome = scorer_loader() ? scorer_loader()() : std::string();
  return outcome;
}
}  // namespace

void set_scorer_loader(ScorerLoader loader) { scorer_loader() = std::move(loader); }

bool has_scorer(const std::string& name) {
  if (scorer_registry().count(name)) return true;
  run_scorer_loader_once();
  return scorer_registry().count(name) > 0;
}

ScorerSetup make_scorer(const std::string& name, const ScorerContext& context) {
  if (!has_scorer(name)) {
    std::string known;
    for (const auto& [n, _] : scorer_registry()) known += (known.empty() ? "" : ", ") + n;
    const std::string& why = run_scorer_loader_once();
    throw Error("unknown scorer '" + name + "' (known: " + known + ")" + (why.empty() ? "" : "; " + why));
  }
  return scorer_registry().at(name)(context);
}

namespace {

// A per-class block for a class the preset does not list would silently never apply.
void check_class_names(const DatasetPreset& preset, const YAML::Node& classes, const std::string& where) {
  if (!classes || !classes.IsMap()) return;
  for (const auto& kv : classes) {
    const std::string label = kv.first.as<std::string>();
    if (!preset.split.is_known(label))
      throw Error(preset.path + ": " + where + "." + label + ": unknown class (not in classes:)");
  }
}

// class_groups name classes of the preset (a typo would silently form no group).
void check_group_names(const DatasetPreset& preset, const YAML::Node& section, const std::string& where) {
  if (!section || !section.IsMap()) return;
  const YAML::Node groups = section["class_groups"];
  if (!groups || !groups.IsSequence()) return;
  for (const YAML::Node& g : groups) {
    if (!g.IsSequence()) continue;  // the tracker config parser reports the shape
    for (const YAML::Node& l : g)
      if (l.IsScalar() && !preset.split.is_known(l.Scalar()))
        throw Error(preset.path + ": " + where + ".class_groups: unknown class '" + l.Scalar() + "' (not in classes:)");
  }
}

}  // namespace

void parse_scorer_options(const std::string& text, const std::string& where, std::map<std::string, std::string>& out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw Error(where + ": expected key=value, got '" + item + "'");
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
}

void apply_scorer_tracker_section(const DatasetPreset& preset, const std::string& scorer_section,
                                  TrackerConfig& config) {
  const YAML::Node s = preset.section(scorer_section);
  if (s && s.IsMap() && s["tracker"]) {
    if (s["tracker"].IsMap()) check_class_names(preset, s["tracker"]["classes"], scorer_section + ".tracker.classes");
    check_group_names(preset, s["tracker"], scorer_section + ".tracker");
    apply_tracker_config(s["tracker"], preset.path, scorer_section + ".tracker", config);
  }
}

TrackerConfig tracker_config_from_preset(const DatasetPreset& preset, const std::string& scorer_section) {
  const YAML::Node base = preset.section("tracker");
  if (base && base.IsMap()) check_class_names(preset, base["classes"], "tracker.classes");
  check_group_names(preset, base, "tracker");
  TrackerConfig c = parse_tracker_config(base, preset.path, "tracker");
  apply_scorer_tracker_section(preset, scorer_section, c);
  return c;
}

void reject_motion_keys(const DatasetPreset& preset, const std::string& scorer_section) {
  const YAML::Node s = preset.section(scorer_section);
  if (!s || !s.IsMap() || !s["tracker"] || !s["tracker"].IsMap()) return;
  for (const char* key : {"motion", "report"})
    if (s["tracker"][key])
      throw Error(preset.path + ": " + scorer_section + ".tracker." + key +
                  ": this scorer runs on the kinematic scorer's motion model (set kinematic.noise / kinematic.report)");
}

ScorerSetup make_kinematic_scorer(const ScorerContext& ctx) {
  reject_motion_keys(ctx.preset, "kinematic");
  ScorerSetup s;
  const YAML::Node section = ctx.preset.section("kinematic");
  KinematicConfig kc = parse_kinematic_config(section, ctx.preset.path);
  if (section && section.IsMap()) check_class_names(ctx.preset, section["classes"], "kinematic.classes");
  s.tracker = tracker_config_from_preset(ctx.preset, "kinematic");
  s.tracker.motion = kc.motion;  // the scorer's affinities are measured from this motion model
  s.description = format_kinematic_config(kc);
  s.scorer = std::make_unique<KinematicScorer>(std::move(kc));
  return s;
}

ScorerSetup make_oracle_scorer(const ScorerContext& ctx) {
  ScorerSetup s = make_kinematic_scorer(ctx);
  const GtTie tie = parse_oracle_config(ctx.preset);
  s.description += format_oracle_config(tie);
  s.scorer = std::make_unique<OracleScorer>();
  s.gt_tie = tie;
  return s;
}

}  // namespace nova
