// nuScenes tracking metrics against the devkit's own tests (python-sdk/nuscenes/eval/tracking/
// tests/test_algo.py and scenarios.py, inputs rebuilt here) plus hand-worked and property cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nova/core/error.hpp"
#include "nova/eval/nuscenes_tracking.hpp"

namespace nova {
namespace {

NuTrackingBox box(const std::string& id, double x, double y, double score = 0.5, const std::string& name = "car") {
  NuTrackingBox b;
  b.tracking_id = id;
  b.name = name;
  b.translation = {x, y, 0.0};
  b.score = score;
  return b;
}

// test_algo.single_scene(): one car 'ta' at the origin in 4 samples (timestamps 0..3), score 0.5.
NuTrackingScene single_scene() {
  NuTrackingScene s;
  s.name = "scene-1";
  for (int t = 0; t < 4; ++t) {
    s.timestamps.push_back(t);
    s.gt.push_back({box("ta", 0, 0)});
    s.pred.push_back({box("ta", 0, 0)});
  }
  return s;
}

int first_index_with_recall_at_most(const NuClassResult& r, double level) {
  for (size_t i = 0; i < r.curve.size(); ++i)
    if (r.curve[i].recall_hypo <= level) return static_cast<int>(i);
  return -1;
}

// Issue 14 finding 6: the duplicate-id error named neither the sample nor the id.
TEST(NuScenesTracking, AnIdTwiceInOneSampleIsNamed) {
  NuTrackingScene s = single_scene();
  s.pred[2].push_back(box("ta", 0.5, 0));
  try {
    evaluate_tracking_class({s}, "car");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "nuScenes: scene 'scene-1', sample 2 (timestamp 2): tracking id 'ta' appears twice in one "
                           "sample (class car)");
  }
}

TEST(NuScenesTracking, DevkitGtSubmission) {
  const NuClassResult r = evaluate_tracking_class({single_scene()}, "car");
  ASSERT_EQ(r.curve.size(), 40u);
  for (const auto& m : r.curve) {
    EXPECT_EQ(m.tp, 4);
    EXPECT_EQ(m.fn, 0);
    EXPECT_EQ(m.fp, 0);
    EXPECT_EQ(m.lgd, 0);
    EXPECT_EQ(m.tid, 0);
    EXPECT_EQ(m.frag, 0);
    EXPECT_EQ(m.ids, 0);
  }
  EXPECT_DOUBLE_EQ(r.amota, 1.0);
  EXPECT_DOUBLE_EQ(r.amotp, 0.0);
  EXPECT_DOUBLE_EQ(r.best.mota, 1.0);
  EXPECT_DOUBLE_EQ(r.best.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.hota.hota, 1.0);
}

TEST(NuScenesTracking, DevkitEmptySubmission) {
  NuTrackingScene s = single_scene();
  for (auto& f : s.pred) f.clear();
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  for (const auto& m : r.curve) {
    EXPECT_EQ(m.mota, 0);
    EXPECT_EQ(m.motar, 0);
    EXPECT_TRUE(std::isnan(m.recall_hypo));
    EXPECT_EQ(m.tp, 0);
    EXPECT_EQ(m.fn, 4);
    EXPECT_TRUE(std::isnan(m.fp));  // FP/FRAG/IDS are NaN: there were no predictions
    EXPECT_EQ(m.lgd, 20);
    EXPECT_EQ(m.tid, 20);
    EXPECT_TRUE(std::isnan(m.frag));
    EXPECT_TRUE(std::isnan(m.ids));
  }
  EXPECT_EQ(r.amota, 0.0);
  EXPECT_EQ(r.amotp, 2.0);
  EXPECT_EQ(r.best_index, 0);
  EXPECT_EQ(r.best.ml, 1);
  EXPECT_EQ(r.best.faf, 500);
  EXPECT_EQ(r.hota.hota, 0.0);
}

TEST(NuScenesTracking, DevkitDropPrediction) {
  NuTrackingScene s = single_scene();
  s.pred[1].clear();
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  const int first = first_index_with_recall_at_most(r, 0.75);
  ASSERT_GT(first, 0);
  for (int i = 0; i < first; ++i) EXPECT_TRUE(std::isnan(r.curve[i].confidence));
  const auto& m = r.curve[first];
  EXPECT_EQ(m.tp, 3);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.fn, 1);
  EXPECT_EQ(m.lgd, 0.5);
  EXPECT_EQ(m.tid, 0);
  EXPECT_EQ(m.frag, 1);
  EXPECT_EQ(m.ids, 0);
  // Hand-worked: 11 unreached levels (recall > 0.75) score MOTAR 0; the 29 reached ones
  // have recall 3/4, FN 1: MOTAR = 1 − (1 − 0.25·4)/3 = 1 → AMOTA = 29/40.
  EXPECT_EQ(first, 11);
  EXPECT_NEAR(r.amota, 29.0 / 40.0, 1e-12);
  EXPECT_NEAR(r.amotp, 11 * 2.0 / 40.0, 1e-12);
}

