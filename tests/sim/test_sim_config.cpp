// The simulator's `sim:` and `detector:` sections read by their key tables: every key round-trips
// through format_sim_config, every configs/sim preset keeps its settings, and a bad value or an
// unknown key is one line naming the file and the key.
#include <gtest/gtest.h>

#include <string>

#include "preset_file.hpp"
#include "nova/sim/sim_config.hpp"

using namespace nova;
using namespace nova::sim;

namespace {

SimConfig load(const std::string& body) {
  return nova::testing::with_preset("s.yaml", body, [](const DatasetPreset& p) { return load_sim_config(p); });
}

std::string error_of(const std::string& body) {
  return nova::testing::preset_error("s.yaml", body, [](const DatasetPreset& p) { load_sim_config(p); });
}

// The preset with its sim: and detector: replaced by the dump of what they parsed to.
SimConfig reparse(DatasetPreset p, const SimConfig& c) {
  const YAML::Node dump = YAML::Load(format_sim_config(c));
  p.root["sim"] = dump["sim"];
  p.root["detector"] = dump["detector"];
  return load_sim_config(p);
}

template <class T>
void expect_same_groups(const PerGroup<T>& a, const PerGroup<T>& b, const char* what) {
  EXPECT_EQ(a.base, b.base) << what;
  EXPECT_EQ(a.novel, b.novel) << what;
  EXPECT_EQ(a.unlisted, b.unlisted) << what;
}

void expect_same(const SimConfig& x, const SimConfig& y) {
  const SceneConfig &a = x.scene, &b = y.scene;
  EXPECT_EQ(a.scenes, b.scenes);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.frame_rate_hz, b.frame_rate_hz);
  EXPECT_EQ(a.objects_min, b.objects_min);
  EXPECT_EQ(a.objects_max, b.objects_max);
  EXPECT_EQ(a.lanes_per_direction, b.lanes_per_direction);
  EXPECT_EQ(a.lane_width, b.lane_width);
  EXPECT_EQ(a.sidewalk_width, b.sidewalk_width);
  EXPECT_EQ(a.ego_speed_min, b.ego_speed_min);
  EXPECT_EQ(a.ego_speed_max, b.ego_speed_max);
  EXPECT_EQ(a.ego_stop_and_go_prob, b.ego_stop_and_go_prob);
  EXPECT_EQ(a.intersection_prob, b.intersection_prob);
  EXPECT_EQ(a.area_behind, b.area_behind);
  EXPECT_EQ(a.area_ahead, b.area_ahead);
  EXPECT_EQ(a.max_range, b.max_range);
  EXPECT_EQ(a.sensor_height, b.sensor_height);
  EXPECT_EQ(a.turn_prob, b.turn_prob);
  EXPECT_EQ(a.lane_change_prob, b.lane_change_prob);
  EXPECT_EQ(a.stop_and_go_prob, b.stop_and_go_prob);
  EXPECT_EQ(a.crossing_prob, b.crossing_prob);
  EXPECT_EQ(a.parallel_pairs, b.parallel_pairs);
  EXPECT_EQ(a.crossing_pairs, b.crossing_pairs);
  EXPECT_EQ(a.kitti_dontcare_range, b.kitti_dontcare_range);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (std::size_t i = 0; i < a.classes.size(); ++i) {
    const SimClass &k = a.classes[i], &l = b.classes[i];
    SCOPED_TRACE(k.name);
    EXPECT_EQ(k.name, l.name);
    EXPECT_EQ(k.weight, l.weight);
    EXPECT_EQ(k.motion, l.motion);
    EXPECT_EQ(k.size, l.size);
    EXPECT_EQ(k.size_std, l.size_std);
    EXPECT_EQ(k.speed, l.speed);
    EXPECT_EQ(k.speed_std, l.speed_std);
    EXPECT_EQ(k.parked_fraction, l.parked_fraction);
    EXPECT_EQ(k.labels, l.labels);
    EXPECT_EQ(k.kitti_type, l.kitti_type);
    EXPECT_EQ(k.v2x_type, l.v2x_type);
  }
  const DetectorConfig &d = x.detector, &e = y.detector;
  EXPECT_EQ(d.name, e.name);
  EXPECT_EQ(d.range_knots, e.range_knots);
  expect_same_groups(d.recall, e.recall, "recall");
  expect_same_groups(d.center_sigma, e.center_sigma, "center_sigma");
  expect_same_groups(d.size_sigma, e.size_sigma, "size_sigma");
  expect_same_groups(d.yaw_sigma, e.yaw_sigma, "yaw_sigma");
  expect_same_groups(d.yaw_flip, e.yaw_flip, "yaw_flip");
  expect_same_groups(d.score_mean, e.score_mean, "score_mean");
  expect_same_groups(d.score_std, e.score_std, "score_std");
  expect_same_groups(d.score_max, e.score_max, "score_max");
  EXPECT_EQ(d.score_range_slope, e.score_range_slope);
  EXPECT_EQ(d.min_visible, e.min_visible);
  EXPECT_EQ(d.visibility_power, e.visibility_power);
  expect_same_groups(d.duplicate_prob, e.duplicate_prob, "duplicate_prob");
  EXPECT_EQ(d.duplicate_offset_sigma, e.duplicate_offset_sigma);
  EXPECT_EQ(d.duplicate_score_scale, e.duplicate_score_scale);
  EXPECT_EQ(d.false_positives_per_frame, e.false_positives_per_frame);
  EXPECT_EQ(d.fp_range_min, e.fp_range_min);
  EXPECT_EQ(d.fp_range_max, e.fp_range_max);
  EXPECT_EQ(d.fp_fov_deg, e.fp_fov_deg);
  EXPECT_EQ(d.fp_score_mean, e.fp_score_mean);
  EXPECT_EQ(d.fp_score_std, e.fp_score_std);
  EXPECT_EQ(d.fp_score_max, e.fp_score_max);
  EXPECT_EQ(d.fp_classes, e.fp_classes);
}

