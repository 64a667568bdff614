#include "nova/sim/sim_config.hpp"

#include <algorithm>
#include <cmath>

#include "nova/core/error.hpp"

namespace nova::sim {
namespace {

struct Ctx {
  const std::string& path;
  std::string section;
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw Error(path + ": " + section + "." + key + ": " + msg);
  }
};

template <typename T>
T as(const YAML::Node& n, const Ctx& c, const std::string& key) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    c.fail(key, "wrong type");
  }
}

double number(const YAML::Node& n, const std::string& key, double v, const Ctx& c, double lo, double hi) {
  if (!n[key]) return v;
  const double x = as<double>(n[key], c, key);
  if (!std::isfinite(x) || x < lo || x > hi)
    c.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(x));
  return x;
}

int integer(const YAML::Node& n, const std::string& key, int v, const Ctx& c, int lo, int hi) {
  if (!n[key]) return v;
  const int x = as<int>(n[key], c, key);
  if (x < lo || x > hi) c.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::vector<std::pair<std::string, double>> weights(const YAML::Node& n, const std::string& key, const Ctx& c) {
  std::vector<std::pair<std::string, double>> out;
  if (!n[key]) return out;
  if (!n[key].IsMap()) c.fail(key, "expected a mapping of name: weight");
  double sum = 0;
  for (const auto& kv : n[key]) {
    const std::string name = as<std::string>(kv.first, c, key);
    const double w = as<double>(kv.second, c, key + "." + name);
    if (!std::isfinite(w) || w < 0) c.fail(key + "." + name, "weight must be >= 0");
    out.emplace_back(name, w);
    sum += w;
  }
  if (sum <= 0) c.fail(key, "weights sum to 0");
  return out;
}

std::array<double, 3> triple(const YAML::Node& n, const std::string& key, std::array<double, 3> v, const Ctx& c,
                             double lo) {
  if (!n[key]) return v;
  const auto x = as<std::vector<double>>(n[key], c, key);
  if (x.size() != 3) c.fail(key, "expected [l, w, h]");
  for (double e : x)
    if (!std::isfinite(e) || e < lo) c.fail(key, "values must be >= " + std::to_string(lo));
  return {x[0], x[1], x[2]};
}

// base/novel/unlisted scalars; unlisted defaults to novel when only base and novel are given.
PerGroup<double> per_group(const YAML::Node& n, const std::string& key, PerGroup<double> v, const Ctx& c,
                           double lo, double hi) {
  if (!n[key]) return v;
  const YAML::Node g = n[key];
  check_known_keys(g, c.path, c.section + "." + key, {"base", "novel", "unlisted"});
  const Ctx sub{c.path, c.section + "." + key};
  v.base = number(g, "base", v.base, sub, lo, hi);
  v.novel = number(g, "novel", v.novel, sub, lo, hi);
  v.unlisted = number(g, "unlisted", g["novel"] && !g["unlisted"] ? v.novel : v.unlisted, sub, lo, hi);
  return v;
}

PerGroup<std::vector<double>> per_group_curve(const YAML::Node& n, const std::string& key,
                                              PerGroup<std::vector<double>> v, size_t knots, const Ctx& c,
                                              double lo, double hi) {
  if (n[key]) {
    const YAML::Node g = n[key];
    check_known_keys(g, c.path, c.section + "." + key, {"base", "novel", "unlisted"});
    const Ctx sub{c.path, c.section + "." + key};
    auto read = [&](const char* k, std::vector<double>& out) {
      if (g[k]) out = as<std::vector<double>>(g[k], sub, k);
    };
    read("base", v.base);
    read("novel", v.novel);
    if (g["unlisted"]) read("unlisted", v.unlisted);
    else if (g["novel"]) v.unlisted = v.novel;
  }
  for (auto [name, vec] : {std::pair<const char*, const std::vector<double>*>{"base", &v.base},
                           {"novel", &v.novel}, {"unlisted", &v.unlisted}}) {
    const std::string k = key + "." + name;
    if (vec->size() != knots)
      c.fail(k, "expected " + std::to_string(knots) + " values (one per range knot), got " +
                    std::to_string(vec->size()));
    for (double x : *vec)
      if (!std::isfinite(x) || x < lo || x > hi) c.fail(k, "values must be in [" + std::to_string(lo) + ", " +
                                                              std::to_string(hi) + "]");
  }
  return v;
}

MotionKind parse_motion(const std::string& s, const Ctx& c, const std::string& key) {
  if (s == "vehicle") return MotionKind::Vehicle;
  if (s == "cyclist") return MotionKind::Cyclist;
  if (s == "pedestrian") return MotionKind::Pedestrian;
  c.fail(key, "unknown motion '" + s + "' (vehicle, cyclist, pedestrian)");
}

SimClass parse_class(const YAML::Node& n, size_t i, const Ctx& parent) {
  const Ctx c{parent.path, parent.section + ".classes[" + std::to_string(i) + "]"};
  if (!n.IsMap()) c.fail("name", "expected a mapping");
  check_known_keys(n, c.path, c.section,
                   {"name", "weight", "motion", "size", "size_std", "speed", "speed_std", "parked_fraction", "labels",
                    "kitti_type", "v2x_type"});
  SimClass k;
  if (!n["name"]) c.fail("name", "missing");
  k.name = normalise_label(as<std::string>(n["name"], c, "name"));
  k.weight = number(n, "weight", k.weight, c, 0, 1e6);
  if (n["motion"]) k.motion = parse_motion(as<std::string>(n["motion"], c, "motion"), c, "motion");
  k.size = triple(n, "size", k.size, c, 0.05);
  k.size_std = triple(n, "size_std", k.size_std, c, 0.0);
  k.speed = number(n, "speed", k.speed, c, 0, 60);
  k.speed_std = number(n, "speed_std", k.speed_std, c, 0, 30);
  k.parked_fraction = number(n, "parked_fraction", k.parked_fraction, c, 0, 1);
  k.labels = weights(n, "labels", c);
  if (k.labels.empty()) k.labels = {{k.name, 1.0}};
  if (n["kitti_type"]) k.kitti_type = as<std::string>(n["kitti_type"], c, "kitti_type");
  if (n["v2x_type"]) k.v2x_type = as<std::string>(n["v2x_type"], c, "v2x_type");
  return k;
}

}  // namespace