TEST(NuScenesTracking, DevkitDropPredictionMultiple) {
  NuTrackingScene s = single_scene();
  s.pred[0].clear();
  s.pred[1].clear();
  s.pred[2].clear();
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  const int first = first_index_with_recall_at_most(r, 0.25);
  ASSERT_GT(first, 0);
  for (int i = 0; i < first; ++i) EXPECT_TRUE(std::isnan(r.curve[i].confidence));
  const auto& m = r.curve[first];
  EXPECT_EQ(m.tp, 1);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.fn, 3);
  EXPECT_EQ(m.lgd, 3 * 0.5);
  EXPECT_EQ(m.tid, 3 * 0.5);
  EXPECT_EQ(m.frag, 0);
  EXPECT_EQ(m.ids, 0);
}

TEST(NuScenesTracking, DevkitIdentitySwitch) {
  NuTrackingScene s = single_scene();
  s.pred[2][0].tracking_id = "tb";
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  const int first = first_index_with_recall_at_most(r, 0.5);
  ASSERT_GE(first, 0);
  const auto& m = r.curve[first];
  EXPECT_EQ(m.tp, 2);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.fn, 0);
  EXPECT_EQ(m.lgd, 0);
  EXPECT_EQ(m.tid, 0);
  EXPECT_EQ(m.frag, 0);
  EXPECT_EQ(m.ids, 2);  // one wrong id leads to 2 identity switches
}

TEST(NuScenesTracking, DevkitDropGt) {
  NuTrackingScene s = single_scene();
  s.gt[1].clear();
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  for (const auto& m : r.curve) {
    EXPECT_EQ(m.tp, 3);
    EXPECT_EQ(m.fp, 1);
    EXPECT_EQ(m.fn, 0);
    EXPECT_EQ(m.lgd, 0.5);
    EXPECT_EQ(m.tid, 0);
    EXPECT_EQ(m.frag, 0);
    EXPECT_EQ(m.ids, 0);
  }
}

TEST(NuScenesTracking, DevkitDropGtInterpolate) {
  NuTrackingScene s = single_scene();
  s.gt[1].clear();
  interpolate_tracks(s.gt, s.timestamps);
  ASSERT_EQ(s.gt[1].size(), 1u);
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  for (const auto& m : r.curve) {
    EXPECT_EQ(m.tp, 4);
    EXPECT_EQ(m.fp, 0);
    EXPECT_EQ(m.fn, 0);
    EXPECT_EQ(m.lgd, 0);
    EXPECT_EQ(m.tid, 0);
    EXPECT_EQ(m.frag, 0);
    EXPECT_EQ(m.ids, 0);
  }
}

