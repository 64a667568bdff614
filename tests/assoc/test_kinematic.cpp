// Kinematic (AB3DMOT-style) scorer: config parsing and errors, affinity → p mapping, per-class
// thresholds, Kalman prediction through a missed frame, orientation flips, the scorer registry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <tuple>

#include "nova/assoc/kinematic_scorer.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/angle.hpp"
#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/track/tracker.hpp"
#include "error_of.hpp"
#include "kinematic_fixture.hpp"

using namespace nova;

namespace {

using nova::testing::ab3dmot_tracker;
using nova::testing::det;
using nova::testing::frame;
using nova::testing::kitti_like;

std::string error_of(const std::string& yaml) {
  try {
    parse_kinematic_config(YAML::Load(yaml), "k.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(KinematicConfig, ThresholdsMapToPYes) {
  const KinematicConfig k = kitti_like();
  EXPECT_DOUBLE_EQ(k.threshold_p("car"), 0.4);          // (−0.2 + 1) / 2
  EXPECT_DOUBLE_EQ(k.threshold_p("pedestrian"), 0.3);   // (−0.4 + 1) / 2
  EXPECT_DOUBLE_EQ(k.threshold_p("cyclist"), 0.96);     // 1 − 2 / 50
  EXPECT_DOUBLE_EQ(k.to_p(AffinityMetric::Distance3D, 75), 0.0);  // clipped
  EXPECT_DOUBLE_EQ(k.to_p(AffinityMetric::IoU3D, 0.3), 0.3);
  EXPECT_EQ(k.for_class("tram").metric, AffinityMetric::GIoU3D);  // default
}

TEST(KinematicConfig, BadKeysAndValues) {
  EXPECT_EQ(error_of("distanse_scale: 3"), "k.yaml: kinematic.distanse_scale: unknown key");
  EXPECT_EQ(error_of("classes: {car: {metrc: giou_3d}}"), "k.yaml: kinematic.classes.car.metrc: unknown key");
  EXPECT_NE(error_of("classes: {car: {metric: mahalanobis}}").find("expected giou_3d, iou_3d, dist_3d or dist_bev"),
            std::string::npos);
  EXPECT_NE(error_of("classes: {car: {metric: giou_3d, threshold: -3}}").find("[-1, 1]"), std::string::npos);
  EXPECT_NE(error_of("classes: {car: {metric: dist_3d, threshold: 60}}").find("below distance_scale"),
            std::string::npos);
  EXPECT_NE(error_of("noise: {q: [1, 2, 3]}").find("expected 10 values, got 3"), std::string::npos);
  EXPECT_NE(error_of("noise: {r: [1, 1, 1, 1, 1, 1, -1]}").find("> 0"), std::string::npos);
  EXPECT_NE(error_of("report: kalman").find("expected state or detection"), std::string::npos);
}

TEST(KinematicScorer, ScoresGatedPairsWithTheClassMetric) {
  KinematicScorer s(kitti_like());
  TrackerConfig c = ab3dmot_tracker();
  Tracker t(c, s);
  t.begin_sequence("s");
  t.step(frame(0, {det().at(10, 0), det("cyclist").at(20, 5)}));
  // Frame 1: the car detection is 1 m ahead, the cyclist 1 m aside; velocities are still 0.
  std::vector<Track*> ptrs;
  std::vector<Track> copy = t.tracks();
  for (auto& tr : copy) {
    tr.predicted = tr.last.box;  // the constant-velocity prediction, with velocities still 0
    ptrs.push_back(&tr);
  }
  std::vector<Detection> dets = {det().at(11, 0), det("cyclist").at(20, 6)};
  std::vector<const Track*> cptrs(ptrs.begin(), ptrs.end());
  GateMask gate{2, 2, {1, 0, 0, 1}};
  PairScores ps;
  ps.reset(2, 2);
  s.score(ScoreRequest{1, cptrs, dets, &gate}, ps);
  EXPECT_TRUE(ps.was_evaluated(0, 0));
  EXPECT_FALSE(ps.was_evaluated(0, 1));  // gated out: not scored
  EXPECT_NEAR(ps.at(0, 0), (giou_3d(det().at(10, 0).get().box, det().at(11, 0).get().box) + 1) / 2, 1e-6);
  EXPECT_NEAR(ps.at(1, 1), 1.0 - 1.0 / 50.0, 1e-6);
  EXPECT_DOUBLE_EQ(*s.yes_threshold("cyclist"), 0.96);
}

TEST(KinematicScorer, PredictionCarriesAFastCarThroughAMissedFrame) {
  // 4 m/frame (144 km/h at 10 Hz). After one miss the detection is 8 m from the last box:
  // GIoU ≈ −0.31 < −0.2 without motion, but the Kalman prediction lands on it.
  KinematicScorer s(kitti_like());
  Tracker t(ab3dmot_tracker(), s);
  t.begin_sequence("s");
  for (int f = 0; f < 8; ++f) t.step(frame(f, {det().at(4.0 * f, 0)}));
  t.step(frame(8, {}));
  const auto out = t.step(frame(9, {det().at(36.0, 0)}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_LT(giou_3d(det().at(28.0, 0).get().box, det().at(36.0, 0).get().box), -0.2);  // the premise
  EXPECT_NEAR(t.motion().filter(t.tracks()[0]).velocity(0), 4.0, 0.15);
  // The reported box is the filter state, close to the detection.
  EXPECT_NEAR(out[0].det.box.x, 36.0, 0.3);
}

TEST(KinematicScorer, LostTracksReportThePrediction) {
  KinematicScorer s(kitti_like());
  TrackerConfig c = ab3dmot_tracker();
  c.defaults.emit_lost = true;
  Tracker t(c, s);
  t.begin_sequence("s");
  for (int f = 0; f < 8; ++f) t.step(frame(f, {det().at(2.0 * f, 0)}));
  const auto out = t.step(frame(8, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].det.box.x, 16.0, 0.2);  // predicted, not the last detection at 14
  EXPECT_DOUBLE_EQ(out[0].det.score, 5.0);    // lost_score none: kept
}

TEST(KinematicScorer, OrientationFlipsDoNotTurnTheTrack) {
  constexpr double pi = std::numbers::pi;
  KinematicScorer s(kitti_like());
  Tracker t(ab3dmot_tracker(), s);
  t.begin_sequence("s");
  for (int f = 0; f < 10; ++f) t.step(frame(f, {det().at(0.5 * f, 0).yaw((f % 2) ? 0.3 + pi : 0.3)}));
  ASSERT_EQ(t.tracks().size(), 1u);
  const double yaw = t.motion().filter(t.tracks()[0]).box().yaw;
  // The state stays at 0.3 or 0.3 ± π (never averaged to something in between).
  EXPECT_LT(std::min(angle_distance(yaw, 0.3), angle_distance(yaw, 0.3 + pi)), 0.05);
}

TEST(KinematicScorer, PerClassThresholds) {
  // A pedestrian and a car track, each followed by a detection at GIoU ≈ −0.3: that passes the
  // pedestrian threshold (−0.4) and fails the car threshold (−0.2).
  KinematicScorer s(kitti_like());
  Tracker t(ab3dmot_tracker(), s);
  t.begin_sequence("s");
  t.step(frame(0, {det().at(0, 0), det("pedestrian").at(0, 20)}));
  // Aligned boxes of length l, d apart: GIoU = −(d − l)/(d + l). Car l = 4.2, d = 7.8 → −0.3;
  // pedestrian l = 0.8, d = 1.5 → −0.304.
  const double g_car = giou_3d(det().at(0, 0).get().box, det().at(7.8, 0).get().box);
  const double g_ped = giou_3d(det("pedestrian").at(0, 20).get().box, det("pedestrian").at(1.5, 20).get().box);
  EXPECT_NEAR(g_car, -0.3, 1e-9);
  EXPECT_NEAR(g_ped, -0.7 / 2.3, 1e-9);
  ASSERT_LT(g_car, -0.2);
  ASSERT_GT(g_car, -0.4);
  ASSERT_LT(g_ped, -0.2);
  ASSERT_GT(g_ped, -0.4);
  const auto out = t.step(frame(1, {det().at(7.8, 0), det("pedestrian").at(1.5, 20)}));
  std::map<std::string, int> id_of;
  for (const auto& o : out) id_of[o.det.label] = o.track_id;
  EXPECT_EQ(id_of["pedestrian"], 2);  // continued
  EXPECT_EQ(id_of["car"], 3);         // a new track
}

TEST(ScorerRegistry, KittiPresetGivesTheKinematicBaseline) {
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml");
  ScorerSetup setup = make_scorer("kinematic", ScorerContext{preset, {}});
  ASSERT_NE(setup.scorer, nullptr);
  EXPECT_EQ(setup.scorer->name(), "kinematic");
  EXPECT_TRUE(setup.tracker.class_gate);
  EXPECT_EQ(setup.tracker.rule, FeasibilityRule::ThresholdAfter);
  EXPECT_EQ(setup.tracker.for_class("pedestrian").assignment, AssignmentMethod::Greedy);
  EXPECT_LT(setup.tracker.for_class("pedestrian").detection_threshold, -1e100);  // no score filter
  EXPECT_DOUBLE_EQ(*setup.scorer->yes_threshold("car"), 0.4);
  EXPECT_NE(setup.description.find("giou_3d"), std::string::npos);
  // The release (LM) settings of the preset's plain tracker: section are untouched by the
  // kinematic overrides. kitti.yaml's lm has no tracker block (it runs on the kinematic prior's,
  // tests/assoc/lm); the motion-gated preset puts its association on top of the release's.
  const TrackerConfig plain = tracker_config_from_preset(preset, "no-such-section");
  EXPECT_DOUBLE_EQ(plain.for_class("pedestrian").detection_threshold, 0.06);
  EXPECT_DOUBLE_EQ(plain.for_class("car").yes_threshold, 0.42);
  EXPECT_FALSE(plain.class_gate);
  EXPECT_FALSE(preset.section("lm")["tracker"]);
  const DatasetPreset gated = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti_lm_motion_gated.yaml");
  const TrackerConfig lm = tracker_config_from_preset(gated, "lm");
  EXPECT_TRUE(lm.class_gate);
  EXPECT_EQ(lm.motion.model, MotionModel::ConstantVelocity);
  EXPECT_EQ(lm.motion.report, ReportedBox::State);
  EXPECT_DOUBLE_EQ(lm.for_class("car").yes_threshold, 0.05);
  EXPECT_DOUBLE_EQ(*lm.for_class("pedestrian").gate, 2.0);
  EXPECT_DOUBLE_EQ(lm.distance_weight, 0.3);
  // The faithful preset leaves the release's settings as they are.
  const DatasetPreset release = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti_nova_release.yaml");
  const TrackerConfig rel = tracker_config_from_preset(release, "lm");
  EXPECT_FALSE(rel.class_gate);
  EXPECT_EQ(rel.motion.model, MotionModel::None);
  EXPECT_EQ(rel.motion.report, ReportedBox::Detection);
  EXPECT_DOUBLE_EQ(rel.for_class("pedestrian").detection_threshold, 0.06);
  EXPECT_DOUBLE_EQ(rel.for_class("car").yes_threshold, 0.42);
  EXPECT_FALSE(rel.for_class("car").gate.has_value());
  EXPECT_DOUBLE_EQ(rel.distance_weight, 0.1);
}

TEST(ScorerRegistry, PresetErrorsNameFileAndKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nova_test_presets";
  fs::create_directories(dir);
  auto preset_with = [&](const std::string& name, const std::string& extra) {
    const fs::path p = dir / name;
    std::ofstream(p) << "dataset: kitti\nclasses: [car, pedestrian, cyclist]\n" << extra;
    return load_preset(p.string());
  };
  auto error_of = [](const DatasetPreset& p) -> std::string {
    try {
      make_scorer("kinematic", ScorerContext{p, {}});
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  const auto a = preset_with("a.yaml", "tracker: {classes: {pedestrain: {max_age: 2}}}\n");
  EXPECT_EQ(error_of(a), a.path + ": tracker.classes.pedestrain: unknown class (not in classes:)");
  const auto b = preset_with("b.yaml", "kinematic: {tracker: {min_hitz: 2}}\n");
  EXPECT_EQ(error_of(b), b.path + ": kinematic.tracker.min_hitz: unknown key");
  const auto c = preset_with("c.yaml", "kinematic: {classes: {truck: {metric: dist_3d, threshold: 2}}}\n");
  EXPECT_EQ(error_of(c), c.path + ": kinematic.classes.truck: unknown class (not in classes:)");
  const auto d = preset_with("d.yaml", "tracker: {max_age: many}\n");
  EXPECT_NE(error_of(d).find("tracker.max_age: expected an integer"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ScorerRegistry, UnknownScorerListsTheKnownOnes) {
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml");
  try {
    make_scorer("lmm", ScorerContext{preset, {}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scorer 'lmm' (known: "), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("kinematic"), std::string::npos);
  }
}

TEST(ScorerRegistry, RegisteredScorersAreFoundAndGetTheirOptions) {
  struct Fixed : PairScorer {
    std::string name() const override { return "fixed"; }
    void score(const ScoreRequest&, PairScores&) override {}
  };
  register_scorer("fixed-test", [](const ScorerContext& ctx) {
    ScorerSetup s;
    s.scorer = std::make_unique<Fixed>();
    s.description = ctx.option("model");
    return s;
  });
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml");
  EXPECT_EQ(make_scorer("fixed-test", ScorerContext{preset, {{"model", "/m"}}}).description, "/m");
  EXPECT_THROW(make_scorer("fixed-test", ScorerContext{preset, {}}), Error);  // --model missing
}

TEST(KinematicScorer, BevDistanceIgnoresHeightAndPerClassNoiseIsUsed) {
  const KinematicConfig kc = parse_kinematic_config(YAML::Load(R"(
distance_scale: 50
noise: {q: [1, 1, 1, 1, 1, 1, 1, 0.01, 0.01, 0.01]}
classes:
  car: {metric: giou_3d, threshold: -0.2}
  pedestrian: {metric: dist_bev, threshold: 1.5, noise: {q: [2, 2, 2, 1, 1, 1, 1, 0.5, 0.5, 0.5], r: [0.5, 0.5, 0.5, 1, 1, 1, 1]}}
)"),
                                                    "k.yaml");
  EXPECT_EQ(kc.for_class("pedestrian").metric, AffinityMetric::DistanceBev);
  EXPECT_DOUBLE_EQ(kc.motion.noise_for("pedestrian").q[7], 0.5);
  EXPECT_DOUBLE_EQ(kc.motion.noise_for("pedestrian").p0[7], 1e4);  // unlisted diagonals: the section's
  EXPECT_DOUBLE_EQ(kc.motion.noise_for("car").q[7], 0.01);
  EXPECT_NE(error_of("classes: {pedestrian: {metric: dist_bev, threshold: 0}}").find("> 0"), std::string::npos);
  EXPECT_NE(error_of("classes: {car: {noise: {q: [1]}}}").find("kinematic.classes.car.noise.q"), std::string::npos);

  KinematicScorer s(kc);
  TrackerConfig c = ab3dmot_tracker();
  c.motion = kc.motion;  // what the scorer's factory does (scorer_registry.cpp)
  Tracker t(c, s);
  t.begin_sequence("s");
  t.step(frame(0, {det("pedestrian").at(5, 0)}));
  t.step(frame(1, {}));  // a miss: one predict, no update
  // The birth filter carries the class noise: after one predict, P[x][x] = 10 + 1e4 + q = 10012.
  std::vector<Track> copy = t.tracks();
  EXPECT_DOUBLE_EQ(t.motion().filter(copy[0]).covariance()[0], 10.0 + 1e4 + 2.0);
  // (3, 4) m away in BEV and 3 m higher: BEV distance 5 m → p = 1 − 5/50 = 0.9 (3D would be √34).
  Detection d = det("pedestrian").at(8, 4);
  d.box.z += 3;
  std::vector<Detection> dets = {d};
  std::vector<const Track*> cptrs = {&copy[0]};
  GateMask gate{1, 1, {1}};
  PairScores ps;
  ps.reset(1, 1);
  s.score(ScoreRequest{1, cptrs, dets, &gate}, ps);
  EXPECT_NEAR(ps.at(0, 0), 0.9, 1e-6);
  EXPECT_DOUBLE_EQ(*s.yes_threshold("pedestrian"), 1.0 - 1.5 / 50);
}

TEST(ScorerRegistry, Ab3dmotPresetHoldsAb3dmotsKittiSettings) {
  // docs/design.md Appendix A: Car Hungarian GIoU ≥ −0.2, min_hits 3, max_age 2; Pedestrian greedy
  // GIoU ≥ −0.4, 1, 4; Cyclist Hungarian distance ≤ 2 m, 3, 4 (our max_age = AB3DMOT's − 1).
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti_ab3dmot.yaml");
  const DatasetPreset kitti = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml");
  EXPECT_EQ(preset.dataset, kitti.dataset);
  EXPECT_EQ(preset.split.classes(), kitti.split.classes());
  ScorerSetup setup = make_scorer("kinematic", ScorerContext{preset, {}});
  const auto& kc = static_cast<const KinematicScorer&>(*setup.scorer).config();
  const TrackerConfig& t = setup.tracker;
  EXPECT_TRUE(t.class_gate);
  EXPECT_TRUE(t.warmup_output);
  EXPECT_EQ(t.rule, FeasibilityRule::ThresholdAfter);
  // The scorer's motion model is the tracker's: AB3DMOT's constant velocity, reporting the state.
  EXPECT_EQ(t.motion.model, MotionModel::ConstantVelocity);
  EXPECT_EQ(t.motion.report, ReportedBox::State);
  const std::map<std::string, std::tuple<AffinityMetric, double, AssignmentMethod, int, int>> expected = {
      {"car", {AffinityMetric::GIoU3D, -0.2, AssignmentMethod::Hungarian, 3, 1}},
      {"pedestrian", {AffinityMetric::GIoU3D, -0.4, AssignmentMethod::Greedy, 1, 3}},
      {"cyclist", {AffinityMetric::Distance3D, 2.0, AssignmentMethod::Hungarian, 3, 3}}};
  for (const auto& [label, e] : expected) {
    const auto& [metric, thr, method, min_hits, max_age] = e;
    EXPECT_EQ(kc.for_class(label).metric, metric) << label;
    EXPECT_DOUBLE_EQ(kc.for_class(label).threshold, thr) << label;
    const ClassTrackerConfig& c = t.for_class(label);
    EXPECT_EQ(c.assignment, method) << label;
    EXPECT_EQ(c.min_hits, min_hits) << label;
    EXPECT_EQ(c.max_age, max_age) << label;
    EXPECT_TRUE(c.emit_lost) << label;
    EXPECT_FALSE(c.lost_score.has_value()) << label;
    EXPECT_EQ(c.score, ReportedScore::Detection) << label;
    EXPECT_EQ(c.hit_bonus, 0.0) << label;
    EXPECT_FALSE(c.confirm_score.has_value()) << label;
    EXPECT_LT(c.detection_threshold, -1e100) << label;
    EXPECT_LT(c.birth_threshold, -1e100) << label;
    EXPECT_FALSE(c.gate.has_value()) << label;
    const KalmanNoise& n = t.motion.noise_for(label);
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(n.p0[i], i < 7 ? 10.0 : 1e4);
      EXPECT_EQ(n.q[i], i < 7 ? 1.0 : 0.01);
    }
    for (int i = 0; i < 7; ++i) EXPECT_EQ(n.r[i], 1.0);
  }
}

TEST(ScorerRegistry, TheKinematicMotionModelIsTheOnlyOneItsScorersRunOn) {
  // The kinematic scorer hands the tracker its motion model: constant velocity with the section's
  // noise and report; a scorer section on that model may not set motion or report of its own.
  DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti_ab3dmot.yaml");
  preset.root["kinematic"]["report"] = "detection";
  preset.root["kinematic"]["noise"]["q"] = YAML::Load("[2, 2, 2, 2, 2, 2, 2, 0.5, 0.5, 0.5]");
  const ScorerSetup setup = make_scorer("kinematic", ScorerContext{preset, {}});
  EXPECT_EQ(setup.tracker.motion.model, MotionModel::ConstantVelocity);
  EXPECT_EQ(setup.tracker.motion.report, ReportedBox::Detection);
  EXPECT_DOUBLE_EQ(setup.tracker.motion.noise_for("car").q[7], 0.5);
  EXPECT_EQ(make_scorer("oracle", ScorerContext{preset, {}}).tracker.motion.report, ReportedBox::Detection);
  preset.root["kinematic"]["tracker"]["motion"] = "none";
  EXPECT_NE(nova::testing::error_of([&] { make_scorer("kinematic", ScorerContext{preset, {}}); })
                .find("kitti_ab3dmot.yaml: kinematic.tracker.motion: this scorer runs on the kinematic scorer's motion model"),
            std::string::npos);
}
