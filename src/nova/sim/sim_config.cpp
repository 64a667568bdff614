#include "nova/sim/sim_config.hpp"

#include <algorithm>
#include <cmath>

#include "nova/core/error.hpp"
#include "nova/data/config_keys.hpp"

namespace nova::sim {
namespace {

using S = SceneConfig;
using C = SimClass;
using D = DetectorConfig;

// `[min, max]` into two fields: numbers (T = double) or integers (int); `ok` is the preset's
// condition on the pair and `message` its error.
template <class Config, class T>
ConfigKey<Config> min_max_key(std::string name, T Config::*lo, T Config::*hi, std::string values, bool (*ok)(T, T),
                              std::string message, std::string doc) {
  auto format = [](T v) { return std::is_same_v<T, int> ? std::to_string(v) : format_config_number(v); };
  return {std::move(name), std::move(values), std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) {
            if (!n.IsSequence() || n.size() != 2) throw at.error(message);
            T v[2];
            for (std::size_t i = 0; i < 2; ++i) {
              const std::string key = at.key + "[" + std::to_string(i) + "]";
              const KeyContext e{at.path, at.where, key};
              if constexpr (std::is_same_v<T, int>) v[i] = read_config_int(n[i], e, std::numeric_limits<int>::min(),
                                                                           std::numeric_limits<int>::max());
              else v[i] = read_config_number(n[i], e, NumberRange{});
            }
            if (!ok(v[0], v[1])) throw at.error(message);
            c.*lo = v[0];
            c.*hi = v[1];
          },
          [=](const Config& c) -> std::optional<std::string> { return "[" + format(c.*lo) + ", " + format(c.*hi) + "]"; },
          [=](const Config& c) { return ConfigValue{std::vector<double>{double(c.*lo), double(c.*hi)}}; }};
}

// A mapping name: weight (each >= 0, summing to > 0), in the preset's order.
template <class Config, class Get>
ConfigKey<Config> weights_key(std::string name, Get get, std::string doc) {
  return {std::move(name), "{name: weight >= 0}", std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) {
            if (!n.IsMap()) throw at.error("expected a mapping of name: weight");
            LabelWeights out;
            double sum = 0;
            for (const auto& kv : n) {
              const std::string label = read_config_string(kv.first, at);
              const std::string key = at.key + "." + label;
              out.emplace_back(label, read_config_number(kv.second, KeyContext{at.path, at.where, key}, NumberRange{.min = 0}));
              sum += out.back().second;
            }
            if (sum <= 0) throw at.error("weights sum to 0");
            get(c) = std::move(out);
          },
          [=](const Config& c) -> std::optional<std::string> {
            const LabelWeights& w = get(const_cast<Config&>(c));
            if (w.empty()) return std::nullopt;
            std::string o;
            for (const auto& [label, x] : w) o += (o.empty() ? "" : ", ") + label + ": " + format_config_number(x);
            return "{" + o + "}";
          },
          [=](const Config& c) {
            ConfigFields f;
            for (const auto& [label, x] : get(const_cast<Config&>(c))) f.emplace_back(label, ConfigValue{x});
            return ConfigValue{f};
          }};
}

bool objects_ok(int lo, int hi) { return lo >= 0 && hi >= lo && hi <= 500; }
bool ego_speed_ok(double lo, double hi) { return lo >= 0 && hi >= lo && hi <= 40; }
bool fp_range_ok(double lo, double hi) { return lo >= 0 && hi > lo; }