// scenarios.py: two cars over 4 samples, parallel 1 m apart, pulled closer, both pulled closer,
// and crossing. In the devkit pos_pred aliases pos_gt, so the noise lands on both and the
// prediction equals the GT; the published expectation is IDS 0 at every computed threshold.
TEST(NuScenesTracking, DevkitScenariosHaveNoIdSwitches) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  using Track = std::vector<std::pair<double, double>>;
  std::vector<std::vector<Track>> scenarios = {
      {{{1, -3}, {1, -2}, {1, -1}, {1, 0}}, {{0, -3}, {0, -2}, {0, -1}, {0, 0}}},
      {{{0.7, -3}, {0.7, -2}, {0.7, -1}, {0.7, 0}}, {{0.3, -3}, {0.3, -2}, {0.3, -1}, {0.3, 0}}},
      {{{0.4, -3}, {0.4, -2}, {0.4, -1}, {0.4, 0}}, {{0.6, -3}, {0.6, -2}, {0.6, -1}, {0.6, 0}}},
      {{{2, -3}, {1, -2}, {0, -1}, {-1, 0}}, {{-2, -3}, {-1, -2}, {0, -1}, {1, 0}}},
  };
  for (auto& sc : scenarios) {
    NuTrackingScene s;
    s.name = "scene-1";
    for (int t = 0; t < 4; ++t) {
      s.timestamps.push_back(t);
      s.gt.emplace_back();
      s.pred.emplace_back();
    }
    for (size_t k = 0; k < sc.size(); ++k)
      for (int t = 0; t < 4; ++t) {
        const double x = sc[k][t].first + noise(rng), y = sc[k][t].second + noise(rng);
        const std::string id = "tag_" + std::to_string(k);
        s.gt[t].push_back(box(id, x, y));
        s.pred[t].push_back(box(id, x, y));
      }
    const NuClassResult r = evaluate_tracking_class({s}, "car");
    for (const auto& m : r.curve)
      if (!std::isnan(m.ids)) EXPECT_EQ(m.ids, 0);
    EXPECT_DOUBLE_EQ(r.amota, 1.0);
  }
}

// Interpolation with the devkit's reversed weights: a hole at t is filled with
// (1 − r)·b(t0) + r·b(t1), r = (t1 − t)/(t1 − t0): holes at 1 and 2 between x=0 (t=0) and x=3
// (t=3) get x = 2 and x = 1 (mirrored in time), scores likewise.
TEST(NuScenesTracking, InterpolationUsesReversedWeights) {
  std::vector<std::vector<NuTrackingBox>> frames = {{box("a", 0, 0, 0.2)}, {}, {}, {box("a", 3, 6, 0.8)}, {}};
  interpolate_tracks(frames, {0, 1, 2, 3, 4});
  ASSERT_EQ(frames[1].size(), 1u);
  ASSERT_EQ(frames[2].size(), 1u);
  EXPECT_TRUE(frames[4].empty());  // trailing holes are not filled
  EXPECT_DOUBLE_EQ(frames[1][0].translation[0], 2.0);
  EXPECT_DOUBLE_EQ(frames[1][0].translation[1], 4.0);
  EXPECT_DOUBLE_EQ(frames[2][0].translation[0], 1.0);
  EXPECT_NEAR(frames[1][0].score, 0.6, 1e-15);
  EXPECT_NEAR(frames[2][0].score, 0.4, 1e-15);
}

TEST(NuScenesTracking, TrackScoresAreAveragedPerTrack) {
  NuTrackingScene s = single_scene();
  s.pred[0][0].score = 0.1;
  s.pred[1][0].score = 0.2;
  s.pred[2][0].score = 0.3;
  s.pred[3][0].score = 0.6;
  average_track_scores(s);
  for (const auto& f : s.pred) EXPECT_DOUBLE_EQ(f[0].score, 0.3);
  EXPECT_DOUBLE_EQ(numpy_mean({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}), 5.5);
  // numpy.mean([0.1] * 10) == 0.1 exactly (pairwise), while a sequential sum gives 0.09999999999999999.
  EXPECT_EQ(numpy_mean(std::vector<double>(10, 0.1)), 0.1);
}

