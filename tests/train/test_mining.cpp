// Labels (GT ↔ detection ties), sample mining invariants, validation metrics, LR schedule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "detection_fixture.hpp"
#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/track/gt_matching.hpp"
#include "nova/train/lr_schedule.hpp"
#include "nova/train/pair_metrics.hpp"
#include "nova/train/sample_miner.hpp"
#include "kitti_split_fixture.hpp"

using namespace nova;
using namespace nova::train;

namespace {

using nova::testing::kitti_split;

GtObject gt_car(int frame, int id, double x, double y) {
  GtObject g;
  g.frame = frame;
  g.track_id = id;
  g.type = "Car";
  g.label = "car";
  g.box = Box3D{x, y, 0.8, 4.0, 1.8, 1.6, 0.0};
  return g;
}

// The mining scenes' cars: 4 × 1.8 × 1.6 m at z = 0.8 (the GT boxes' size), score 5.
const nova::testing::DetectionMaker kCar = nova::testing::det("car").at(0, 0, 0.8).size(4.0, 1.8, 1.6);

// n_objects cars side by side 3 m apart, driving +x at 1 m/frame; detections = GT shifted 0.1 m,
// plus one clutter detection per frame far away.
Sequence synthetic_scene(int n_objects, int n_frames) {
  Sequence s;
  s.name = "synthetic";
  s.num_frames = n_frames;
  s.has_gt = true;
  s.frames.resize(n_frames);
  s.gt.resize(n_frames);
  for (int t = 0; t < n_frames; ++t) {
    s.frames[t].index = t;
    for (int k = 0; k < n_objects; ++k) {
      s.gt[t].push_back(gt_car(t, 10 + k, 1.0 * t, 3.0 * k));
      s.frames[t].detections.push_back(kCar.frame(t).at(1.0 * t + 0.1, 3.0 * k));
    }
    s.frames[t].detections.push_back(kCar.frame(t).at(100, 100).score(0.5));  // clutter
  }
  return s;
}

std::filesystem::path kitti_dir() { return std::filesystem::path(NOVA_SHARED_DATA_DIR) / "kitti-tracking-train"; }

}  // namespace

TEST(GtMatching, TiesByHungarianOnIouAndLeavesClutter) {
  std::vector<GtObject> gt{gt_car(0, 7, 0, 0), gt_car(0, 8, 0, 2.0)};
  GtObject dc;
  dc.track_id = -1;
  dc.type = "DontCare";
  gt.push_back(dc);
  // Detection 0 overlaps both GT boxes; the Hungarian must give 7 to det 1 (its only feasible
  // partner, IoU 1) and 8 to det 0, not greedily 7 to det 0.
  std::vector<Detection> dets{kCar.frame(0).at(0, 1.0), kCar.frame(0).at(0, 0), kCar.frame(0).at(50, 0)};
  Detection ped = kCar.frame(0).at(0, 2.0);
  ped.label = "pedestrian";  // same place as GT 8 but another class: never tied
  dets.push_back(ped);
  const MatchStats s = tie_frame_to_gt(dets, gt, MatchMetric::Iou3d, 0.25, 2.0);
  EXPECT_EQ(dets[0].gt_id, 8);
  EXPECT_EQ(dets[1].gt_id, 7);
  EXPECT_EQ(dets[2].gt_id, -1);
  EXPECT_EQ(dets[3].gt_id, -1);
  EXPECT_EQ(s.matched, 2);
  EXPECT_EQ(s.gt_boxes, 2);
  // IoU of det 0 with GT 8: BEV overlap 4 × 0.8 over 2·(4·1.8) − 3.2 = 3.2/11.2 = 0.2857 >= 0.25.
  EXPECT_NEAR(iou_3d(dets[0].box, gt[1].box), 3.2 / 11.2, 1e-9);
}

TEST(GtMatching, CentreDistanceMetricForNuScenesStylePresets) {
  std::vector<GtObject> gt{gt_car(0, 3, 0, 0)};
  std::vector<Detection> dets{kCar.frame(0).at(1.9, 0), kCar.frame(0).at(0, 2.1)};
  tie_frame_to_gt(dets, gt, MatchMetric::CentreDistance, 0.25, 2.0);
  EXPECT_EQ(dets[0].gt_id, 3);  // 1.9 m <= 2 m (its IoU is only 2.1·1.8/(2·7.2 − 3.78) = 0.356)
  EXPECT_EQ(dets[1].gt_id, -1);
  dets = {kCar.frame(0).at(2.1, 0)};
  tie_frame_to_gt(dets, gt, MatchMetric::CentreDistance, 0.25, 2.0);
  EXPECT_EQ(dets[0].gt_id, -1);
}

