#include "nova/assoc/kinematic_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"

namespace nova {
namespace {

bool is_distance(AffinityMetric m) { return m == AffinityMetric::Distance3D || m == AffinityMetric::DistanceBev; }

Error key_error(const std::string& path, const std::string& where, const std::string& msg) {
  return Error(path + ": " + where + ": " + msg);
}

ClassAffinity parse_affinity(const YAML::Node& n, const std::string& path, const std::string& where,
                             ClassAffinity a) {
  check_known_keys(n, path, where, {"metric", "threshold", "noise"});
  if (const YAML::Node m = n["metric"]) {
    const std::string s = m.IsScalar() ? m.Scalar() : "";
    if (s == "giou_3d") a.metric = AffinityMetric::GIoU3D;
    else if (s == "iou_3d") a.metric = AffinityMetric::IoU3D;
    else if (s == "dist_3d") a.metric = AffinityMetric::Distance3D;
    else if (s == "dist_bev") a.metric = AffinityMetric::DistanceBev;
    else throw key_error(path, where + ".metric", "expected giou_3d, iou_3d, dist_3d or dist_bev, got '" + s + "'");
  }
  if (const YAML::Node t = n["threshold"]) {
    try {
      a.threshold = t.as<double>();
    } catch (const YAML::Exception&) {
      throw key_error(path, where + ".threshold", "expected a number");
    }
    if (!std::isfinite(a.threshold)) throw key_error(path, where + ".threshold", "must be finite");
  }
  const double t = a.threshold;
  if (a.metric == AffinityMetric::GIoU3D && (t < -1 || t > 1))
    throw key_error(path, where + ".threshold", "GIoU threshold must be in [-1, 1]");
  if (a.metric == AffinityMetric::IoU3D && (t < 0 || t > 1))
    throw key_error(path, where + ".threshold", "IoU threshold must be in [0, 1]");
  if (is_distance(a.metric) && t <= 0)
    throw key_error(path, where + ".threshold", "distance threshold must be > 0 [m]");
  return a;
}

template <std::size_t N>
void read_diag(const YAML::Node& n, const std::string& path, const std::string& where, std::array<double, N>& out) {
  if (!n) return;
  std::vector<double> v;
  try {
    v = n.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw key_error(path, where, "expected a list of " + std::to_string(N) + " numbers");
  }
  if (v.size() != N) throw key_error(path, where, "expected " + std::to_string(N) + " values, got " + std::to_string(v.size()));
  for (std::size_t i = 0; i < N; ++i) {
    if (!(v[i] > 0) || !std::isfinite(v[i])) throw key_error(path, where, "values must be finite and > 0");
    out[i] = v[i];
  }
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
  check_known_keys(node, path, where, {"distance_scale", "report", "noise", "default", "classes", "tracker"});
  if (const YAML::Node r = node["report"]) {
    const std::string v = r.IsScalar() ? r.Scalar() : "";
    if (v == "state") c.motion.report = ReportedBox::State;
    else if (v == "detection") c.motion.report = ReportedBox::Detection;
    else throw key_error(path, where + ".report", "expected state or detection, got '" + v + "'");
  }
  if (const YAML::Node s = node["distance_scale"]) {
    try {
      c.distance_scale = s.as<double>();
    } catch (const YAML::Exception&) {
      throw key_error(path, where + ".distance_scale", "expected a number");
    }
    if (!(c.distance_scale > 0) || !std::isfinite(c.distance_scale))
      throw key_error(path, where + ".distance_scale", "must be > 0 [m]");
  }
  auto read_noise = [&](const YAML::Node& n, const std::string& w, KalmanNoise& out) {
    check_known_keys(n, path, w, {"p0", "q", "r"});
    read_diag(n["p0"], path, w + ".p0", out.p0);
    read_diag(n["q"], path, w + ".q", out.q);
    read_diag(n["r"], path, w + ".r", out.r);
  };
  if (const YAML::Node n = node["noise"]) read_noise(n, where + ".noise", c.motion.noise);
  if (const YAML::Node d = node["default"]) c.defaults = parse_affinity(d, path, where + ".default", c.defaults);
  if (const YAML::Node cls = node["classes"]) {
    if (!cls.IsMap()) throw key_error(path, where + ".classes", "expected a mapping of class: {metric, threshold}");
    for (const auto& kv : cls) {
      const std::string label = kv.first.as<std::string>();
      c.classes[label] = parse_affinity(kv.second, path, where + ".classes." + label, c.defaults);
      // A class's noise starts from the section's and overrides the diagonals it lists.
      if (const YAML::Node n = kv.second["noise"]) read_noise(n, where + ".classes." + label + ".noise", c.motion.class_noise.try_emplace(label, c.motion.noise).first->second);
    }
  }
  // p = 1 − d / scale saturates at the scale, so a distance threshold must lie below it.
  auto check_scale = [&](const ClassAffinity& a, const std::string& name) {
    if (is_distance(a.metric) && a.threshold >= c.distance_scale)
      throw key_error(path, where + "." + name + ".threshold", "distance threshold must be below distance_scale");
  };
  check_scale(c.defaults, "default");
  for (const auto& [label, a] : c.classes) check_scale(a, "classes." + label);
  return c;
}

std::string format_kinematic_config(const KinematicConfig& c) {
  std::ostringstream o;
  auto list = [&](const auto& arr) {
    o << "[";
    for (std::size_t i = 0; i < arr.size(); ++i) o << (i ? ", " : "") << arr[i];
    o << "]";
  };
  o << "kinematic:\n  distance_scale: " << c.distance_scale << "\n  report: "
    << to_string(c.motion.report) << "\n  noise:\n    p0: ";
  list(c.motion.noise.p0);
  o << "\n    q: ";
  list(c.motion.noise.q);
  o << "\n    r: ";
  list(c.motion.noise.r);
  o << "\n  default: {metric: " << to_string(c.defaults.metric) << ", threshold: " << c.defaults.threshold << "}\n";
  if (!c.classes.empty()) o << "  classes:\n";
  for (const auto& [label, a] : c.classes) {
    o << "    " << label << ": {metric: " << to_string(a.metric) << ", threshold: " << a.threshold
      << "}  # p_yes >= " << c.to_p(a.metric, a.threshold) << "\n";
    if (auto it = c.motion.class_noise.find(label); it != c.motion.class_noise.end()) {
      o << "    " << label << ".noise: {p0: ";
      list(it->second.p0);
      o << ", q: ";
      list(it->second.q);
      o << ", r: ";
      list(it->second.r);
      o << "}\n";
    }
  }
  return o.str();
}

}  // namespace nova