// `sim:` (besides classes). Table order is the order the keys are read in.
const ConfigKeys<S>& scene_keys() {
  static const ConfigKeys<S> keys = {
      int_key<S>("scenes", [](S& c) -> int& { return c.scenes; }, 1, 1000000, "scenes written (`--scenes` overrides)"),
      uint64_key<S>("seed", [](S& c) -> uint64_t& { return c.seed; }, "random seed (`--seed` overrides)"),
      int_key<S>("frames", [](S& c) -> int& { return c.frames; }, 1, 100000, "frames per scene"),
      number_key<S>("frame_rate_hz", [](S& c) -> double& { return c.frame_rate_hz; }, 0.1, 1000, "[Hz]"),
      // Objects per scene are simulated and held at once: bounded as nuScenes bounds boxes per sample.
      min_max_key<S, int>("objects", &S::objects_min, &S::objects_max, "[min, max], 0 <= min <= max <= 500", objects_ok,
                          "expected [min, max] with 0 <= min <= max <= 500", "objects placed per scene (uniform)"),
      int_key<S>("lanes_per_direction", [](S& c) -> int& { return c.lanes_per_direction; }, 1, 6, "lanes each way"),
      number_key<S>("lane_width", [](S& c) -> double& { return c.lane_width; }, 2, 6, "[m]"),
      number_key<S>("sidewalk_width", [](S& c) -> double& { return c.sidewalk_width; }, 1, 20,
                    "[m], beyond a 1 m curb strip where cars park"),
      min_max_key<S, double>("ego_speed", &S::ego_speed_min, &S::ego_speed_max, "[min, max], 0 <= min <= max <= 40",
                             ego_speed_ok, "expected [min, max] m/s", "the ego vehicle's speed range [m/s]"),
      number_key<S>("ego_stop_and_go_prob", [](S& c) -> double& { return c.ego_stop_and_go_prob; }, 0, 1,
                    "P(the ego stops and starts again)"),
      number_key<S>("intersection_prob", [](S& c) -> double& { return c.intersection_prob; }, 0, 1,
                    "P(a crossing road ahead of the ego)"),
      number_key<S>("area_behind", [](S& c) -> double& { return c.area_behind; }, 0, 1000,
                    "spawn window behind the ego's path [m]"),
      number_key<S>("area_ahead", [](S& c) -> double& { return c.area_ahead; }, 1, 1000, "spawn window ahead of it [m]"),
      number_key<S>("max_range", [](S& c) -> double& { return c.max_range; }, 1, 1000,
                    "ground truth kept within this bird's-eye-view range of the sensor [m]"),
      number_key<S>("sensor_height", [](S& c) -> double& { return c.sensor_height; }, 0, 10, "LiDAR above ground [m]"),
      number_key<S>("turn_prob", [](S& c) -> double& { return c.turn_prob; }, 0, 1,
                    "P(a moving vehicle turns at the intersection)"),
      number_key<S>("lane_change_prob", [](S& c) -> double& { return c.lane_change_prob; }, 0, 1,
                    "P(a moving vehicle changes lanes)"),
      number_key<S>("stop_and_go_prob", [](S& c) -> double& { return c.stop_and_go_prob; }, 0, 1,
                    "P(a moving vehicle stops and starts again)"),
      number_key<S>("crossing_prob", [](S& c) -> double& { return c.crossing_prob; }, 0, 1,
                    "P(a pedestrian crosses the road)"),
      int_key<S>("parallel_pairs", [](S& c) -> int& { return c.parallel_pairs; }, 0, 1000,
                 "identity-switch traps per scene: same-class vehicles side by side in adjacent lanes"),
      int_key<S>("crossing_pairs", [](S& c) -> int& { return c.crossing_pairs; }, 0, 1000,
                 "identity-switch traps per scene: pedestrians walking into each other on one line"),
      number_key<S>("kitti_dontcare_range", [](S& c) -> double& { return c.kitti_dontcare_range; }, 0, 1000,
                    "KITTI writer: objects farther than this are DontCare regions [m]"),
  };
  return keys;
}

// One entry of `sim.classes`.
const ConfigKeys<C>& class_keys() {
  static const ConfigKeys<C> keys = {
      string_key<C>("name", [](C& k) -> std::string& { return k.name; }, "class name", "",
                    "the ground-truth class (required; normalised as preset labels are)"),
      number_key<C>("weight", [](C& k) -> double& { return k.weight; }, 0, 1e6, "relative frequency among spawned objects"),
      enum_key<C, MotionKind>("motion", [](C& k) -> MotionKind& { return k.motion; },
                              {{motion_name(MotionKind::Vehicle), MotionKind::Vehicle},
                               {motion_name(MotionKind::Cyclist), MotionKind::Cyclist},
                               {motion_name(MotionKind::Pedestrian), MotionKind::Pedestrian}},
                              "how it moves (and where it is placed)"),
      number_list_key<C>("size", [](C& k) -> auto& { return k.size; }, NumberRange{.min = 0.05}, "mean [l, w, h] [m]"),
      number_list_key<C>("size_std", [](C& k) -> auto& { return k.size_std; }, NumberRange{.min = 0},
                         "σ of [l, w, h] [m]"),
      number_key<C>("speed", [](C& k) -> double& { return k.speed; }, 0, 60, "cruise speed [m/s]"),
      number_key<C>("speed_std", [](C& k) -> double& { return k.speed_std; }, 0, 30, "[m/s]"),
      number_key<C>("parked_fraction", [](C& k) -> double& { return k.parked_fraction; }, 0, 1,
                    "vehicles parked at the curb, pedestrians standing"),
      weights_key<C>("labels", [](C& k) -> LabelWeights& { return k.labels; },
                     "what the detector calls it, e.g. {car: 0.6, sedan: 0.2, vehicle: 0.2}; none = {name: 1}"),
      string_key<C>("kitti_type", [](C& k) -> std::string& { return k.kitti_type; }, "string", "",
                    "KITTI label_02 type (\"Car\", \"Van\", \"DontCare\"); none = not writable as KITTI"),
      string_key<C>("v2x_type", [](C& k) -> std::string& { return k.v2x_type; }, "string", "",
                    "V2X-Seq-SPD type (\"Car\", \"Bus\"); none = the name capitalised"),
  };
  return keys;
}

