// OnlineTracker (the per-frame API): frame by frame it gives what Tracker::run gives on the same
// sequence (the shared KITTI data, kinematic scorer; track-mean scores after finish()); bad input
// is a one-line nova::Error naming the detection and field, and leaves the tracker unchanged;
// an ego pose keeps a parked car one track while the vehicle drives past it; reset restarts ids.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "error_of.hpp"
#include "detection_fixture.hpp"
#include "nova/nova.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/track/tracker.hpp"

using namespace nova;
using nova::testing::error_of;

namespace {

const std::string kPreset = std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml";
const std::string kKitti = std::string(NOVA_SHARED_DATA_DIR) + "/kitti-tracking-train";

// A raw detector label ("Car": the tracker canonicalises it), 4 × 1.8 × 1.5 m at z = -0.8, score 5.
const nova::testing::DetectionMaker kCar = nova::testing::det("Car").at(0, 0, -0.8).size(4.0, 1.8, 1.5);

}  // namespace

TEST(OnlineTracker, FrameByFrameEqualsTheBatchTrackerOnKitti) {
  if (!std::filesystem::exists(kKitti)) GTEST_SKIP() << "no shared KITTI data at " << kKitti;
  const DatasetPreset preset = load_preset(kPreset);
  DatasetReadOptions ro;
  std::vector<Sequence> seqs =
      select_sequences(make_dataset_format("kitti")->read(kKitti, preset, ro), {"0000", "0005"}, "");
  ScorerContext ctx{preset, {}};
  ScorerSetup setup = make_scorer("kinematic", ctx);
  Tracker batch(setup.tracker, *setup.scorer);
  OnlineTracker online(preset);
  long boxes = 0;
  for (const Sequence& s : seqs) {
    const SequenceResult want = batch.run(s);
    online.reset(s.name);
    for (const Frame& f : s.frames) online.step(f.detections, 0.1 * f.index);
    const SequenceResult got = online.finish();
    ASSERT_EQ(got.frames.size(), want.frames.size());
    for (std::size_t i = 0; i < got.frames.size(); ++i) {
      ASSERT_EQ(got.frames[i].size(), want.frames[i].size()) << s.name << " frame " << i;
      for (std::size_t k = 0; k < got.frames[i].size(); ++k) {
        const auto &a = got.frames[i][k], &b = want.frames[i][k];
        EXPECT_EQ(a.track_id, b.track_id);
        EXPECT_EQ(a.det.box, b.det.box);
        EXPECT_EQ(a.det.score, b.det.score);
        EXPECT_EQ(a.det.label, b.det.label);
        ++boxes;
      }
    }
  }
  EXPECT_GT(boxes, 1000);
}

TEST(OnlineTracker, BadInputIsAOneLineErrorAndChangesNothing) {
  OnlineTracker t(kPreset);
  t.step({kCar.at(10, 0)});
  ASSERT_EQ(t.frames(), 1);
  Detection nan_box = kCar.at(11, 0);
  nan_box.box.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { t.step({kCar.at(11, 0), nan_box}); }), "detection 1: box y is not finite");
  Detection flat = kCar.at(11, 0);
  flat.box.h = 0;
  EXPECT_EQ(error_of([&] { t.step({flat}); }), "detection 0: box l, w, h must be > 0");
  Detection nan_score = kCar.at(11, 0);
  nan_score.score = std::nan("");
  EXPECT_EQ(error_of([&] { t.step({nan_score}); }), "detection 0: score is not finite");
  Detection plane = kCar.at(11, 0);
  plane.label = "Airplane";
  EXPECT_NE(error_of([&] { t.step({plane}); }).find("detection 0: label 'Airplane' is not a class of"),
            std::string::npos);
  EXPECT_NE(error_of([&] { t.step({kCar.at(11, 0)}, -1.0); }).find("before the previous frame's"), std::string::npos);
  EXPECT_EQ(t.frames(), 1);  // none of the refused frames was tracked
  // The track continues as if nothing happened.
  const auto& out = t.step({kCar.at(10.5, 0)}, 0.1);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 1);
  EXPECT_EQ(out[0].state, TrackState::Active);
  // An unlisted label is tracked when asked for.
  OnlineTrackerOptions o;
  o.allow_unlisted_labels = true;
  OnlineTracker open(kPreset, o);
  EXPECT_NO_THROW(open.step({plane}));
  EXPECT_EQ(open.frames(), 1);
  EXPECT_NE(error_of([] { OnlineTracker x(kPreset, OnlineTrackerOptions{"no_such_scorer", {}, false}); })
                .find("unknown scorer 'no_such_scorer'"), std::string::npos);
  EXPECT_NE(error_of([] { OnlineTracker x("/nonexistent/preset.yaml"); }).find("/nonexistent/preset.yaml"),
            std::string::npos);
}

TEST(OnlineTracker, EgoPoseKeepsAParkedCarOneTrackWhileTheVehicleDrives) {
  // The vehicle drives +10 m per frame along world x; a car parked at world x = 60 appears at
  // ego x = 60 − 10 t. In the ego frame the car jumps 10 m per frame (GIoU far below the car's
  // −0.2 threshold: a new track each frame without poses); with poses it stays still in the world, one track, reported
  // back in each frame's ego coordinates.
  auto run = [](bool with_pose, std::vector<int>& ids, std::vector<double>& xs) {
    OnlineTracker t(kPreset);
    for (int f = 0; f < 5; ++f) {
      const double ego_x = 10.0 * f;
      std::optional<EgoPose> pose;
      if (with_pose) pose = EgoPose{ego_x, 0, 0, 0};
      for (const TrackOutput& o : t.step({kCar.at(60 - ego_x, 2)}, 0.1 * f, pose))
        if (o.state == TrackState::Active) {
          ids.push_back(o.id);
          xs.push_back(o.box.x);
        }
    }
  };
  std::vector<int> ids, no_pose_ids;
  std::vector<double> xs, no_pose_xs;
  run(true, ids, xs);
  run(false, no_pose_ids, no_pose_xs);
  ASSERT_GE(ids.size(), 3u);
  for (int id : ids) EXPECT_EQ(id, 1);
  for (std::size_t i = 0; i < xs.size(); ++i)
    EXPECT_NEAR(xs[i], 60 - 10.0 * static_cast<double>(5 - xs.size() + i), 1e-9);
  // Without poses every frame starts a new tentative track (min_hits 2): none is ever matched.
  EXPECT_TRUE(no_pose_ids.empty());
}

TEST(OnlineTracker, ResetRestartsIdsAndFinishHasEveryFrame) {
  OnlineTracker t(kPreset);
  for (int f = 0; f < 4; ++f) t.step({kCar.at(10 + 0.5 * f, 0), kCar.at(30, 5)});
  EXPECT_EQ(t.finish().frames.size(), 4u);
  t.reset("next");
  EXPECT_EQ(t.frames(), 0);
  EXPECT_EQ(t.finish().frames.size(), 0u);
  t.step({kCar.at(50, 0)});
  t.step({kCar.at(50.2, 0)});
  const SequenceResult r = t.finish();
  EXPECT_EQ(r.name, "next");
  ASSERT_FALSE(r.frames[1].empty());
  EXPECT_EQ(r.frames[1][0].track_id, 1);
}
