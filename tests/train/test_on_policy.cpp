// On-policy pairs: every pair the kinematic tracker would show the LM is recorded with the track's
// history as the tracker holds it and the right label (same GT identity as the track's last
// detection); a neighbour close enough to pass the kinematic gate is recorded as a negative; the
// miner draws them at train.ratios.on_policy.
#include <gtest/gtest.h>

#include <memory>

#include "nova/assoc/kinematic_scorer.hpp"
#include "nova/track/gt_matching.hpp"
#include "nova/train/on_policy_pairs.hpp"
#include "nova/train/sample_miner.hpp"

using namespace nova;
using namespace nova::train;

namespace {

// Two cars driving side by side, 2.5 m apart (their boxes' GIoU is about −0.16, inside the car
// gate of −0.2), plus a clutter box that appears in every third frame.
Sequence side_by_side() {
  Sequence s;
  s.name = "pair";
  s.has_gt = true;
  s.num_frames = 12;
  for (int i = 0; i < 12; ++i) {
    Frame f;
    f.index = i;
    std::vector<GtObject> gt;
    for (int id : {1, 2}) {
      GtObject g;
      g.frame = i;
      g.track_id = id;
      g.type = "Car";
      g.label = "car";
      g.box = Box3D{10 + 1.0 * i, id == 1 ? 0.0 : 2.5, 0, 4.2, 1.8, 1.6, 0};
      gt.push_back(g);
      Detection d;
      d.frame = i;
      d.box = g.box;
      d.label = "car";
      d.score = 0.9;
      f.detections.push_back(d);
    }
    if (i % 3 == 2) {
      Detection c;
      c.frame = i;
      c.box = Box3D{10 + 1.0 * i + 1.0, -2.0, 0, 4.2, 1.8, 1.6, 0};
      c.label = "car";
      c.score = 0.3;
      f.detections.push_back(c);
    }
    s.frames.push_back(std::move(f));
    s.gt.push_back(std::move(gt));
  }
  return s;
}

ScorerSetup kinematic_setup() {
  ScorerSetup s;
  const KinematicConfig k;
  s.scorer = std::make_unique<KinematicScorer>(k);
  s.tracker.motion = k.motion;  // as the kinematic factory sets it (scorer_registry.cpp)
  s.tracker.class_gate = true;
  s.tracker.rule = FeasibilityRule::ThresholdAfter;
  s.tracker.defaults.min_hits = 1;
  s.tracker.defaults.max_age = 2;
  s.tracker.history_length = 3;
  return s;
}

}  // namespace

TEST(OnPolicyPairs, CarryTheTrackersHistoryAndTheRightLabels) {
  std::vector<Sequence> seqs = {side_by_side()};
  tie_sequence_to_gt(seqs[0], MatchMetric::Iou3d, 0.25, 2.0);
  ScorerSetup setup = kinematic_setup();
  OnPolicyStats st;
  const auto pairs = collect_on_policy_pairs(seqs, setup, &st);
  ASSERT_GT(pairs.size(), 20u);
  EXPECT_EQ(st.pairs, static_cast<long>(pairs.size()));
  long same = 0, different = 0;
  for (const PairSample& p : pairs) {
    EXPECT_EQ(p.kind, SampleKind::OnPolicy);
    ASSERT_FALSE(p.history.empty());
    EXPECT_LE(p.history.size(), 3u);
    for (std::size_t k = 1; k < p.history.size(); ++k) EXPECT_LT(p.history[k - 1].frame, p.history[k].frame);
    EXPECT_LT(p.history.back().frame, p.frame);
    const int identity = p.history.back().gt_id;
    EXPECT_EQ(p.same, identity >= 0 && p.candidate.gt_id == identity);
    if (p.same) {
      ++same;
      EXPECT_NEAR(p.iou_target, 1.0, 1e-9);  // the detections are the GT boxes
    } else {
      ++different;
      EXPECT_EQ(p.iou_target, 0.0);
    }
  }
  EXPECT_EQ(st.same, same);
  EXPECT_EQ(same, 22);       // 2 cars x frames 1..11, each continuation asked once
  EXPECT_GT(different, 10);  // the neighbour in the gate, and the clutter
}

TEST(OnPolicyPairs, MinerDrawsThemAtTheirRatio) {
  std::vector<Sequence> seqs = {side_by_side()};
  tie_sequence_to_gt(seqs[0], MatchMetric::Iou3d, 0.25, 2.0);
  ScorerSetup setup = kinematic_setup();
  auto pairs = collect_on_policy_pairs(seqs, setup);
  ClassSplit split({"car"}, {}, {"car"}, {});
  MiningConfig mc;  // positive 0.5, hard 0.4, random 0.1
  mc.ratio_on_policy = 1.0;
  auto count = [&](const MiningConfig& c, bool give) {
    SampleMiner m(seqs, split, c);
    if (give) m.set_on_policy(pairs);
    long on = 0, n = 0;
    for (int e = 0; e < 20; ++e) {
      auto s = m.stream(e);
      PairSample p;
      while (s.next(p)) {
        ++n;
        on += p.kind == SampleKind::OnPolicy;
      }
    }
    return std::pair<long, long>{on, n};
  };
  const auto [on, n] = count(mc, true);
  ASSERT_GT(n, 300);
  EXPECT_NEAR(static_cast<double>(on) / n, 0.5, 0.08);  // 1.0 of 2.0 total weight
  EXPECT_EQ(count(mc, false).first, 0);                 // none given: the paper's kinds only
  MiningConfig off;
  EXPECT_EQ(count(off, true).first, 0);                 // ratio 0: none drawn
}

TEST(OnPolicyPairs, GatedCellsAddThePairsTheKinematicScorerRejects) {
  // train.on_policy_cells: gated records every gated cell the scorer evaluated: the accepted
  // ones (the same pairs, in the same order, as `accepted`) and those below its threshold.
  std::vector<Sequence> seqs = {side_by_side()};
  tie_sequence_to_gt(seqs[0], MatchMetric::Iou3d, 0.25, 2.0);
  ScorerSetup a = kinematic_setup(), g = kinematic_setup();
  OnPolicyStats sa, sg;
  const auto accepted = collect_on_policy_pairs(seqs, a, &sa);
  const auto gated = collect_on_policy_pairs(seqs, g, &sg, /*gated=*/true);
  ASSERT_GT(gated.size(), accepted.size());
  EXPECT_EQ(sg.pairs, static_cast<long>(gated.size()));
  std::size_t k = 0;
  for (const PairSample& p : gated) {
    const bool is_accepted = k < accepted.size() && accepted[k].frame == p.frame &&
                             accepted[k].candidate.box.x == p.candidate.box.x &&
                             accepted[k].candidate.box.y == p.candidate.box.y &&
                             accepted[k].history.back().box.y == p.history.back().box.y;
    if (is_accepted) ++k;
    EXPECT_EQ(p.same, p.history.back().gt_id >= 0 && p.candidate.gt_id == p.history.back().gt_id);
  }
  EXPECT_EQ(k, accepted.size());  // the accepted pairs are a subsequence of the gated ones
  // Every true continuation is accepted here; the extra pairs are all negatives (far clutter,
  // the other car's track), which the rescue question must learn to refuse.
  EXPECT_EQ(sg.same, sa.same);
  EXPECT_GT(sg.pairs - sg.same, sa.pairs - sa.same);
}