// {base, novel, unlisted} of a number or a curve (one value per range knot), each in `range`;
// unlisted follows novel when only novel is given.
template <class T>
ConfigKey<D> per_group_key(std::string name, PerGroup<T> D::*field, NumberRange range, std::string doc) {
  using G = PerGroup<T>;
  auto group = [&](std::string g, T G::*member, std::string what) {
    if constexpr (std::is_same_v<T, double>)
      return number_key<G>(std::move(g), [member](G& p) -> T& { return p.*member; }, range, std::move(what));
    else
      return number_list_key<G>(std::move(g), [member](G& p) -> T& { return p.*member; }, range, std::move(what));
  };
  const ConfigKeys<G> groups = {group("base", &G::base, "Base classes"), group("novel", &G::novel, "Novel classes"),
                                group("unlisted", &G::unlisted, "classes in neither list")};
  const std::string values = "{base, novel, unlisted}: " + groups.keys().front().values;
  ConfigKey<D> k = block_key<D>(std::move(name), [field](D& c) -> G& { return c.*field; }, groups, std::move(doc));
  k.values = values;
  k.rows = nullptr;  // one row: the three groups share the range
  k.read = [read = k.read, field](const YAML::Node& n, const KeyContext& at, D& c) {
    read(n, at, c);
    if (n["novel"] && !n["unlisted"]) (c.*field).unlisted = (c.*field).novel;
  };
  return k;
}

// `detector:`. Table order is the order the keys are read in.
const ConfigKeys<D>& detector_keys() {
  static const ConfigKeys<D> keys = {
      string_key<D>("name", [](D& c) -> std::string& { return c.name; }, "folder name", "",
                    "detector name (the KITTI / V2X detection folder)"),
      number_list_key<D>("range_knots", [](D& c) -> auto& { return c.range_knots; }, NumberRange{.min = 0},
                         "knots of the piecewise-linear curves below, increasing, at least 2 [m]"),
      per_group_key<std::vector<double>>("recall", &D::recall, NumberRange{.min = 0, .max = 1},
                                         "P(detect \\| fully visible) at each knot"),
      per_group_key<std::vector<double>>("center_sigma", &D::center_sigma, NumberRange{.min = 0, .max = 100},
                                         "σ of the centre noise per axis at each knot [m]"),
      per_group_key<double>("size_sigma", &D::size_sigma, NumberRange{.min = 0, .max = 1}, "relative σ of l, w, h"),
      per_group_key<double>("yaw_sigma", &D::yaw_sigma, NumberRange{.min = 0, .max = 3.2}, "[rad]"),
      per_group_key<double>("yaw_flip", &D::yaw_flip, NumberRange{.min = 0, .max = 1}, "P(yaw + π)"),
      per_group_key<double>("score_mean", &D::score_mean, NumberRange{.min = -20, .max = 20},
                            "score = score_max · sigmoid(N(score_mean, score_std) − score_range_slope · range)"),
      per_group_key<double>("score_std", &D::score_std, NumberRange{.min = 0, .max = 20}, "(see score_mean)"),
      per_group_key<double>("score_max", &D::score_max, NumberRange{.min = 0, .max = 1}, "(see score_mean)"),
      number_key<D>("score_range_slope", [](D& c) -> double& { return c.score_range_slope; }, 0, 10,
                    "on the score's logit [1/m]"),
      number_key<D>("min_visible", [](D& c) -> double& { return c.min_visible; }, 0, 1,
                    "objects less visible than this are never detected"),
      number_key<D>("visibility_power", [](D& c) -> double& { return c.visibility_power; }, 0, 10,
                    "recall × visible^power"),
      per_group_key<double>("duplicate_prob", &D::duplicate_prob, NumberRange{.min = 0, .max = 1},
                            "P(a second box for a detected object)"),
      number_key<D>("duplicate_offset_sigma", [](D& c) -> double& { return c.duplicate_offset_sigma; }, 0, 100,
                    "σ of a duplicate's offset per axis [m]"),
      number_key<D>("duplicate_score_scale", [](D& c) -> double& { return c.duplicate_score_scale; }, 0, 1,
                    "a duplicate's score relative to its object's"),
      number_key<D>("false_positives_per_frame", [](D& c) -> double& { return c.false_positives_per_frame; }, 0, 1000,
                    "Poisson mean"),
      min_max_key<D, double>("fp_range", &D::fp_range_min, &D::fp_range_max, "[min, max], 0 <= min < max", fp_range_ok,
                             "expected [min, max] m", "range of false positives [m]"),
      number_key<D>("fp_fov_deg", [](D& c) -> double& { return c.fp_fov_deg; }, 1, 360,
                    "false positives lie within ±fov/2 of straight ahead [deg]"),
      number_key<D>("fp_score_mean", [](D& c) -> double& { return c.fp_score_mean; }, -20, 20,
                    "a false positive's score, as score_mean"),
      number_key<D>("fp_score_std", [](D& c) -> double& { return c.fp_score_std; }, 0, 20, "(see fp_score_mean)"),
      number_key<D>("fp_score_max", [](D& c) -> double& { return c.fp_score_max; }, 0, 1, "(see fp_score_mean)"),
      weights_key<D>("fp_classes", [](D& c) -> LabelWeights& { return c.fp_classes; },
                     "sim classes false positives look like (sizes, labels); none = every class at its weight"),
  };
  return keys;
}

