#include "nova/track/tracker_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/config_keys.hpp"
#include "nova/data/preset.hpp"

namespace nova {
namespace {

constexpr double kNoThreshold = -1e300;

using C = ClassTrackerConfig;
using T = TrackerConfig;

// A score threshold or `none` (every score passes), held as kNoThreshold.
ConfigKey<C> threshold_key(std::string name, double C::*field, std::string doc) {
  return {std::move(name), "number \\| none", std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, C& c) {
            c.*field = is_none_word(n) ? kNoThreshold : read_config_number(n, at, -kNoMax, kNoMax);
          },
          [=](const C& c) -> std::optional<std::string> {
            return c.*field <= kNoThreshold ? "none" : format_config_number(c.*field);
          }};
}

// The keys that may differ per class: at the top of a tracker section (every class) or under
// `classes: {label: {...}}`. Table order is the dump's order.
const ConfigKeys<C>& class_keys() {
  static const ConfigKeys<C> keys = {
      threshold_key("detection_threshold", &C::detection_threshold,
                    "detections scoring below take no part at all [detector score units]"),
      threshold_key("birth_threshold", &C::birth_threshold, "unmatched detections at or above start tracks"),
      optional_number_key<C>("gate", [](C& c) -> std::optional<double>& { return c.gate; }, "none", 0, "[m]",
                             "max 3D centre distance track → detection [m]; none = no gate"),
      number_key<C>("yes_threshold", [](C& c) -> double& { return c.yes_threshold; }, 0, 1, "p_yes a match needs"),
      int_key<C>("min_hits", [](C& c) -> int& { return c.min_hits; }, 1, "a track is tentative until hits >= min_hits"),
      int_key<C>("max_age", [](C& c) -> int& { return c.max_age; }, 0, "a track is removed once misses > max_age [frames]"),
      enum_key<C, AssignmentMethod>("assignment", [](C& c) -> AssignmentMethod& { return c.assignment; },
                                    {{"hungarian", AssignmentMethod::Hungarian}, {"greedy", AssignmentMethod::Greedy}},
                                    "one-to-one assignment of the class's cells"),
      bool_key<C>("emit_lost", [](C& c) -> bool& { return c.emit_lost; }, "report lost (missed, not yet removed) tracks"),
      optional_number_key<C>("lost_score", [](C& c) -> std::optional<double>& { return c.lost_score; }, "kept", -kNoMax,
                             "", "score reported for lost tracks; kept = as matched ones"),
      enum_key<C, ReportedScore>("score", [](C& c) -> ReportedScore& { return c.score; },
                                 {{"detection", ReportedScore::Detection}, {"mean", ReportedScore::Mean}},
                                 "reported score: the last matched detection's, or the track's running mean"),
      number_key<C>("hit_bonus", [](C& c) -> double& { return c.hit_bonus; }, 0, kNoMax,
                    "+ hit_bonus · min(hits, hit_cap) on reported scores [score units per hit]"),
      int_key<C>("hit_cap", [](C& c) -> int& { return c.hit_cap; }, 1, "hits beyond this earn no further bonus"),
      enum_key<C, HitCredit>("hit_credit", [](C& c) -> HitCredit& { return c.hit_credit; },
                             {{"one", HitCredit::One}, {"p_yes", HitCredit::PYes}},
                             "what a match adds to the bonus's hits: 1 (AB3DMOT), or the LM's p_yes for it (ours)"),
      optional_number_key<C>("confirm_score", [](C& c) -> std::optional<double>& { return c.confirm_score; }, "none",
                             -kNoMax, "", "a matched detection scoring >= this confirms its track at once"),
  };
  return keys;
}

ConfigKey<T> class_groups_key() {
  return {"class_groups", "list of class lists \\| none",
          "with class_gate, a track may also take a detection of another class in its group (ours)",
          [](const YAML::Node& g, const KeyContext& at, T& config) {
            config.class_groups.clear();
            if (is_none_word(g)) return;
            if (!g.IsSequence()) throw at.error("expected a list of class lists, e.g. [[car, truck]]");
            std::vector<std::string> seen;
            for (const YAML::Node& group : g) {
              if (!group.IsSequence() || group.size() == 0) throw at.error("each group must be a non-empty list of classes");
              std::vector<std::string> labels;
              for (const YAML::Node& l : group) {
                const std::string label = read_config_string(l, at);
                if (std::find(seen.begin(), seen.end(), label) != seen.end())
                  throw at.error("class '" + label + "' is in more than one group");
                seen.push_back(label);
                labels.push_back(label);
              }
              config.class_groups.push_back(std::move(labels));
            }
          },
          [](const T& c) -> std::optional<std::string> {
            if (c.class_groups.empty()) return std::nullopt;
            std::string o = "[";
            for (std::size_t g = 0; g < c.class_groups.size(); ++g) {
              o += g ? ", [" : "[";
              for (std::size_t i = 0; i < c.class_groups[g].size(); ++i) o += (i ? ", " : "") + c.class_groups[g][i];
              o += "]";
            }
            return o + "]";
          }};
}

// The keys of the whole loop (not per class). Table order is the dump's order.
const ConfigKeys<T>& loop_keys() {
  static const ConfigKeys<T> keys = {
      int_key<T>("history", [](T& c) -> int& { return c.history_length; }, 1, "L, observations kept per track (and shown to the LM)"),
      bool_key<T>("class_gate", [](T& c) -> bool& { return c.class_gate; },
                  "tracks only match detections of their own class (or class group)"),
      class_groups_key(),
      enum_key<T, TrackClassRule>("track_class", [](T& c) -> TrackClassRule& { return c.track_class; },
                                  {{"last", TrackClassRule::LastDetection}, {"vote", TrackClassRule::Vote}},
                                  "a track's class: its last matched label (the release) or the vote over its matches (ours)"),
      enum_key<T, FeasibilityRule>("rule", [](T& c) -> FeasibilityRule& { return c.rule; },
                                   {{"yes_threshold", FeasibilityRule::YesThresholdBefore},
                                    {"threshold_after", FeasibilityRule::ThresholdAfter}},
                                   "cells below the yes threshold are infeasible (NOVA), or matches below it dropped after "
                                   "the assignment (AB3DMOT)"),
      number_key<T>("distance_weight", [](T& c) -> double& { return c.distance_weight; }, 0, kNoMax,
                    "w in cost = (1 − p) + w · centre distance [1/m]"),
      enum_key<T, MotionModel>("motion", [](T& c) -> MotionModel& { return c.motion.model; },
                               {{"none", MotionModel::None}, {"constant_velocity", MotionModel::ConstantVelocity}},
                               "the tracks' motion model (the kinematic scorer always runs constant_velocity)"),
      enum_key<T, ReportedBox>("report", [](T& c) -> ReportedBox& { return c.motion.report; },
                               {{"detection", ReportedBox::Detection}, {"state", ReportedBox::State}},
                               "box written per track: the detection, or the Kalman state (needs constant_velocity)"),
      bool_key<T>("warmup_output", [](T& c) -> bool& { return c.warmup_output; },
                  "report tentative tracks while frame <= min_hits (AB3DMOT)"),
      enum_key<T, OutputScore>("output_score", [](T& c) -> OutputScore& { return c.output_score; },
                               {{"frame", OutputScore::Frame}, {"track_mean", OutputScore::TrackMean}},
                               "each row's score: its frame's (online), or its track's mean over the sequence (offline)"),
  };
  return keys;
}

}  // namespace

