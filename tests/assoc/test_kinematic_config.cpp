// The `kinematic:` section read by its key tables: every key round-trips through the dump
// (format_kinematic_config → parse), the presets keep their settings, and a bad value or an
// unknown key is one line naming the file and the key.
#include <gtest/gtest.h>

#include <string>

#include "error_of.hpp"
#include "nova/assoc/kinematic_config.hpp"
#include "nova/data/preset.hpp"

using namespace nova;

namespace {

KinematicConfig parse(const std::string& yaml) { return parse_kinematic_config(YAML::Load(yaml), "k.yaml"); }

std::string error_of(const std::string& yaml) {
  return nova::testing::error_of([&] { parse(yaml); });
}

// The dump read back as the section it prints.
KinematicConfig reparse(const KinematicConfig& c) {
  return parse_kinematic_config(YAML::Load(format_kinematic_config(c))["kinematic"], "dump.yaml");
}

void expect_same(const KinematicConfig& a, const KinematicConfig& b) {
  EXPECT_EQ(a.distance_scale, b.distance_scale);
  EXPECT_EQ(a.motion.model, b.motion.model);
  EXPECT_EQ(a.motion.report, b.motion.report);
  EXPECT_EQ(a.motion.noise.p0, b.motion.noise.p0);
  EXPECT_EQ(a.motion.noise.q, b.motion.noise.q);
  EXPECT_EQ(a.motion.noise.r, b.motion.noise.r);
  EXPECT_EQ(a.defaults.metric, b.defaults.metric);
  EXPECT_EQ(a.defaults.threshold, b.defaults.threshold);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (const auto& [label, x] : a.classes) {
    ASSERT_TRUE(b.classes.count(label)) << label;
    EXPECT_EQ(x.metric, b.classes.at(label).metric) << label;
    EXPECT_EQ(x.threshold, b.classes.at(label).threshold) << label;
  }
  ASSERT_EQ(a.motion.class_noise.size(), b.motion.class_noise.size());
  for (const auto& [label, n] : a.motion.class_noise) {
    ASSERT_TRUE(b.motion.class_noise.count(label)) << label;
    EXPECT_EQ(n.p0, b.motion.class_noise.at(label).p0) << label;
    EXPECT_EQ(n.q, b.motion.class_noise.at(label).q) << label;
    EXPECT_EQ(n.r, b.motion.class_noise.at(label).r) << label;
  }
}

}  // namespace

TEST(KinematicConfigKeys, EveryKeyRoundTripsThroughTheDump) {
  const KinematicConfig c = parse(R"(
distance_scale: 30
report: detection
noise: {p0: [9, 9, 9, 9, 9, 9, 9, 500, 500, 500], q: [2, 2, 2, 2, 2, 2, 2, 0.5, 0.5, 0.5], r: [3, 3, 3, 3, 3, 3, 0.25]}
default: {metric: dist_bev, threshold: 1.5}
classes:
  car: {metric: giou_3d, threshold: -0.3}
  pedestrian: {threshold: 2.5, noise: {q: [4, 4, 4, 4, 4, 4, 4, 0.125, 0.125, 0.125]}}
  cyclist: {metric: iou_3d, threshold: 0.1}
)");
  EXPECT_EQ(c.motion.report, ReportedBox::Detection);
  EXPECT_EQ(c.for_class("pedestrian").metric, AffinityMetric::DistanceBev);  // from default
  EXPECT_EQ(c.motion.noise_for("pedestrian").r[6], 0.25);                    // from the section's noise
  EXPECT_EQ(c.motion.noise_for("pedestrian").q[9], 0.125);
  const KinematicConfig back = reparse(c);
  expect_same(c, back);
  EXPECT_EQ(format_kinematic_config(back), format_kinematic_config(c));
  expect_same(KinematicConfig{}, reparse(KinematicConfig{}));
}

TEST(KinematicConfigKeys, TheDumpIsTheSectionAsAPresetWritesIt) {
  const KinematicConfig c = parse("classes: {cyclist: {metric: dist_3d, threshold: 2, noise: {r: [2, 2, 2, 2, 2, 2, 2]}}}");
  EXPECT_EQ(format_kinematic_config(c),
            "kinematic:\n"
            "  distance_scale: 50\n"
            "  report: state\n"
            "  noise: {p0: [10, 10, 10, 10, 10, 10, 10, 10000, 10000, 10000], q: [1, 1, 1, 1, 1, 1, 1, 0.01, 0.01, 0.01], "
            "r: [1, 1, 1, 1, 1, 1, 1]}\n"
            "  default: {metric: giou_3d, threshold: -0.2}\n"
            "  classes:\n"
            "    cyclist: {metric: dist_3d, threshold: 2, noise: {p0: [10, 10, 10, 10, 10, 10, 10, 10000, 10000, 10000], "
            "q: [1, 1, 1, 1, 1, 1, 1, 0.01, 0.01, 0.01], r: [2, 2, 2, 2, 2, 2, 2]}}  # p_yes >= 0.96\n");
}

