// The V2X-Seq-SPD protocol (AB3DMOT matching on LiDAR-frame boxes, no image ignore rules) over
// nova::Sequence / SequenceResult, as the V2X reader feeds it.
#include <gtest/gtest.h>

#include <cmath>

#include "nova/core/error.hpp"
#include "nova/eval/clear_mot_lidar.hpp"

namespace nova {
namespace {

Box3D car_at(double x, double y) { return Box3D{x, y, 0.8, 4.0, 1.8, 1.6, 0.3}; }

// Two cars and a pedestrian over `n` frames; the pedestrian carries "truncation" and a tiny 2D
// box, which this protocol must not look at.
Sequence scene(int n) {
  Sequence s;
  s.name = "0007";
  s.num_frames = n;
  s.has_gt = true;
  s.gt.resize(n);
  for (int f = 0; f < n; ++f) {
    for (int k = 0; k < 2; ++k) {
      GtObject g;
      g.frame = f, g.track_id = k, g.label = "car", g.box = car_at(10 + 0.5 * f, -4 + 8 * k);
      s.gt[f].push_back(g);
    }
    GtObject p;
    p.frame = f, p.track_id = 9, p.label = "pedestrian", p.truncation = 2, p.occlusion = 3;
    p.box2d = {0, 0, 5, 5};
    p.box = Box3D{6, 2, 0.9, 0.6, 0.6, 1.7, 0};
    s.gt[f].push_back(p);
  }
  return s;
}

SequenceResult as_results(const Sequence& s, double score) {
  SequenceResult r;
  r.name = s.name;
  r.frames.resize(s.gt.size());
  for (size_t f = 0; f < s.gt.size(); ++f)
    for (const auto& g : s.gt[f]) {
      TrackedObject t;
      t.track_id = 100 + g.track_id;
      t.det.box = g.box, t.det.label = g.label, t.det.score = score;
      r.frames[f].push_back(t);
    }
  return r;
}

const ClassSplit kSplit({"car", "van", "pedestrian", "bus"}, {}, {"car", "van", "pedestrian"}, {"bus"});

TEST(LidarProtocol, PerfectTrackerScoresOneWithoutIgnoreRules) {
  const Sequence s = scene(50);  // ≥ 40 boxes per class, so all 40 recall levels are sampled
  const auto evs = evaluate_lidar_protocol({s}, {as_results(s, 2.0)}, {"car", "pedestrian"}, {});
  ASSERT_EQ(evs.size(), 2u);
  for (const auto& ev : evs) {
    EXPECT_NEAR(ev.result.samota, 1.0, 1e-12) << ev.cls;
    EXPECT_DOUBLE_EQ(ev.result.best.mota, 1.0);
    EXPECT_NEAR(ev.hota.hota, 1.0, 1e-9);
  }
  // The truncated/occluded pedestrian counts: no ignore rules in this protocol.
  EXPECT_EQ(evs[1].result.best.n_gt, 50);
  EXPECT_EQ(evs[1].result.best.n_igt, 0);
}

TEST(LidarProtocol, MissedPedestrianIsAnFnAndClassesStaySeparate) {
  const Sequence s = scene(10);
  SequenceResult r = as_results(s, 1.0);
  for (auto& f : r.frames) f.pop_back();        // drop the pedestrian
  r.frames[4][0].det.label = "van";             // a car reported as van: FN for car, FP for van
  const auto evs = evaluate_lidar_protocol({s}, {r}, {"car", "pedestrian", "van"}, {});
  EXPECT_EQ(evs[0].result.best.fn, 1);
  EXPECT_EQ(evs[1].result.best.fn, 10);
  EXPECT_DOUBLE_EQ(evs[1].result.samota, 0.0);
  EXPECT_EQ(evs[2].num_predictions, 1);
  const EvalReport rep = lidar_protocol_report("v2x", {s.name}, evs, kSplit, {});
  ASSERT_EQ(rep.aggregates.size(), 2u);  // Base and All (no Novel class evaluated)
  EXPECT_EQ(rep.aggregates[0].name, "Base");
  EXPECT_DOUBLE_EQ(rep.aggregates[0].value("FN"), 1 + 10 + 0);
  EXPECT_EQ(rep.sequences.size(), 1u);
}

TEST(LidarProtocol, IouIsTheLidarFrameIou) {
  // Shift a car's prediction 2.4 m along its heading (yaw 0.3): IoU 1.6/6.4 → matched at 0.25,
  // missed at 0.3.
  Sequence s = scene(1);
  SequenceResult r = as_results(s, 1.0);
  Box3D& b = r.frames[0][0].det.box;
  b.x += 2.4 * std::cos(0.3), b.y += 2.4 * std::sin(0.3);
  LidarEvalOptions o;
  EXPECT_EQ(evaluate_lidar_protocol({s}, {r}, {"car"}, o)[0].result.best.tp, 2);
  o.iou_threshold = 0.3;
  EXPECT_EQ(evaluate_lidar_protocol({s}, {r}, {"car"}, o)[0].result.best.tp, 1);
}

TEST(LidarProtocol, MissingResultSequenceHasNoPredictionsAndDuplicateIdsAreErrors) {
  const Sequence s = scene(5);
  const auto evs = evaluate_lidar_protocol({s}, {}, {"car"}, {});
  EXPECT_EQ(evs[0].num_predictions, 0);
  EXPECT_EQ(evs[0].result.best.fn, 10);
  SequenceResult r = as_results(s, 1.0);
  r.frames[2][1].track_id = r.frames[2][0].track_id;
  EXPECT_THROW(evaluate_lidar_protocol({s}, {r}, {"car"}, {}), Error);
}

}  // namespace
}  // namespace nova