// Every key away from its default.
const char* kEveryKey = R"(sim:
  scenes: 3
  seed: 18446744073709551615
  frames: 12
  frame_rate_hz: 2.5
  objects: [3, 9]
  lanes_per_direction: 3
  lane_width: 3
  sidewalk_width: 2
  ego_speed: [1, 4]
  ego_stop_and_go_prob: 0.5
  intersection_prob: 0.25
  area_behind: 12
  area_ahead: 40
  max_range: 55
  sensor_height: 2
  turn_prob: 0.125
  lane_change_prob: 0.375
  stop_and_go_prob: 0.625
  crossing_prob: 0.875
  parallel_pairs: 4
  crossing_pairs: 5
  kitti_dontcare_range: 35
  classes:
    - {name: Car, weight: 5, motion: vehicle, size: [4, 2, 1.5], size_std: [0.25, 0.5, 0.75], speed: 8, speed_std: 1.5,
       parked_fraction: 0.25, labels: {car: 0.75, sedan: 0.25}, kitti_type: Car, v2x_type: Sedan}
    - {name: pedestrian, motion: pedestrian}
    - {name: cyclist, weight: 0, motion: cyclist}
detector:
  name: sim_x
  range_knots: [0, 25, 50]
  recall: {base: [0.9, 0.8, 0.7], novel: [0.5, 0.4, 0.3]}
  center_sigma: {base: [0.1, 0.2, 0.3], novel: [0.2, 0.3, 0.4], unlisted: [0.3, 0.4, 0.5]}
  size_sigma: {base: 0.05, novel: 0.125}
  yaw_sigma: {base: 0.25, novel: 0.5, unlisted: 0.75}
  yaw_flip: {unlisted: 0.25}
  score_mean: {base: 2, novel: -1, unlisted: -2}
  score_std: {base: 1, novel: 0.25}
  score_max: {base: 0.875, novel: 0.5}
  score_range_slope: 0.05
  min_visible: 0.25
  visibility_power: 2
  duplicate_prob: {base: 0.125, novel: 0.25}
  duplicate_offset_sigma: 0.75
  duplicate_score_scale: 0.5
  false_positives_per_frame: 3
  fp_range: [2, 30]
  fp_fov_deg: 120
  fp_score_mean: -2
  fp_score_std: 0.5
  fp_score_max: 0.25
  fp_classes: {car: 3, Pedestrian: 1}
)";

}  // namespace

TEST(SimConfigKeys, EveryKeyRoundTripsThroughTheDump) {
  const DatasetPreset p = nova::testing::with_preset("every.yaml", kEveryKey, [](const DatasetPreset& q) { return q; });
  const SimConfig c = load_sim_config(p);
  EXPECT_EQ(c.scene.seed, 18446744073709551615ull);
  EXPECT_EQ(c.scene.classes[0].name, "car");  // normalised
  EXPECT_EQ(c.scene.classes[1].labels, (LabelWeights{{"pedestrian", 1.0}}));  // default: its own name
  EXPECT_EQ(c.detector.recall.unlisted, c.detector.recall.novel);  // unlisted follows novel when not given
  EXPECT_EQ(c.detector.size_sigma.unlisted, 0.125);
  EXPECT_EQ(c.detector.yaw_flip.novel, 0.10);  // the default, as only unlisted is given
  EXPECT_EQ(c.detector.yaw_flip.unlisted, 0.25);
  EXPECT_EQ(c.detector.fp_classes, (LabelWeights{{"car", 3.0}, {"pedestrian", 1.0}}));
  const SimConfig back = reparse(p, c);
  expect_same(c, back);
  EXPECT_EQ(format_sim_config(back), format_sim_config(c));
}

TEST(SimConfigKeys, EveryPresetKeepsItsSettingsThroughTheDump) {
  for (const char* name : {"default.yaml", "kitti_demo.yaml", "kitti_scale.yaml", "nuscenes.yaml", "v2x.yaml"}) {
    SCOPED_TRACE(name);
    const DatasetPreset p = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/sim/" + name);
    const SimConfig c = load_sim_config(p);
    expect_same(c, reparse(p, c));
  }
}