TEST(KinematicConfigKeys, PresetsKeepTheirSettingsThroughTheDump) {
  for (const char* name : {"kitti.yaml", "kitti_ab3dmot.yaml", "kitti_lm_motion_gated.yaml", "kitti_nova_release.yaml",
                           "nuscenes.yaml", "nuscenes_nova_release.yaml", "nuscenes_bundled_training.yaml", "v2x.yaml"}) {
    SCOPED_TRACE(name);
    const DatasetPreset p = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/" + name);
    const KinematicConfig c = parse_kinematic_config(p.section("kinematic"), p.path);
    expect_same(c, reparse(c));
  }
}

TEST(KinematicConfigKeys, BadValuesAreOneLineNamingFileAndKey) {
  EXPECT_EQ(error_of("distance_scale: 0"), "k.yaml: kinematic.distance_scale: must be > 0");
  EXPECT_EQ(error_of("distance_scale: .inf"), "k.yaml: kinematic.distance_scale: must be finite");
  EXPECT_EQ(error_of("distance_scale: far"), "k.yaml: kinematic.distance_scale: expected a number, got 'far'");
  EXPECT_EQ(error_of("report: kalman"), "k.yaml: kinematic.report: expected state or detection, got 'kalman'");
  EXPECT_EQ(error_of("noise: {q: [1, 2, 3]}"), "k.yaml: kinematic.noise.q: expected 10 values, got 3");
  EXPECT_EQ(error_of("noise: {r: [1, 1, 1, 1, 1, 1, 0]}"), "k.yaml: kinematic.noise.r[6]: must be > 0");
  EXPECT_EQ(error_of("noise: {r: 1}"), "k.yaml: kinematic.noise.r: expected a list of 7 numbers");
  EXPECT_EQ(error_of("default: {metric: mahalanobis}"),
            "k.yaml: kinematic.default.metric: expected giou_3d, iou_3d, dist_3d or dist_bev, got 'mahalanobis'");
  EXPECT_EQ(error_of("classes: {car: {noise: {p0: [1, 2]}}}"), "k.yaml: kinematic.classes.car.noise.p0: expected 10 values, got 2");
  EXPECT_EQ(error_of("classes: {car: {threshold: x}}"), "k.yaml: kinematic.classes.car.threshold: expected a number, got 'x'");
  // The threshold's range depends on the metric (checked after the table).
  EXPECT_EQ(error_of("default: {metric: iou_3d}"), "k.yaml: kinematic.default.threshold: IoU threshold must be in [0, 1]");
  EXPECT_EQ(error_of("classes: {car: {threshold: 1.5}}"),
            "k.yaml: kinematic.classes.car.threshold: GIoU threshold must be in [-1, 1]");
  EXPECT_EQ(error_of("classes: {car: {metric: dist_bev, threshold: 0}}"),
            "k.yaml: kinematic.classes.car.threshold: distance threshold must be > 0 [m]");
  EXPECT_EQ(error_of("distance_scale: 10\ndefault: {metric: dist_3d, threshold: 10}"),
            "k.yaml: kinematic.default.threshold: distance threshold must be below distance_scale");
}

TEST(KinematicConfigKeys, UnknownKeysAreErrorsAtEveryLevel) {
  EXPECT_EQ(error_of("scale: 3"), "k.yaml: kinematic.scale: unknown key");
  EXPECT_EQ(error_of("noise: {p1: [1]}"), "k.yaml: kinematic.noise.p1: unknown key");
  EXPECT_EQ(error_of("default: {metrc: giou_3d}"), "k.yaml: kinematic.default.metrc: unknown key");
  // A class may set its own noise; `default:` may not (the section's noise is every class's).
  EXPECT_EQ(error_of("default: {noise: {q: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}}"), "k.yaml: kinematic.default.noise: unknown key");
  EXPECT_EQ(error_of("classes: {car: {noise: {s: [1]}}}"), "k.yaml: kinematic.classes.car.noise.s: unknown key");
  EXPECT_EQ(error_of("classes: [car]"), "k.yaml: kinematic.classes: expected a mapping of class: {metric, threshold}");
  EXPECT_EQ(error_of("tracker: {max_age: 2}"), "");  // the scorer's tracker overrides are read elsewhere
}