TEST(GtMatching, DataWithoutGroundTruthIsAClearError) {
  Sequence s = synthetic_scene(2, 3);
  s.has_gt = false;
  s.name = "0042";
  try {
    tie_sequence_to_gt(s, MatchMetric::Iou3d, 0.25, 2.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sequence 0042: no ground truth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SampleMiner({s}, kitti_split(), MiningConfig{}), Error);
}

TEST(SampleMiner, PositivesShareIdentityNegativesNever) {
  MiningConfig c;
  c.seed = 5;
  SampleMiner m({synthetic_scene(5, 20)}, kitti_split(), c);
  // Anchors: 5 tracks × 19 frames with a previous observation.
  ASSERT_EQ(m.num_anchors(), 95u);
  auto st = m.stream(0);
  PairSample s;
  int n = 0;
  while (st.next(s)) {
    ++n;
    ASSERT_FALSE(s.history.empty());
    EXPECT_LE(s.history.size(), 3u);
    for (const auto& h : s.history) {
      EXPECT_EQ(h.gt_id, s.track_id);
      EXPECT_LT(h.frame, s.frame);
    }
    for (size_t i = 1; i < s.history.size(); ++i) EXPECT_LT(s.history[i - 1].frame, s.history[i].frame);
    EXPECT_EQ(s.candidate.frame, s.frame);
    if (s.same) {
      EXPECT_EQ(s.kind, SampleKind::Positive);
      EXPECT_EQ(s.candidate.gt_id, s.track_id);
      EXPECT_GT(s.iou_target, 0.0);
      EXPECT_LE(s.iou_target, 1.0);
    } else {
      EXPECT_NE(s.candidate.gt_id, s.track_id);
      EXPECT_EQ(s.iou_target, 0.0);
    }
    if (s.kind == SampleKind::HardNegative) {
      // Among the 3 nearest others to the track's last box: lanes are 3 m apart in y, so fewer
      // than 3 other lanes are strictly nearer, and the far clutter is never picked.
      const double lane = s.history.back().box.y / 3.0, cand_lane = s.candidate.box.y / 3.0;
      EXPECT_LT(s.candidate.box.x, 90.0);
      int nearer = 0;
      for (int j = 0; j < 5; ++j)
        nearer += j != std::lround(lane) && std::abs(j - lane) < std::abs(cand_lane - lane) - 1e-9;
      EXPECT_LT(nearer, 3);
    }
  }
  EXPECT_EQ(n, 95);
}

// discard_novel (the paper's Table V alternative to hybrid prompting): no pair shows a Novel
// object, neither as a track nor as a negative; without it the same scene's pedestrian is in.
TEST(SampleMiner, DiscardingNovelLeavesNoNovelObjectInAnyPair) {
  Sequence scene = synthetic_scene(3, 20);
  for (int t = 0; t < 20; ++t) {  // a pedestrian (Novel in the KITTI split) walking between the lanes
    GtObject g = gt_car(t, 99, 0.5 * t, 1.5);
    g.type = "Pedestrian";
    g.label = "pedestrian";
    g.box = Box3D{0.5 * t, 1.5, 0.9, 0.8, 0.6, 1.8, 0.0};
    scene.gt[t].push_back(g);
    scene.frames[t].detections.push_back(
        nova::testing::det("pedestrian").frame(t).at(0.5 * t + 0.05, 1.5, 0.9).size(0.8, 0.6, 1.8));
  }
  auto shows_pedestrian = [](SampleMiner& m) {
    int n = 0;
    auto st = m.stream(0);
    PairSample s;
    while (st.next(s)) {
      bool p = s.track_id == 99 || s.candidate.gt_id == 99 || s.candidate.label == "pedestrian";
      for (const auto& h : s.history) p = p || h.label == "pedestrian";
      n += p;
    }
    return n;
  };
  MiningConfig c;
  c.seed = 2;
  SampleMiner kept({scene}, kitti_split(), c);
  EXPECT_EQ(kept.num_anchors(), 4u * 19u);
  EXPECT_GT(shows_pedestrian(kept), 0);
  c.discard_novel = true;
  SampleMiner discarded({scene}, kitti_split(), c);
  EXPECT_EQ(discarded.num_anchors(), 3u * 19u);
  EXPECT_EQ(shows_pedestrian(discarded), 0);
  // On-policy pairs showing a Novel label are dropped, the others kept.
  PairSample base_pair, novel_pair;
  base_pair.candidate.label = "car";
  base_pair.history = {base_pair.candidate};
  novel_pair.candidate.label = "car";
  novel_pair.history = {base_pair.candidate};
  novel_pair.history[0].label = "pedestrian";
  discarded.set_on_policy({base_pair, novel_pair, base_pair});
  EXPECT_EQ(discarded.num_on_policy(), 2u);
}

TEST(SampleMiner, HistoryIsTheLastThreeObservations) {
  MiningConfig c;
  SampleMiner m({synthetic_scene(1, 10)}, kitti_split(), c);
  const auto order = m.epoch_order(0, false);
  // Anchor 0: candidate at frame 1, history {0}; anchor 5: frame 6, history {3, 4, 5}.
  PairSample s0 = m.sample(order, 0, 0), s5 = m.sample(order, 0, 5);
  ASSERT_EQ(s0.history.size(), 1u);
  EXPECT_EQ(s0.frame, 1);
  ASSERT_EQ(s5.history.size(), 3u);
  EXPECT_EQ(s5.history[0].frame, 3);
  EXPECT_EQ(s5.history[2].frame, 5);
  EXPECT_EQ(s5.frame, 6);
}

TEST(SampleMiner, RatiosHoldOverALargeSample) {
  MiningConfig c;
  c.seed = 11;
  c.ratio_positive = 0.5;
  c.ratio_hard = 0.3;
  c.ratio_local = 0.1;
  c.ratio_random = 0.1;
  c.local_radius = 4.0;  // every track has a neighbour 3 m away
  SampleMiner m({synthetic_scene(6, 400)}, kitti_split(), c);
  std::map<SampleKind, int> count;
  long total = 0;
  for (int epoch = 0; epoch < 2; ++epoch) {
    auto st = m.stream(epoch);
    PairSample s;
    while (st.next(s)) {
      ++count[s.kind];
      ++total;
    }
  }
  ASSERT_EQ(total, 2 * 6 * 399);
  // 4788 draws: binomial σ of a 0.5 share is 0.0072, of 0.1 is 0.0043; 4σ bands.
  EXPECT_NEAR(count[SampleKind::Positive] / double(total), 0.5, 0.03);
  EXPECT_NEAR(count[SampleKind::HardNegative] / double(total), 0.3, 0.027);
  EXPECT_NEAR(count[SampleKind::LocalNegative] / double(total), 0.1, 0.018);
  EXPECT_NEAR(count[SampleKind::RandomNegative] / double(total), 0.1, 0.018);
}

TEST(SampleMiner, SameSeedSameSamplesOtherSeedOthers) {
  auto collect = [](uint64_t seed, int epoch) {
    MiningConfig c;
    c.seed = seed;
    SampleMiner m({synthetic_scene(4, 30)}, kitti_split(), c);
    std::vector<std::tuple<int, int, int, double, double>> out;
    auto st = m.stream(epoch);
    PairSample s;
    while (st.next(s)) out.emplace_back(s.track_id, s.frame, s.candidate.gt_id, s.candidate.box.x, s.iou_target);
    return out;
  };
  EXPECT_EQ(collect(3, 0), collect(3, 0));
  EXPECT_NE(collect(3, 0), collect(4, 0));
  EXPECT_NE(collect(3, 0), collect(3, 1));  // each epoch reshuffles and redraws
}

TEST(SampleMiner, StreamFromAnyPositionEqualsTheFullStream) {
  MiningConfig c;
  c.seed = 9;
  SampleMiner m({synthetic_scene(3, 15)}, kitti_split(), c);
  std::vector<PairSample> full;
  auto st = m.stream(2);
  PairSample s;
  while (st.next(s)) full.push_back(s);
  auto tail = m.stream(2, true, 17);
  for (size_t i = 17; i < full.size(); ++i) {
    ASSERT_TRUE(tail.next(s));
    EXPECT_EQ(s.track_id, full[i].track_id);
    EXPECT_EQ(s.frame, full[i].frame);
    EXPECT_EQ(s.candidate.box, full[i].candidate.box);
  }
  EXPECT_FALSE(tail.next(s));
}

TEST(SampleMiner, GroundTruthOnlyTrainingJittersEverything) {
  MiningConfig c;
  c.source = BoxSource::GroundTruth;
  c.gt_score = 1.0;
  Sequence seq = synthetic_scene(3, 10);
  for (auto& f : seq.frames) f.detections.clear();  // no detector run at all
  SampleMiner m({seq}, kitti_split(), c);
  EXPECT_EQ(m.num_anchors(), 27u);
  auto st = m.stream(0);
  PairSample s;
  while (st.next(s)) {
    EXPECT_EQ(s.candidate.score, 1.0);
    EXPECT_GE(s.candidate.gt_id, 10);  // no clutter in GT mode
    // Jittered: never exactly on the GT lattice (x = t, y = 3k).
    EXPECT_NE(s.candidate.box.x, static_cast<double>(s.frame));
  }
  // No jitter → positives are the GT box itself: IoU target 1.
  c.jitter_centre = c.jitter_size = c.jitter_yaw = 0;
  c.ratio_hard = c.ratio_random = 0;
  c.ratio_local = 0;
  EXPECT_THROW(SampleMiner({seq}, kitti_split(), c), Error);  // no negatives at all is refused
  c.ratio_random = 1e-9;
  SampleMiner exact({seq}, kitti_split(), c);
  auto st2 = exact.stream(0);
  int positives = 0;
  while (st2.next(s))
    if (s.same) {
      EXPECT_NEAR(s.iou_target, 1.0, 1e-9);
      ++positives;
    }
  EXPECT_GT(positives, 20);
}

TEST(SampleMiner, RealKittiSequenceInvariants) {
  if (!std::filesystem::exists(kitti_dir())) GTEST_SKIP() << "shared KITTI data absent";
  const ClassSplit split = kitti_split();
  KittiDataset ds = load_kitti_dataset(kitti_dir().string(), split);
  std::vector<Sequence> seqs;
  for (auto& s : ds.sequences)
    if (s.name == "0002") seqs.push_back(s);
  ASSERT_EQ(seqs.size(), 1u);
  Sequence labelled = seqs[0];
  const MatchStats st = tie_sequence_to_gt(labelled, MatchMetric::Iou3d, 0.25, 2.0);
  EXPECT_GT(st.matched, st.detections / 10);  // PointRCNN hits a good part of the objects
  EXPECT_LT(st.matched, st.detections);        // and has clutter
  MiningConfig c;
  c.seed = 1;
  SampleMiner m(seqs, split, c);
  ASSERT_GT(m.num_anchors(), 500u);
  auto stream = m.stream(0);
  PairSample s;
  long n = 0, pos = 0, novel_seen = 0;
  while (stream.next(s)) {
    ++n;
    if (s.same) {
      ++pos;
      ASSERT_EQ(s.candidate.gt_id, s.track_id);
    } else {
      ASSERT_NE(s.candidate.gt_id, s.track_id);
    }
    for (const auto& h : s.history) ASSERT_EQ(h.gt_id, s.track_id);
    novel_seen += s.candidate.label == "pedestrian";
  }
  EXPECT_NEAR(pos / double(n), 0.5, 0.06);
  EXPECT_GT(novel_seen, 0);  // pedestrians are trained (shown as Unknown by hybrid prompting)
}

TEST(PairMetrics, RocAucGoldenValues) {
  // Perfect, inverted, and a hand-worked mixed case: positives {0.9, 0.4}, negatives {0.5, 0.1}:
  // pairs (0.9>0.5, 0.9>0.1, 0.4<0.5, 0.4>0.1) → 3/4.
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8, 0.2, 0.1}, {true, true, false, false}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.1, 0.2, 0.8, 0.9}, {true, true, false, false}), 0.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.4, 0.5, 0.1}, {true, true, false, false}), 0.75);
  // A tie between a positive and a negative counts one half: (1 + 0.5) / 2.
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.3, 0.3}, {true, true, false}), 0.75);
  EXPECT_TRUE(std::isnan(roc_auc({0.5, 0.6}, {true, true})));
  EXPECT_DOUBLE_EQ(pair_accuracy({0.9, 0.4, 0.5, 0.1}, {true, true, false, false}), 0.5);
}

TEST(LrSchedule, WarmupThenCosineToZero) {
  // 100 steps, 10 % warm-up: steps 0..9 ramp 0.1..1.0, step 10 is the cosine's top, step 55 its middle.
  EXPECT_DOUBLE_EQ(lr_factor(0, 100, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(lr_factor(9, 100, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(lr_factor(10, 100, 0.1), 1.0);
  EXPECT_NEAR(lr_factor(55, 100, 0.1), 0.5, 1e-12);
  EXPECT_NEAR(lr_factor(99, 100, 0.1), 0.5 * (1 + std::cos(M_PI * 89.0 / 90.0)), 1e-12);
  EXPECT_LT(lr_factor(99, 100, 0.1), 0.001);
}