// Threshold interpolation: matched scores 0.9 and 0.5 for 4 GT boxes → recall points 0.25, 0.5.
// Recall level k (r = 0.1 + k·0.9/39) below 0.25 takes 0.9, between 0.25 and 0.5 the linear
// interpolation 0.9 − 1.6·(r − 0.25), above 0.5 is unreached.
TEST(NuScenesTracking, ThresholdsInterpolateMatchedScores) {
  NuTrackingScene s;
  s.name = "s";
  for (int t = 0; t < 4; ++t) s.timestamps.push_back(t);
  s.gt = {{box("g", 0, 0)}, {box("g", 0, 0)}, {box("g", 0, 0)}, {box("g", 0, 0)}};
  s.pred = {{box("p", 0, 0, 0.9)}, {box("p", 0, 0, 0.5)}, {}, {}};  // scores not averaged here
  const NuClassResult r = evaluate_tracking_class({s}, "car");
  const double r8 = 0.1 + 8 * 0.9 / 39;  // index 39 − 8 = 31
  EXPECT_NEAR(r.curve[31].recall_hypo, r8, 1e-12);
  EXPECT_NEAR(r.curve[31].confidence, 0.9 - 1.6 * (r8 - 0.25), 1e-12);
  EXPECT_DOUBLE_EQ(r.curve[39].confidence, 0.9);
  EXPECT_TRUE(std::isnan(r.curve[21].confidence));  // k = 18 → r ≈ 0.515 > 0.5
  EXPECT_FALSE(std::isnan(r.curve[22].confidence));
  // At threshold 0.9 only the first box counts: TP 1, FN 3 → MOTA 0 (clipped), MOTAR 1.
  EXPECT_EQ(r.curve[39].tp, 1);
  EXPECT_EQ(r.curve[39].fn, 3);
  EXPECT_DOUBLE_EQ(r.curve[39].motar, 1.0);
}

// Scenes with several objects and classes, predictions = GT with distinct ids per scene.
std::vector<NuTrackingScene> busy_scenes() {
  std::vector<NuTrackingScene> scenes;
  for (int sc = 0; sc < 3; ++sc) {
    NuTrackingScene s;
    s.name = "scene-" + std::to_string(sc);
    for (int t = 0; t < 10; ++t) {
      s.timestamps.push_back(1000000LL * sc + 500000LL * t);
      std::vector<NuTrackingBox> f;
      for (int k = 0; k < 4; ++k) {
        const std::string cls = k % 2 ? "pedestrian" : "car";
        f.push_back(box("gt" + std::to_string(sc) + "_" + std::to_string(k), 10.0 * k + 0.8 * t, 3.0 * sc, -1, cls));
      }
      s.gt.push_back(f);
      for (auto& b : f) {
        b.tracking_id = "trk" + b.tracking_id;
        b.score = 0.3 + 0.1 * (b.translation[0] > 15);
      }
      s.pred.push_back(f);
    }
    scenes.push_back(std::move(s));
  }
  return scenes;
}

TEST(NuScenesTracking, PerfectTrackerScoresOne) {
  for (const char* cls : {"car", "pedestrian"}) {
    const NuClassResult r = evaluate_tracking_class(busy_scenes(), cls);
    EXPECT_DOUBLE_EQ(r.amota, 1.0) << cls;
    EXPECT_DOUBLE_EQ(r.best.mota, 1.0) << cls;
    EXPECT_EQ(r.best.ids, 0) << cls;
    EXPECT_DOUBLE_EQ(r.hota.hota, 1.0) << cls;
  }
  EXPECT_EQ(evaluate_tracking_class(busy_scenes(), "bus").gt_boxes, 0);
  EXPECT_TRUE(std::isnan(evaluate_tracking_class(busy_scenes(), "bus").amota));
}

// Property: relabelling one predicted track mid-sequence is one identity switch; swapping the
// ids of two far-apart tracks is one switch for each of the two objects.
TEST(NuScenesTracking, IdChangesCountOneSwitchPerAffectedObject) {
  auto scenes = busy_scenes();
  const double base = evaluate_tracking_class(scenes, "car").best.ids;
  EXPECT_EQ(base, 0);
  auto relabelled = scenes;
  for (int t = 5; t < 10; ++t)
    for (auto& b : relabelled[1].pred[t])
      if (b.tracking_id == "trkgt1_0") b.tracking_id = "new";
  EXPECT_EQ(evaluate_tracking_class(relabelled, "car").best.ids, base + 1);
  auto swapped = scenes;
  for (int t = 5; t < 10; ++t)
    for (auto& b : swapped[2].pred[t]) {
      if (b.tracking_id == "trkgt2_0") b.tracking_id = "trkgt2_2";
      else if (b.tracking_id == "trkgt2_2") b.tracking_id = "trkgt2_0";
    }
  const NuClassResult r = evaluate_tracking_class(swapped, "car");
  EXPECT_EQ(r.best.ids, base + 2);
  EXPECT_LT(r.hota.assa, 1.0);
}