SimClass parse_class(const YAML::Node& n, const std::string& path, const std::string& where) {
  check_known_keys(n, path, where, class_keys().names());
  if (!n["name"]) throw Error(path + ": " + where + ".name: missing");
  SimClass k;
  class_keys().apply(n, path, where, k);
  k.name = normalise_label(k.name);
  if (k.labels.empty()) k.labels = {{k.name, 1.0}};
  return k;
}

// Each curve has one value per range knot.
void check_curve(const PerGroup<std::vector<double>>& v, std::size_t knots, const std::string& path,
                 const std::string& where) {
  for (auto [group, values] : {std::pair<const char*, const std::vector<double>*>{"base", &v.base},
                               {"novel", &v.novel}, {"unlisted", &v.unlisted}})
    if (values->size() != knots)
      throw Error(path + ": " + where + "." + group + ": expected " + std::to_string(knots) +
                  " values (one per range knot), got " + std::to_string(values->size()));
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
  check_known_keys(s, path, "sim", joined_names({scene_keys().names(), {"classes"}}));
  SceneConfig& sc = cfg.scene;
  scene_keys().apply(s, path, "sim", sc);
  if (!s["classes"] || !s["classes"].IsSequence() || s["classes"].size() == 0)
    throw Error(path + ": sim.classes: expected a non-empty list of classes");
  for (size_t i = 0; i < s["classes"].size(); ++i) {
    const std::string where = "sim.classes[" + std::to_string(i) + "]";
    SimClass k = parse_class(s["classes"][i], path, where);
    if (find_class(sc, k.name)) throw Error(path + ": " + where + ".name: duplicate class '" + k.name + "'");
    sc.classes.push_back(std::move(k));
  }
  double wsum = 0;
  for (const auto& k : sc.classes) wsum += k.weight;
  if (wsum <= 0) throw Error(path + ": sim.classes: class weights sum to 0");

  DetectorConfig& dc = cfg.detector;  // the struct's defaults, then the section's keys
  if (const YAML::Node d = preset.section("detector")) {
    auto fail = [&](const std::string& key, const std::string& msg) { return Error(path + ": detector." + key + ": " + msg); };
    detector_keys().apply_block(d, path, "detector", dc);
    if (dc.name.empty() || dc.name.find('/') != std::string::npos) throw fail("name", "must be a plain folder name");
    if (dc.range_knots.size() < 2) throw fail("range_knots", "need at least 2 knots");
    for (size_t i = 1; i < dc.range_knots.size(); ++i)
      if (dc.range_knots[i] <= dc.range_knots[i - 1]) throw fail("range_knots", "must be increasing and >= 0");
    check_curve(dc.recall, dc.range_knots.size(), path, "detector.recall");
    check_curve(dc.center_sigma, dc.range_knots.size(), path, "detector.center_sigma");
    for (const auto& [name, w] : dc.fp_classes)
      if (!find_class(sc, normalise_label(name))) throw fail("fp_classes." + name, "not a class of sim.classes");
    for (auto& [name, w] : dc.fp_classes) name = normalise_label(name);
  }
  if (dc.fp_classes.empty())
    for (const auto& k : sc.classes) dc.fp_classes.emplace_back(k.name, k.weight);
  return cfg;
}

std::string format_sim_config(const SimConfig& c) {
  std::string o = "sim:\n" + scene_keys().write(c.scene, "  ") + "  classes:\n";
  for (const auto& k : c.scene.classes) o += "    - {" + class_keys().write_inline(k) + "}\n";
  return o + "detector:\n" + detector_keys().write(c.detector, "  ");
}

std::string sim_scene_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + scene_keys().reference_rows() +
         reference_row("classes", "list of class mappings", "(none)", "the kinds of object placed (required, non-empty)") +
         class_keys().reference_rows("classes[].");
}

std::string sim_detector_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + detector_keys().reference_rows();
}

}  // namespace nova::sim
