// The oracle scorer reproduces ground-truth identities when the detections are the ground truth
// (even where two objects pass close by, which the kinematic scorer alone may swap); untied
// detections start tracks but never continue one. The tracker's "changed associations" count
// against a prior: zero when the refiner agrees, one per refused or re-made match otherwise.
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "nova/assoc/kinematic_scorer.hpp"
#include "nova/assoc/oracle_scorer.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/track/gt_matching.hpp"
#include "nova/track/tracker.hpp"
#include "kinematic_fixture.hpp"

using namespace nova;
using nova::testing::det;
using nova::testing::kitti_like;

namespace {

// Three cars over 20 frames; cars 7 and 9 cross each other's lane (centres 2 m apart at frame 10).
Sequence crossing_scene() {
  Sequence s;
  s.name = "cross";
  s.has_gt = true;
  s.num_frames = 20;
  for (int i = 0; i < 20; ++i) {
    Frame f;
    f.index = i;
    std::vector<GtObject> gt;
    auto add = [&](int id, double x, double y) {
      GtObject g;
      g.frame = i;
      g.track_id = id;
      g.type = "Car";
      g.label = "car";
      g.box = det().at(x, y).get().box;
      gt.push_back(g);
      Detection d = det().at(x, y);
      d.frame = i;
      f.detections.push_back(d);
    };
    add(7, 10 + 1.0 * i, -3 + 0.3 * i);
    add(9, 12 + 1.0 * i, 3 - 0.3 * i);
    add(4, 40 - 0.5 * i, 8);
    s.frames.push_back(std::move(f));
    s.gt.push_back(std::move(gt));
  }
  return s;
}

}  // namespace

TEST(OracleScorer, ReproducesGroundTruthIdentitiesOnGroundTruthDetections) {
  Sequence s = crossing_scene();
  tie_sequence_to_gt(s, MatchMetric::Iou3d, 0.25, 2.0);
  OracleScorer oracle;
  TrackerConfig c = nova::testing::ab3dmot_tracker();
  c.motion.report = ReportedBox::Detection;  // the boxes written are the (GT) detections
  Tracker t(c, oracle);
  const SequenceResult r = t.run(s);
  std::map<int, int> track_to_gt, gt_to_track;
  long rows = 0;
  for (std::size_t i = 0; i < r.frames.size(); ++i)
    for (const TrackedObject& o : r.frames[i]) {
      // Find the GT object this reported box came from (the detections are the GT boxes).
      int gt_id = -1;
      for (const GtObject& g : s.gt[i])
        if (std::abs(g.box.x - o.det.box.x) < 0.5 && std::abs(g.box.y - o.det.box.y) < 0.5) gt_id = g.track_id;
      ASSERT_GE(gt_id, 0) << "frame " << i;
      auto [a, new_a] = track_to_gt.emplace(o.track_id, gt_id);
      auto [b, new_b] = gt_to_track.emplace(gt_id, o.track_id);
      EXPECT_EQ(a->second, gt_id) << "track " << o.track_id << " changed object at frame " << i;
      EXPECT_EQ(b->second, o.track_id) << "object " << gt_id << " changed track at frame " << i;
      ++rows;
    }
  EXPECT_EQ(rows, 60);
  EXPECT_EQ(track_to_gt.size(), 3u);
}

TEST(OracleScorer, UntiedDetectionsNeverContinueATrack) {
  OracleScorer oracle;
  Tracker t(nova::testing::ab3dmot_tracker(), oracle);
  t.begin_sequence("s");
  for (int i = 0; i < 4; ++i) {
    Detection d = det().at(10 + 0.1 * i, 0);  // gt_id -1: clutter
    t.step(nova::testing::frame(i, {d}));
  }
  EXPECT_EQ(t.run_stats().matches, 0);
  EXPECT_EQ(t.run_stats().births, 4);
}

TEST(ChangedAssociations, CountsMatchesTheRefinerMadeOrRefusedAgainstThePrior) {
  struct Refiner : PairScorer {
    double p = 1.0;
    std::string name() const override { return "r"; }
    void score(const ScoreRequest& req, PairScores& s) override {
      for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r)
        for (int c = 0; c < static_cast<int>(req.detections.size()); ++c)
          if (req.gate->at(r, c)) s.set(r, c, static_cast<float>(p));
    }
  };
  auto run = [](double refiner_p) {
    auto refiner = std::make_unique<Refiner>();
    refiner->p = refiner_p;
    PriorFusedScorer f(std::make_unique<KinematicScorer>(kitti_like()), std::move(refiner), PriorFusion{0, 0.5});
    Tracker t(nova::testing::ab3dmot_tracker(), f);
    t.begin_sequence("s");
    for (int i = 0; i < 5; ++i) t.step(nova::testing::frame(i, {det().at(10 + 0.5 * i, 0), det().at(30 + 0.5 * i, 5)}));
    return t.run_stats();
  };
  const RunStats agree = run(0.9);  // above the veto: the prior's matches stand
  EXPECT_EQ(agree.changed_matches, 0);
  EXPECT_EQ(agree.compared_matches, 8);  // 2 tracks x frames 1..4
  EXPECT_EQ(changed_associations_line("lm", agree), "lm changed 0 of 8 associations (0.00 %)");
  const RunStats veto = run(0.1);  // every asked pair vetoed: each of the prior's matches refused
  EXPECT_EQ(veto.changed_matches, veto.compared_matches);
  EXPECT_GT(veto.changed_matches, 0);
  EXPECT_EQ(veto.matches, 0);
  KinematicScorer plain(kitti_like());
  Tracker t(nova::testing::ab3dmot_tracker(), plain);
  t.begin_sequence("s");
  t.step(nova::testing::frame(0, {det().at(10, 0)}));
  t.step(nova::testing::frame(1, {det().at(10.5, 0)}));
  EXPECT_EQ(changed_associations_line("kinematic", t.run_stats()), "");  // no reference kept
}