TEST(NuScenesTracking, DistanceMatchesSklearnFormula) {
  // Large global coordinates: the expanded formula differs from the direct one only at ~1e-7 m.
  const NuVec3 a{1000.123, 1600.456, 0}, b{1001.623, 1600.456, 0};
  EXPECT_NEAR(devkit_center_distance(a, b), 1.5, 1e-6);
  EXPECT_EQ(devkit_center_distance(a, a) >= 0, true);
}


// The best-MOTA pass's match log (nova viz) counts what the evaluator reports — TP, IDS, FP, FN,
// FRAG — on noisy random scenes (misses, clutter, id changes, hidden-then-seen objects), and
// logging changes no number.
TEST(NuScenesTracking, MatchLogCountsTheBestPass) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<NuTrackingScene> scenes;
  for (int sc = 0; sc < 3; ++sc) {
    NuTrackingScene s;
    s.name = "scene-" + std::to_string(sc);
    for (int t = 0; t < 25; ++t) {
      s.timestamps.push_back(500000LL * t);
      std::vector<NuTrackingBox> g, p;
      for (int k = 0; k < 6; ++k) {
        const double x = 6.0 * k + 0.7 * t, y = 2.0 * sc;
        if (u01(rng) < 0.9) g.push_back(box("g" + std::to_string(sc) + "_" + std::to_string(k), x, y, -1));
        if (u01(rng) < 0.75) {
          const int id = k + 10 * (t / (8 + k));  // ids change now and then
          p.push_back(box("p" + std::to_string(id), x + 0.6 * (u01(rng) - 0.5), y + 0.6 * (u01(rng) - 0.5),
                          0.2 + 0.7 * u01(rng)));
        }
      }
      if (u01(rng) < 0.4) p.push_back(box("clutter" + std::to_string(t), 100 * u01(rng), 40, u01(rng)));
      s.gt.push_back(g);
      s.pred.push_back(p);
    }
    average_track_scores(s);
    interpolate_tracks(s.gt, s.timestamps);
    interpolate_tracks(s.pred, s.timestamps);
    scenes.push_back(std::move(s));
  }
  NuClassMatchLog log;
  const NuClassResult plain = evaluate_tracking_class(scenes, "car");
  const NuClassResult r = evaluate_tracking_class(scenes, "car", tracking_nips_2019_config(), &log);
  EXPECT_EQ(plain.amota, r.amota);
  EXPECT_EQ(plain.best.mota, r.best.mota);
  EXPECT_EQ(plain.hota.hota, r.hota.hota);
  ASSERT_GE(r.best_index, 0);
  EXPECT_EQ(log.threshold, r.best.confidence);
  long tp = 0, ids = 0, fn = 0, fp = 0, frag = 0, ids_events = 0;
  ASSERT_EQ(log.frames.size(), scenes.size());
  for (size_t si = 0; si < scenes.size(); ++si) {
    for (size_t t = 0; t < log.frames[si].size(); ++t) {
      const NuFrameMatches& m = log.frames[si][t];
      for (size_t i = 0; i < m.gt.size(); ++i) {
        tp += m.gt_outcome[i] == NuGtOutcome::Matched;
        ids += m.gt_outcome[i] == NuGtOutcome::Switched;
        fn += m.gt_outcome[i] == NuGtOutcome::Missed;
        EXPECT_EQ(m.gt_pred[i] >= 0, m.gt_outcome[i] != NuGtOutcome::Missed);
        if (m.gt_pred[i] >= 0) EXPECT_LT(scenes[si].pred[t][m.gt_pred[i]].score, 2.0);  // a real index
      }
      for (const auto o : m.pred_outcome) fp += o == NuPredOutcome::FalsePositive;
    }
    for (const NuTrackEvent& e : log.events[si]) {
      frag += e.kind == NuTrackEventKind::Fragmentation;
      ids_events += e.kind == NuTrackEventKind::IdSwitch;
      EXPECT_FALSE(e.previous_track_id.empty());
    }
  }
  EXPECT_EQ(tp, r.best.tp);
  EXPECT_EQ(ids, r.best.ids);
  EXPECT_EQ(ids_events, r.best.ids);
  EXPECT_EQ(fn, r.best.fn);
  EXPECT_EQ(fp, r.best.fp);
  EXPECT_EQ(frag, r.best.frag);
  EXPECT_GT(r.best.ids, 0);
  EXPECT_GT(r.best.frag, 0);
  EXPECT_GT(r.best.fp, 0);
}

}  // namespace
}  // namespace nova