const char* to_string(AssignmentMethod m) { return m == AssignmentMethod::Hungarian ? "hungarian" : "greedy"; }
const char* to_string(ReportedScore s) { return s == ReportedScore::Detection ? "detection" : "mean"; }
const char* to_string(HitCredit c) { return c == HitCredit::One ? "one" : "p_yes"; }
const char* to_string(FeasibilityRule r) {
  return r == FeasibilityRule::YesThresholdBefore ? "yes_threshold" : "threshold_after";
}

const ClassTrackerConfig& TrackerConfig::for_class(const std::string& label) const {
  auto it = classes.find(label);
  return it == classes.end() ? defaults : it->second;
}

std::string TrackerConfig::group_of(const std::string& label) const {
  for (std::size_t g = 0; g < class_groups.size(); ++g)
    if (std::find(class_groups[g].begin(), class_groups[g].end(), label) != class_groups[g].end())
      return "#group" + std::to_string(g);
  return label;
}

void apply_tracker_config(const YAML::Node& node, const std::string& path, const std::string& where,
                          TrackerConfig& config) {
  if (!node || node.IsNull()) return;
  const std::vector<std::string> per_class = class_keys().names();
  check_known_keys(node, path, where, joined_names({loop_keys().names(), per_class, {"classes"}}));

  loop_keys().apply(node, path, where, config);
  if (config.motion.report == ReportedBox::State && config.motion.model != MotionModel::ConstantVelocity)
    throw Error(path + ": " + where + ".report: state needs motion: constant_velocity (there is no state to report)");
  // Top-level class keys set the defaults and override every class set by an earlier layer.
  class_keys().apply(node, path, where, config.defaults);
  for (auto& [_, c] : config.classes) class_keys().apply(node, path, where, c);

  if (const YAML::Node cls = node["classes"]) {
    if (!cls.IsMap()) throw Error(path + ": " + where + ".classes: expected a mapping of class: settings");
    for (const auto& kv : cls) {
      const std::string label = kv.first.as<std::string>();
      const std::string sub = where + ".classes." + label;
      check_known_keys(kv.second, path, sub, per_class);
      auto [it, inserted] = config.classes.try_emplace(label, config.defaults);
      class_keys().apply(kv.second, path, sub, it->second);
    }
  }
}

TrackerConfig parse_tracker_config(const YAML::Node& node, const std::string& path, const std::string& where) {
  TrackerConfig c;
  apply_tracker_config(node, path, where, c);
  return c;
}

std::string format_tracker_config(const TrackerConfig& c) {
  std::string o = "tracker:\n" + loop_keys().write(c, "  ") + class_keys().write(c.defaults, "  ");
  if (!c.classes.empty()) {
    o += "  classes:\n";
    for (const auto& [label, cc] : c.classes) o += "    " + label + ":\n" + class_keys().write(cc, "      ");
  }
  return o;
}

std::string tracker_config_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + loop_keys().reference_rows() +
         class_keys().reference_rows() +
         "| `classes` | {class: {per-class keys}} | (none) | per-class overrides of the keys from `detection_threshold` "
         "on (they start from the section's) |\n";
}

}  // namespace nova
