#include "nova/assoc/scorer_registry.hpp"

#include <sstream>

#include "nova/assoc/kinematic_scorer.hpp"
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
  };
  return r;
}

void register_scorer(const std::string& name, ScorerFactory factory) { scorer_registry()[name] = std::move(factory); }

ScorerSetup make_scorer(const std::string& name, const ScorerContext& context) {
  const auto& r = scorer_registry();
  auto it = r.find(name);
  if (it == r.end()) {
    std::string known;
    for (const auto& [n, _] : r) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown scorer '" + name + "' (known: " + known + ")");
  }
  return it->second(context);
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
    apply_tracker_config(s["tracker"], preset.path, scorer_section + ".tracker", config);
  }
}

TrackerConfig tracker_config_from_preset(const DatasetPreset& preset, const std::string& scorer_section) {
  const YAML::Node base = preset.section("tracker");
  if (base && base.IsMap()) check_class_names(preset, base["classes"], "tracker.classes");
  TrackerConfig c = parse_tracker_config(base, preset.path, "tracker");
  apply_scorer_tracker_section(preset, scorer_section, c);
  return c;
}

ScorerSetup make_kinematic_scorer(const ScorerContext& ctx) {
  ScorerSetup s;
  const YAML::Node section = ctx.preset.section("kinematic");
  KinematicConfig kc = parse_kinematic_config(section, ctx.preset.path);
  if (section && section.IsMap()) check_class_names(ctx.preset, section["classes"], "kinematic.classes");
  s.tracker = tracker_config_from_preset(ctx.preset, "kinematic");
  s.description = format_kinematic_config(kc);
  s.scorer = std::make_unique<KinematicScorer>(std::move(kc));
  return s;
}

}  // namespace nova