double interpolate(const std::vector<double>& knots, const std::vector<double>& values, double x) {
  NOVA_ASSERT(!knots.empty() && knots.size() == values.size());
  if (x <= knots.front()) return values.front();
  for (size_t i = 1; i < knots.size(); ++i) {
    if (x <= knots[i]) {
      const double t = (x - knots[i - 1]) / (knots[i] - knots[i - 1]);
      return values[i - 1] + t * (values[i] - values[i - 1]);
    }
  }
  return values.back();
}

const SimClass* find_class(const SceneConfig& c, const std::string& name) {
  for (const auto& k : c.classes)
    if (k.name == name) return &k;
  return nullptr;
}

std::string motion_name(MotionKind m) {
  switch (m) {
    case MotionKind::Vehicle: return "vehicle";
    case MotionKind::Cyclist: return "cyclist";
    case MotionKind::Pedestrian: return "pedestrian";
  }
  return "?";
}

SimConfig load_sim_config(const DatasetPreset& preset) {
  SimConfig cfg;
  const std::string& path = preset.path;
  const YAML::Node s = preset.section("sim");
  if (!s) throw Error(path + ": sim: missing section");
  check_known_keys(s, path, "sim",
                   {"scenes", "seed", "frames", "frame_rate_hz", "objects", "lanes_per_direction", "lane_width",
                    "sidewalk_width", "ego_speed", "ego_stop_and_go_prob", "intersection_prob", "area_behind",
                    "area_ahead", "max_range", "sensor_height", "turn_prob", "lane_change_prob", "stop_and_go_prob",
                    "crossing_prob", "parallel_pairs", "crossing_pairs", "kitti_dontcare_range", "classes"});
  const Ctx c{path, "sim"};
  SceneConfig& sc = cfg.scene;
  sc.scenes = integer(s, "scenes", sc.scenes, c, 1, 1000000);
  if (s["seed"]) sc.seed = as<uint64_t>(s["seed"], c, "seed");
  sc.frames = integer(s, "frames", sc.frames, c, 1, 100000);
  sc.frame_rate_hz = number(s, "frame_rate_hz", sc.frame_rate_hz, c, 0.1, 1000);
  if (s["objects"]) {
    const auto v = as<std::vector<int>>(s["objects"], c, "objects");
    // Objects per scene are simulated and held at once: bounded as nuScenes bounds boxes per sample.
    if (v.size() != 2 || v[0] < 0 || v[1] < v[0] || v[1] > 500)
      c.fail("objects", "expected [min, max] with 0 <= min <= max <= 500");
    sc.objects_min = v[0];
    sc.objects_max = v[1];
  }
  sc.lanes_per_direction = integer(s, "lanes_per_direction", sc.lanes_per_direction, c, 1, 6);
  sc.lane_width = number(s, "lane_width", sc.lane_width, c, 2, 6);
  sc.sidewalk_width = number(s, "sidewalk_width", sc.sidewalk_width, c, 1, 20);
  if (s["ego_speed"]) {
    const auto v = as<std::vector<double>>(s["ego_speed"], c, "ego_speed");
    if (v.size() != 2 || v[0] < 0 || v[1] < v[0] || v[1] > 40) c.fail("ego_speed", "expected [min, max] m/s");
    sc.ego_speed_min = v[0];
    sc.ego_speed_max = v[1];
  }
  sc.ego_stop_and_go_prob = number(s, "ego_stop_and_go_prob", sc.ego_stop_and_go_prob, c, 0, 1);
  sc.intersection_prob = number(s, "intersection_prob", sc.intersection_prob, c, 0, 1);
  sc.area_behind = number(s, "area_behind", sc.area_behind, c, 0, 1000);
  sc.area_ahead = number(s, "area_ahead", sc.area_ahead, c, 1, 1000);
  sc.max_range = number(s, "max_range", sc.max_range, c, 1, 1000);
  sc.sensor_height = number(s, "sensor_height", sc.sensor_height, c, 0, 10);
  sc.turn_prob = number(s, "turn_prob", sc.turn_prob, c, 0, 1);
  sc.lane_change_prob = number(s, "lane_change_prob", sc.lane_change_prob, c, 0, 1);
  sc.stop_and_go_prob = number(s, "stop_and_go_prob", sc.stop_and_go_prob, c, 0, 1);
  sc.crossing_prob = number(s, "crossing_prob", sc.crossing_prob, c, 0, 1);
  sc.parallel_pairs = integer(s, "parallel_pairs", sc.parallel_pairs, c, 0, 1000);
  sc.crossing_pairs = integer(s, "crossing_pairs", sc.crossing_pairs, c, 0, 1000);
  sc.kitti_dontcare_range = number(s, "kitti_dontcare_range", sc.kitti_dontcare_range, c, 0, 1000);
  if (!s["classes"] || !s["classes"].IsSequence() || s["classes"].size() == 0)
    c.fail("classes", "expected a non-empty list of classes");
  for (size_t i = 0; i < s["classes"].size(); ++i) {
    SimClass k = parse_class(s["classes"][i], i, c);
    if (find_class(sc, k.name)) c.fail("classes[" + std::to_string(i) + "].name", "duplicate class '" + k.name + "'");
    sc.classes.push_back(std::move(k));
  }
  double wsum = 0;
  for (const auto& k : sc.classes) wsum += k.weight;
  if (wsum <= 0) c.fail("classes", "class weights sum to 0");

  const YAML::Node d = preset.section("detector");
  DetectorConfig& dc = cfg.detector;
  // Defaults: the shape of an open-vocabulary detector on LiDAR+camera (recall and precision
  // fall with range; Novel classes are found less often, placed worse and scored lower).
  dc.recall = {{0.95, 0.92, 0.82, 0.62, 0.40}, {0.70, 0.60, 0.45, 0.28, 0.15}, {0.60, 0.50, 0.38, 0.22, 0.10}};
  dc.center_sigma = {{0.08, 0.15, 0.28, 0.45, 0.65}, {0.20, 0.35, 0.60, 0.90, 1.20}, {0.25, 0.40, 0.70, 1.00, 1.30}};
  if (d) {
    check_known_keys(d, path, "detector",
                     {"name", "range_knots", "recall", "center_sigma", "size_sigma", "yaw_sigma", "yaw_flip",
                      "score_mean", "score_std", "score_max", "score_range_slope", "min_visible", "visibility_power",
                      "duplicate_prob", "duplicate_offset_sigma", "duplicate_score_scale", "false_positives_per_frame",
                      "fp_range", "fp_fov_deg", "fp_score_mean", "fp_score_std", "fp_score_max", "fp_classes"});
    const Ctx e{path, "detector"};
    if (d["name"]) dc.name = as<std::string>(d["name"], e, "name");
    if (dc.name.empty() || dc.name.find('/') != std::string::npos) e.fail("name", "must be a plain folder name");
    if (d["range_knots"]) {
      dc.range_knots = as<std::vector<double>>(d["range_knots"], e, "range_knots");
      if (dc.range_knots.size() < 2) e.fail("range_knots", "need at least 2 knots");
      for (size_t i = 0; i < dc.range_knots.size(); ++i)
        if (!std::isfinite(dc.range_knots[i]) || dc.range_knots[i] < 0 ||
            (i > 0 && dc.range_knots[i] <= dc.range_knots[i - 1]))
          e.fail("range_knots", "must be increasing and >= 0");
    }
    const size_t nk = dc.range_knots.size();
    dc.recall = per_group_curve(d, "recall", dc.recall, nk, e, 0, 1);
    dc.center_sigma = per_group_curve(d, "center_sigma", dc.center_sigma, nk, e, 0, 100);
    dc.size_sigma = per_group(d, "size_sigma", dc.size_sigma, e, 0, 1);
    dc.yaw_sigma = per_group(d, "yaw_sigma", dc.yaw_sigma, e, 0, 3.2);
    dc.yaw_flip = per_group(d, "yaw_flip", dc.yaw_flip, e, 0, 1);
    dc.score_mean = per_group(d, "score_mean", dc.score_mean, e, -20, 20);
    dc.score_std = per_group(d, "score_std", dc.score_std, e, 0, 20);
    dc.score_max = per_group(d, "score_max", dc.score_max, e, 0, 1);
    dc.score_range_slope = number(d, "score_range_slope", dc.score_range_slope, e, 0, 10);
    dc.min_visible = number(d, "min_visible", dc.min_visible, e, 0, 1);
    dc.visibility_power = number(d, "visibility_power", dc.visibility_power, e, 0, 10);
    dc.duplicate_prob = per_group(d, "duplicate_prob", dc.duplicate_prob, e, 0, 1);
    dc.duplicate_offset_sigma = number(d, "duplicate_offset_sigma", dc.duplicate_offset_sigma, e, 0, 100);
    dc.duplicate_score_scale = number(d, "duplicate_score_scale", dc.duplicate_score_scale, e, 0, 1);
    dc.false_positives_per_frame = number(d, "false_positives_per_frame", dc.false_positives_per_frame, e, 0, 1000);
    if (d["fp_range"]) {
      const auto v = as<std::vector<double>>(d["fp_range"], e, "fp_range");
      if (v.size() != 2 || v[0] < 0 || v[1] <= v[0]) e.fail("fp_range", "expected [min, max] m");
      dc.fp_range_min = v[0];
      dc.fp_range_max = v[1];
    }
    dc.fp_fov_deg = number(d, "fp_fov_deg", dc.fp_fov_deg, e, 1, 360);
    dc.fp_score_mean = number(d, "fp_score_mean", dc.fp_score_mean, e, -20, 20);
    dc.fp_score_std = number(d, "fp_score_std", dc.fp_score_std, e, 0, 20);
    dc.fp_score_max = number(d, "fp_score_max", dc.fp_score_max, e, 0, 1);
    dc.fp_classes = weights(d, "fp_classes", e);
    for (const auto& [name, w] : dc.fp_classes)
      if (!find_class(sc, normalise_label(name))) e.fail("fp_classes." + name, "not a class of sim.classes");
    for (auto& [name, w] : dc.fp_classes) name = normalise_label(name);
  }
  if (dc.fp_classes.empty())
    for (const auto& k : sc.classes) dc.fp_classes.emplace_back(k.name, k.weight);
  return cfg;
}

}  // namespace nova::sim