namespace nova {
namespace {

// Every number of two class results, bit for bit (NaN equal to NaN).
void expect_same_result(const NuClassResult& a, const NuClassResult& b) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  ASSERT_EQ(a.curve.size(), b.curve.size());
  EXPECT_EQ(a.gt_boxes, b.gt_boxes);
  EXPECT_EQ(a.best_index, b.best_index);
  EXPECT_TRUE(same(a.amota, b.amota)) << a.amota << " " << b.amota;
  EXPECT_TRUE(same(a.amotp, b.amotp)) << a.amotp << " " << b.amotp;
  for (size_t t = 0; t < a.curve.size(); ++t) {
    const auto &x = a.curve[t], &y = b.curve[t];
    for (auto [u, v] : {std::pair{x.confidence, y.confidence}, {x.motar, y.motar}, {x.mota, y.mota}, {x.motp, y.motp},
                        {x.ids, y.ids}, {x.frag, y.frag}, {x.tid, y.tid}, {x.lgd, y.lgd}, {x.faf, y.faf}})
      EXPECT_TRUE(same(u, v)) << "threshold " << t << ": " << u << " vs " << v;
  }
  EXPECT_TRUE(same(a.hota.hota, b.hota.hota));
  EXPECT_TRUE(same(a.hota.assa, b.hota.assa));
}

// The stream keeps only scenes holding the class (the first in memory, the rest spilled): a scene
// without any box of the class changes nothing, wherever it comes.
TEST(NuScenesTracking, ScenesWithoutTheClassChangeNothing) {
  auto scenes = busy_scenes();
  NuTrackingScene no_car = scenes[1];
  no_car.name = "no-car";
  for (auto* frames : {&no_car.gt, &no_car.pred})
    for (auto& f : *frames)
      for (auto& b : f) b.name = "pedestrian";
  // Noisy predictions, so that the curve has many distinct thresholds and the MOTP real sums.
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1.2);
  for (auto& s : scenes)
    for (auto& f : s.pred)
      for (auto& b : f) b.translation[0] += n(rng), b.score += 0.05 * n(rng);
  for (auto& s : scenes) average_track_scores(s);
  const NuClassResult plain = evaluate_tracking_class(scenes, "car");
  EXPECT_GT(plain.amota, 0.2);
  EXPECT_LT(plain.amota, 1.0);
  auto padded = scenes;
  padded.insert(padded.begin(), no_car);
  padded.insert(padded.begin() + 2, no_car);
  padded.push_back(no_car);
  expect_same_result(evaluate_tracking_class(padded, "car"), plain);
}

// One scene evaluated alone (held in memory) and the same scene's metrics inside a set: a
// scene's passes depend only on that scene, so the set's IDS and FRAG at a threshold are the sum
// of its scenes' at that threshold.
TEST(NuScenesTracking, StreamedPassesAddUpOverScenes) {
  auto scenes = busy_scenes();
  for (int t = 5; t < 10; ++t)  // one switch in scene 1, one fragment in scene 2
    for (auto& b : scenes[1].pred[t])
      if (b.tracking_id == "trkgt1_0") b.tracking_id = "new";
  for (auto& b : scenes[2].pred[4]) b.translation[0] += 5;
  const NuClassResult all = evaluate_tracking_class(scenes, "car");
  double ids = 0, frag = 0;
  for (const auto& s : scenes) {
    const NuClassResult one = evaluate_tracking_class({s}, "car");
    ids += one.best.ids;
    frag += one.best.frag;
  }
  EXPECT_EQ(all.best.ids, 1);
  EXPECT_EQ(all.best.ids, ids);
  EXPECT_EQ(all.best.frag, frag);
  EXPECT_GE(all.best.frag, 1);
}

}  // namespace
}  // namespace nova
