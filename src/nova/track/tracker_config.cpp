#include "nova/track/tracker_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"

namespace nova {
namespace {

constexpr double kNoThreshold = -1e300;

const std::vector<std::string> kClassKeys = {"detection_threshold", "birth_threshold", "gate", "yes_threshold",
                                             "min_hits", "max_age", "assignment", "emit_lost",
                                             "lost_score", "score", "hit_bonus", "hit_cap",
                                             "hit_credit", "confirm_score"};

Error key_error(const std::string& path, const std::string& where, const std::string& key, const std::string& msg) {
  return Error(path + ": " + where + "." + key + ": " + msg);
}

bool is_none(const YAML::Node& n) {
  return n.IsNull() || (n.IsScalar() && (n.Scalar() == "none" || n.Scalar() == "None"));
}

double read_number(const YAML::Node& n, const std::string& path, const std::string& where, const std::string& key) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw key_error(path, where, key, "expected a number, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
  if (!std::isfinite(v)) throw key_error(path, where, key, "must be finite");
  return v;
}

int read_int(const YAML::Node& n, const std::string& path, const std::string& where, const std::string& key,
             int min_value) {
  int v = 0;
  try {
    v = n.as<int>();
  } catch (const YAML::Exception&) {
    throw key_error(path, where, key, "expected an integer, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
  if (v < min_value) throw key_error(path, where, key, "must be >= " + std::to_string(min_value));
  return v;
}

bool read_bool(const YAML::Node& n, const std::string& path, const std::string& where, const std::string& key) {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw key_error(path, where, key, "expected true or false");
  }
}

std::string read_string(const YAML::Node& n, const std::string& path, const std::string& where,
                        const std::string& key) {
  if (!n.IsScalar()) throw key_error(path, where, key, "expected a string");
  return n.Scalar();
}

// Applies the per-class keys present in `node` to `c`.
void apply_class_keys(const YAML::Node& node, const std::string& path, const std::string& where,
                      ClassTrackerConfig& c) {
  for (const auto& key : kClassKeys) {
    const YAML::Node v = node[key];
    if (!v) continue;
    if (key == "detection_threshold" || key == "birth_threshold") {
      const double x = is_none(v) ? kNoThreshold : read_number(v, path, where, key);
      (key == "detection_threshold" ? c.detection_threshold : c.birth_threshold) = x;
    } else if (key == "gate") {
      if (is_none(v)) {
        c.gate.reset();
      } else {
        const double g = read_number(v, path, where, key);
        if (g <= 0) throw key_error(path, where, key, "must be > 0 [m] or none");
        c.gate = g;
      }
    } else if (key == "yes_threshold") {
      const double y = read_number(v, path, where, key);
      if (y < 0 || y > 1) throw key_error(path, where, key, "must be in [0, 1]");
      c.yes_threshold = y;
    } else if (key == "min_hits") {
      c.min_hits = read_int(v, path, where, key, 1);
    } else if (key == "max_age") {
      c.max_age = read_int(v, path, where, key, 0);
    } else if (key == "emit_lost") {
      c.emit_lost = read_bool(v, path, where, key);
    } else if (key == "lost_score") {
      if (v.IsScalar() && v.Scalar() == "kept") c.lost_score.reset();
      else c.lost_score = read_number(v, path, where, key);
    } else if (key == "score") {
      const std::string s = read_string(v, path, where, key);
      if (s == "detection") c.score = ReportedScore::Detection;
      else if (s == "mean") c.score = ReportedScore::Mean;
      else throw key_error(path, where, key, "expected detection or mean, got '" + s + "'");
    } else if (key == "hit_bonus") {
      c.hit_bonus = read_number(v, path, where, key);
      if (c.hit_bonus < 0) throw key_error(path, where, key, "must be >= 0");
    } else if (key == "hit_cap") {
      c.hit_cap = read_int(v, path, where, key, 1);
    } else if (key == "hit_credit") {
      const std::string s = read_string(v, path, where, key);
      if (s == "one") c.hit_credit = HitCredit::One;
      else if (s == "p_yes") c.hit_credit = HitCredit::PYes;
      else throw key_error(path, where, key, "expected one or p_yes, got '" + s + "'");
    } else if (key == "confirm_score") {
      if (is_none(v)) c.confirm_score.reset();
      else c.confirm_score = read_number(v, path, where, key);
    } else if (key == "assignment") {
      const std::string s = read_string(v, path, where, key);
      if (s == "hungarian") c.assignment = AssignmentMethod::Hungarian;
      else if (s == "greedy") c.assignment = AssignmentMethod::Greedy;
      else throw key_error(path, where, key, "expected hungarian or greedy, got '" + s + "'");
    }
  }
}

std::string format_threshold(double t) {
  if (t <= kNoThreshold) return "none";
  std::ostringstream o;
  o << t;
  return o.str();
}

void format_class(std::ostringstream& o, const ClassTrackerConfig& c, const std::string& indent) {
  o << indent << "detection_threshold: " << format_threshold(c.detection_threshold) << "\n";
  o << indent << "birth_threshold: " << format_threshold(c.birth_threshold) << "\n";
  o << indent << "gate: ";
  if (c.gate) o << *c.gate; else o << "none";
  o << "\n" << indent << "yes_threshold: " << c.yes_threshold << "\n";
  o << indent << "min_hits: " << c.min_hits << "\n";
  o << indent << "max_age: " << c.max_age << "\n";
  o << indent << "assignment: " << to_string(c.assignment) << "\n";
  o << indent << "emit_lost: " << (c.emit_lost ? "true" : "false") << "\n";
  o << indent << "lost_score: ";
  if (c.lost_score) o << *c.lost_score; else o << "kept";
  o << "\n" << indent << "score: " << to_string(c.score) << "\n";
  o << indent << "hit_bonus: " << c.hit_bonus << "\n";
  o << indent << "hit_cap: " << c.hit_cap << "\n";
  o << indent << "hit_credit: " << to_string(c.hit_credit) << "\n";
  o << indent << "confirm_score: ";
  if (c.confirm_score) o << *c.confirm_score; else o << "none";
  o << "\n";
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
  std::vector<std::string> allowed = {"history", "class_gate", "rule", "distance_weight", "motion",
                                      "report", "warmup_output", "output_score", "classes",
                                      "class_groups", "track_class"};
  allowed.insert(allowed.end(), kClassKeys.begin(), kClassKeys.end());
  check_known_keys(node, path, where, allowed);

  if (node["history"]) config.history_length = read_int(node["history"], path, where, "history", 1);
  if (node["class_gate"]) config.class_gate = read_bool(node["class_gate"], path, where, "class_gate");
  if (const YAML::Node g = node["class_groups"]) {
    config.class_groups.clear();
    if (!is_none(g)) {
      if (!g.IsSequence()) throw key_error(path, where, "class_groups", "expected a list of class lists, e.g. [[car, truck]]");
      std::vector<std::string> seen;
      for (const YAML::Node& group : g) {
        if (!group.IsSequence() || group.size() == 0)
          throw key_error(path, where, "class_groups", "each group must be a non-empty list of classes");
        std::vector<std::string> labels;
        for (const YAML::Node& l : group) {
          const std::string label = read_string(l, path, where, "class_groups");
          if (std::find(seen.begin(), seen.end(), label) != seen.end())
            throw key_error(path, where, "class_groups", "class '" + label + "' is in more than one group");
          seen.push_back(label);
          labels.push_back(label);
        }
        config.class_groups.push_back(std::move(labels));
      }
    }
  }
  if (node["track_class"]) {
    const std::string s = read_string(node["track_class"], path, where, "track_class");
    if (s == "last") config.track_class = TrackClassRule::LastDetection;
    else if (s == "vote") config.track_class = TrackClassRule::Vote;
    else throw key_error(path, where, "track_class", "expected last or vote, got '" + s + "'");
  }
  if (node["rule"]) {
    const std::string s = read_string(node["rule"], path, where, "rule");
    if (s == "yes_threshold") config.rule = FeasibilityRule::YesThresholdBefore;
    else if (s == "threshold_after") config.rule = FeasibilityRule::ThresholdAfter;
    else throw key_error(path, where, "rule", "expected yes_threshold or threshold_after, got '" + s + "'");
  }
  if (node["distance_weight"]) {
    config.distance_weight = read_number(node["distance_weight"], path, where, "distance_weight");
    if (config.distance_weight < 0) throw key_error(path, where, "distance_weight", "must be >= 0");
  }
  if (node["motion"]) {
    const std::string s = read_string(node["motion"], path, where, "motion");
    if (s == "none") config.motion.model = MotionModel::None;
    else if (s == "constant_velocity") config.motion.model = MotionModel::ConstantVelocity;
    else throw key_error(path, where, "motion", "expected none or constant_velocity, got '" + s + "'");
  }
  if (node["report"]) {
    const std::string s = read_string(node["report"], path, where, "report");
    if (s == "detection") config.motion.report = ReportedBox::Detection;
    else if (s == "state") config.motion.report = ReportedBox::State;
    else throw key_error(path, where, "report", "expected detection or state, got '" + s + "'");
  }
  if (config.motion.report == ReportedBox::State && config.motion.model != MotionModel::ConstantVelocity)
    throw key_error(path, where, "report", "state needs motion: constant_velocity (there is no state to report)");
  if (node["warmup_output"]) config.warmup_output = read_bool(node["warmup_output"], path, where, "warmup_output");
  if (node["output_score"]) {
    const std::string s = read_string(node["output_score"], path, where, "output_score");
    if (s == "frame") config.output_score = OutputScore::Frame;
    else if (s == "track_mean") config.output_score = OutputScore::TrackMean;
    else throw key_error(path, where, "output_score", "expected frame or track_mean, got '" + s + "'");
  }
  // Top-level class keys set the defaults and override every class set by an earlier layer.
  apply_class_keys(node, path, where, config.defaults);
  for (auto& [_, c] : config.classes) apply_class_keys(node, path, where, c);

  if (const YAML::Node cls = node["classes"]) {
    if (!cls.IsMap()) throw key_error(path, where, "classes", "expected a mapping of class: settings");
    for (const auto& kv : cls) {
      const std::string label = kv.first.as<std::string>();
      const std::string sub = where + ".classes." + label;
      check_known_keys(kv.second, path, sub, kClassKeys);
      auto [it, inserted] = config.classes.try_emplace(label, config.defaults);
      apply_class_keys(kv.second, path, sub, it->second);
    }
  }
}

TrackerConfig parse_tracker_config(const YAML::Node& node, const std::string& path, const std::string& where) {
  TrackerConfig c;
  apply_tracker_config(node, path, where, c);
  return c;
}

std::string format_tracker_config(const TrackerConfig& c) {
  std::ostringstream o;
  o << "tracker:\n";
  o << "  history: " << c.history_length << "\n";
  o << "  class_gate: " << (c.class_gate ? "true" : "false") << "\n";
  if (!c.class_groups.empty()) {
    o << "  class_groups: [";
    for (std::size_t g = 0; g < c.class_groups.size(); ++g) {
      o << (g ? ", [" : "[");
      for (std::size_t i = 0; i < c.class_groups[g].size(); ++i) o << (i ? ", " : "") << c.class_groups[g][i];
      o << "]";
    }
    o << "]\n";
  }
  o << "  track_class: " << (c.track_class == TrackClassRule::Vote ? "vote" : "last") << "\n";
  o << "  rule: " << to_string(c.rule) << "\n";
  o << "  distance_weight: " << c.distance_weight << "\n";
  o << "  motion: " << to_string(c.motion.model) << "\n";
  o << "  report: " << to_string(c.motion.report) << "\n";
  o << "  warmup_output: " << (c.warmup_output ? "true" : "false") << "\n";
  o << "  output_score: " << (c.output_score == OutputScore::TrackMean ? "track_mean" : "frame") << "\n";
  format_class(o, c.defaults, "  ");
  if (!c.classes.empty()) {
    o << "  classes:\n";
    for (const auto& [label, cc] : c.classes) {
      o << "    " << label << ":\n";
      format_class(o, cc, "      ");
    }
  }
  return o.str();
}

}  // namespace nova
