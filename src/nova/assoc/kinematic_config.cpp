#include "nova/assoc/kinematic_config.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/config_keys.hpp"
#include "nova/data/preset.hpp"

namespace nova {
namespace {

using K = KinematicConfig;
using A = ClassAffinity;
using N = KalmanNoise;

bool is_distance(AffinityMetric m) { return m == AffinityMetric::Distance3D || m == AffinityMetric::DistanceBev; }

// The Kalman filters' diagonals: `noise:` of the section, and of a class (from the section's).
const ConfigKeys<N>& noise_keys() {
  static const NumberRange kPositive{.min = 0, .open_min = true};
  static const ConfigKeys<N> keys = {
      number_list_key<N>("p0", [](N& n) -> auto& { return n.p0; }, kPositive,
                         "initial state covariance (x, y, z, yaw, l, w, h, vx, vy, vz)"),
      number_list_key<N>("q", [](N& n) -> auto& { return n.q; }, kPositive, "process noise (same order)"),
      number_list_key<N>("r", [](N& n) -> auto& { return n.r; }, kPositive, "measurement noise (x, y, z, yaw, l, w, h)"),
  };
  return keys;
}

// `default:` and each class under `classes:` (which may also set `noise:`).
const ConfigKeys<A>& affinity_keys() {
  static const ConfigKeys<A> keys = {
      enum_key<A, AffinityMetric>("metric", [](A& a) -> AffinityMetric& { return a.metric; },
                                  enum_words({AffinityMetric::GIoU3D, AffinityMetric::IoU3D, AffinityMetric::Distance3D,
                                              AffinityMetric::DistanceBev}),
                                  "affinity of a track's prediction and a detection: p_yes = (g + 1) / 2, iou, or "
                                  "1 − d / distance_scale (3D or bird's-eye-view centre distance)"),
      number_key<A>("threshold", [](A& a) -> double& { return a.threshold; }, -kNoMax, kNoMax,
                    "the affinity a match needs, in the metric's units: GIoU in [-1, 1], IoU in [0, 1], a distance "
                    "> 0 and below distance_scale [m]"),
  };
  return keys;
}

// The section's own keys (besides classes and tracker). Table order is the dump's order.
const ConfigKeys<K>& section_keys() {
  static const ConfigKeys<K> keys = {
      number_key<K>("distance_scale", [](K& c) -> double& { return c.distance_scale; },
                    NumberRange{.min = 0, .open_min = true},
                    "p_yes = 1 − d / distance_scale for the distance metrics, clipped to [0, 1] [m]"),
      enum_key<K, ReportedBox>("report", [](K& c) -> ReportedBox& { return c.motion.report; },
                               enum_words({ReportedBox::State, ReportedBox::Detection}),
                               "box of a matched track: its Kalman state (AB3DMOT) or its detection"),
      block_key<K>("noise", [](K& c) -> N& { return c.motion.noise; }, noise_keys(),
                   "the constant-velocity Kalman filters' diagonals (a class's `noise:` starts from these)"),
      block_key<K>("default", [](K& c) -> A& { return c.defaults; }, affinity_keys(),
                   "metric and threshold of the classes not under `classes:` (and where those start from)"),
  };
  return keys;
}

// The threshold's range depends on the metric (and, for distances, on distance_scale: below).
void check_threshold(const ClassAffinity& a, const std::string& path, const std::string& where) {
  auto fail = [&](const std::string& msg) { return Error(path + ": " + where + ".threshold: " + msg); };
  const double t = a.threshold;
  if (a.metric == AffinityMetric::GIoU3D && (t < -1 || t > 1)) throw fail("GIoU threshold must be in [-1, 1]");
  if (a.metric == AffinityMetric::IoU3D && (t < 0 || t > 1)) throw fail("IoU threshold must be in [0, 1]");
  if (is_distance(a.metric) && t <= 0) throw fail("distance threshold must be > 0 [m]");
}

}  // namespace

const char* to_string(AffinityMetric m) {
  switch (m) {
    case AffinityMetric::GIoU3D: return "giou_3d";
    case AffinityMetric::IoU3D: return "iou_3d";
    case AffinityMetric::Distance3D: return "dist_3d";
    case AffinityMetric::DistanceBev: return "dist_bev";
  }
  return "?";
}

const ClassAffinity& KinematicConfig::for_class(const std::string& label) const {
  auto it = classes.find(label);
  return it == classes.end() ? defaults : it->second;
}

double KinematicConfig::to_p(AffinityMetric m, double a) const {
  switch (m) {
    case AffinityMetric::GIoU3D: return std::clamp((a + 1.0) * 0.5, 0.0, 1.0);
    case AffinityMetric::IoU3D: return std::clamp(a, 0.0, 1.0);
    case AffinityMetric::Distance3D:
    case AffinityMetric::DistanceBev: return std::clamp(1.0 - a / distance_scale, 0.0, 1.0);
  }
  return 0;
}

double KinematicConfig::threshold_p(const std::string& label) const {
  const ClassAffinity& a = for_class(label);
  return to_p(a.metric, a.threshold);
}

KinematicConfig parse_kinematic_config(const YAML::Node& node, const std::string& path, const std::string& where) {
  KinematicConfig c;
  if (!node || node.IsNull()) return c;
  check_known_keys(node, path, where, joined_names({section_keys().names(), {"classes", "tracker"}}));
  section_keys().apply(node, path, where, c);
  check_threshold(c.defaults, path, where + ".default");
  if (const YAML::Node cls = node["classes"]) {
    if (!cls.IsMap()) throw Error(path + ": " + where + ".classes: expected a mapping of class: {metric, threshold}");
    std::vector<std::string> class_keys = affinity_keys().names();
    class_keys.push_back("noise");
    for (const auto& kv : cls) {
      const std::string label = kv.first.as<std::string>();
      const std::string sub = where + ".classes." + label;
      check_known_keys(kv.second, path, sub, class_keys);
      ClassAffinity a = c.defaults;  // a class starts from `default:`
      affinity_keys().apply(kv.second, path, sub, a);
      check_threshold(a, path, sub);
      c.classes[label] = a;
      // A class's noise starts from the section's and overrides the diagonals it lists.
      if (const YAML::Node n = kv.second["noise"])
        noise_keys().apply_block(n, path, sub + ".noise", c.motion.class_noise.try_emplace(label, c.motion.noise).first->second);
    }
  }
  // p = 1 − d / scale saturates at the scale, so a distance threshold must lie below it.
  auto check_scale = [&](const ClassAffinity& a, const std::string& name) {
    if (is_distance(a.metric) && a.threshold >= c.distance_scale)
      throw Error(path + ": " + where + "." + name + ".threshold: distance threshold must be below distance_scale");
  };
  check_scale(c.defaults, "default");
  for (const auto& [label, a] : c.classes) check_scale(a, "classes." + label);
  return c;
}

std::string format_kinematic_config(const KinematicConfig& c) {
  std::string o = "kinematic:\n" + section_keys().write(c, "  ");
  if (!c.classes.empty()) o += "  classes:\n";
  for (const auto& [label, a] : c.classes) {
    std::string block = affinity_keys().write_inline(a);
    if (auto it = c.motion.class_noise.find(label); it != c.motion.class_noise.end())
      block += ", noise: {" + noise_keys().write_inline(it->second) + "}";
    o += "    " + label + ": {" + block + "}  # p_yes >= " + format_config_number(c.to_p(a.metric, a.threshold)) + "\n";
  }
  return o;
}

std::string kinematic_config_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + section_keys().reference_rows() +
         reference_row("classes", "{class: {metric, threshold, noise}}", "(none)",
                       "per class: `default:`'s keys (from `default:`), and `noise:` (from the section's)") +
         reference_row("tracker", "tracker keys", "(none)",
                       "overrides of the `tracker:` section for this scorer (its motion is set here: report, noise)");
}

}  // namespace nova