TEST(SimConfigKeys, TheStructsHoldTheDefaults) {
  const SimConfig c = load("sim: {classes: [{name: car}]}\ndetector: {}\n");
  const DetectorConfig d;
  EXPECT_EQ(c.detector.recall.base, d.recall.base);
  EXPECT_EQ(c.detector.recall.base, (std::vector<double>{0.95, 0.92, 0.82, 0.62, 0.40}));
  EXPECT_EQ(c.detector.center_sigma.unlisted, (std::vector<double>{0.25, 0.40, 0.70, 1.00, 1.30}));
  EXPECT_EQ(c.detector.fp_classes, (LabelWeights{{"car", 1.0}}));  // every class at its weight
  EXPECT_EQ(c.scene.frames, SceneConfig{}.frames);
}

TEST(SimConfigKeys, BadValuesAreOneLineNamingFileAndKey) {
  const std::string cls = "  classes: [{name: car}]\n";
  EXPECT_EQ(error_of("sim:\n  scenes: 0\n" + cls), "s.yaml: sim.scenes: must be in [1, 1000000]");
  EXPECT_EQ(error_of("sim:\n  seed: -1\n" + cls), "s.yaml: sim.seed: expected an integer >= 0, got '-1'");
  EXPECT_EQ(error_of("sim:\n  lane_width: 7\n" + cls), "s.yaml: sim.lane_width: must be in [2, 6]");
  EXPECT_EQ(error_of("sim:\n  frame_rate_hz: .nan\n" + cls), "s.yaml: sim.frame_rate_hz: must be finite");
  EXPECT_EQ(error_of("sim:\n  objects: [5, 4]\n" + cls), "s.yaml: sim.objects: expected [min, max] with 0 <= min <= max <= 500");
  EXPECT_EQ(error_of("sim:\n  ego_speed: [1, 41]\n" + cls), "s.yaml: sim.ego_speed: expected [min, max] m/s");
  EXPECT_EQ(error_of("sim:\n  classes: []\n"), "s.yaml: sim.classes: expected a non-empty list of classes");
  EXPECT_EQ(error_of("sim:\n  classes: [{weight: 1}]\n"), "s.yaml: sim.classes[0].name: missing");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car}, {name: Car}]\n"), "s.yaml: sim.classes[1].name: duplicate class 'car'");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, weight: 0}]\n"), "s.yaml: sim.classes: class weights sum to 0");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, size: [1, 2]}]\n"), "s.yaml: sim.classes[0].size: expected 3 values, got 2");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, motion: flying}]\n"),
            "s.yaml: sim.classes[0].motion: expected vehicle, cyclist or pedestrian, got 'flying'");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, labels: {a: -1, b: 1}}]\n"), "s.yaml: sim.classes[0].labels.a: must be >= 0");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, labels: {a: 0}}]\n"), "s.yaml: sim.classes[0].labels: weights sum to 0");
  const std::string sim = "sim:\n" + cls;
  EXPECT_EQ(error_of(sim + "detector: {name: a/b}\n"), "s.yaml: detector.name: must be a plain folder name");
  EXPECT_EQ(error_of(sim + "detector: {range_knots: [0]}\n"), "s.yaml: detector.range_knots: need at least 2 knots");
  EXPECT_EQ(error_of(sim + "detector: {range_knots: [0, 1, 1, 2, 3]}\n"), "s.yaml: detector.range_knots: must be increasing and >= 0");
  EXPECT_EQ(error_of(sim + "detector: {range_knots: [0, 10, 20]}\n"),
            "s.yaml: detector.recall.base: expected 3 values (one per range knot), got 5");
  EXPECT_EQ(error_of(sim + "detector: {recall: {novel: [1, 1, 1, 1, 1.5]}}\n"), "s.yaml: detector.recall.novel[4]: must be in [0, 1]");
  EXPECT_EQ(error_of(sim + "detector: {yaw_sigma: {base: 4}}\n"), "s.yaml: detector.yaw_sigma.base: must be in [0, 3.2]");
  EXPECT_EQ(error_of(sim + "detector: {fp_range: [3, 3]}\n"), "s.yaml: detector.fp_range: expected [min, max] m");
  EXPECT_EQ(error_of(sim + "detector: {fp_classes: {bus: 1}}\n"), "s.yaml: detector.fp_classes.bus: not a class of sim.classes");
}

TEST(SimConfigKeys, UnknownKeysAreErrorsAtEveryLevel) {
  EXPECT_EQ(error_of("sim:\n  bogus: 1\n  classes: [{name: car}]\n"), "s.yaml: sim.bogus: unknown key");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car, colour: red}]\n"), "s.yaml: sim.classes[0].colour: unknown key");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car}]\ndetector: {bogus: 1}\n"), "s.yaml: detector.bogus: unknown key");
  EXPECT_EQ(error_of("sim:\n  classes: [{name: car}]\ndetector: {size_sigma: {nvel: 1}}\n"),
            "s.yaml: detector.size_sigma.nvel: unknown key");
}
