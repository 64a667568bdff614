// The tracker loop on hand-made sequences: birth, min_hits, max_age removal, lost-track emission,
// identity through a one-frame miss, class gate, thresholds, the two feasibility rules, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/track/tracker.hpp"
#include "detection_fixture.hpp"

using namespace nova;
using nova::testing::DetectionMaker;
using nova::testing::det;
using nova::testing::frame;

namespace {

// The tracker tests' boxes: 4 × 2 × 1.5 m on the ground plane (z = 0), score 1.
const DetectionMaker kBox = det().at(0, 0, 0).size(4, 2, 1.5).score(1.0);

// p = max(0, 1 − d / 2 m) between the track's predicted box and the detection; optional table
// override by (track id, detection index); optional failure at one frame. Records hook calls.
class TestScorer : public PairScorer {
 public:
  std::string name() const override { return "test"; }
  void score(const ScoreRequest& req, PairScores& s) override {
    if (req.frame == fail_at) throw std::runtime_error("boom");
    if (req.frame == fatal_at) throw FatalError("model: p(Yes) is NaN");
    for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r)
      for (int c = 0; c < static_cast<int>(req.detections.size()); ++c) {
        if (!req.gate->at(r, c)) continue;
        auto it = table.find({req.tracks[r]->id, c});
        const double p = it != table.end() ? it->second
                                           : std::max(0.0, 1.0 - centre_distance_3d(req.tracks[r]->predicted,
                                                                                    req.detections[c].box) / 2.0);
        s.set(r, c, static_cast<float>(p));
      }
  }
  int fail_at = -1, fatal_at = -1;
  std::map<std::pair<int, int>, double> table;
};

// Ids of the live tracks matched in the last step (births excluded: they have age 0).
std::vector<int> matched_ids(const Tracker& t) {
  std::vector<int> v;
  for (const Track& tr : t.tracks())
    if (tr.misses == 0 && tr.age > 0) v.push_back(tr.id);
  return v;
}

TrackerConfig base_config() {
  TrackerConfig c;
  c.defaults.yes_threshold = 0.5;
  c.defaults.min_hits = 1;
  c.defaults.max_age = 1;
  return c;
}

std::vector<int> ids(const std::vector<TrackedObject>& objs) {
  std::vector<int> v;
  for (const auto& o : objs) v.push_back(o.track_id);
  return v;
}

}  // namespace

TEST(Tracker, BirthAndIdentityThroughAOneFrameMiss) {
  TestScorer s;
  Tracker t(base_config(), s);
  t.begin_sequence("seq");
  EXPECT_EQ(ids(t.step(frame(0, {kBox.at(0.0, 0)}))), std::vector<int>{1});
  EXPECT_EQ(ids(t.step(frame(1, {kBox.at(0.3, 0)}))), std::vector<int>{1});
  EXPECT_TRUE(t.step(frame(2, {})).empty());  // missed; lost tracks not emitted by default
  EXPECT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].state, TrackState::Lost);
  EXPECT_EQ(ids(t.step(frame(3, {kBox.at(0.6, 0)}))), std::vector<int>{1});
  EXPECT_EQ(t.run_stats().births, 1);
  EXPECT_EQ(t.tracks()[0].hits, 3);
  EXPECT_EQ(t.tracks()[0].misses, 0);
  EXPECT_EQ(t.tracks()[0].age, 3);
}

TEST(Tracker, MinHitsKeepsTracksTentative) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.min_hits = 3;
  Tracker t(c, s);
  t.begin_sequence("seq");
  EXPECT_TRUE(t.step(frame(0, {kBox.at(0, 0)})).empty());
  EXPECT_EQ(t.tracks()[0].state, TrackState::Tentative);
  EXPECT_TRUE(t.step(frame(1, {kBox.at(0.1, 0)})).empty());
  EXPECT_EQ(ids(t.step(frame(2, {kBox.at(0.2, 0)}))), std::vector<int>{1});
  EXPECT_EQ(t.tracks()[0].state, TrackState::Active);
}

TEST(Tracker, WarmupOutputReportsTentativeTracksDuringTheFirstMinHitsFrames) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.min_hits = 3;
  c.warmup_output = true;  // AB3DMOT: frame_count <= min_hits
  Tracker t(c, s);
  t.begin_sequence("seq");
  EXPECT_EQ(ids(t.step(frame(0, {kBox.at(0, 0)}))), std::vector<int>{1});
  EXPECT_EQ(ids(t.step(frame(1, {kBox.at(0.1, 0), kBox.at(20, 0)}))), (std::vector<int>{1, 2}));
  EXPECT_EQ(ids(t.step(frame(2, {kBox.at(0.2, 0), kBox.at(20.1, 0)}))), (std::vector<int>{1, 2}));
  // Frame 4 (count 4 > min_hits): a newborn track is tentative again.
  EXPECT_EQ(ids(t.step(frame(3, {kBox.at(0.3, 0), kBox.at(20.2, 0), kBox.at(40, 0)}))), (std::vector<int>{1, 2}));
}

TEST(Tracker, RemovedOnceMissesExceedMaxAge) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.max_age = 2;
  Tracker t(c, s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  t.step(frame(1, {}));
  t.step(frame(2, {}));
  EXPECT_EQ(t.tracks().size(), 1u);  // misses 2 = max_age: still alive
  EXPECT_EQ(t.last_frame_stats().removals, 0);
  t.step(frame(3, {}));
  EXPECT_TRUE(t.tracks().empty());  // misses 3 > max_age
  EXPECT_EQ(t.last_frame_stats().removals, 1);
  EXPECT_EQ(ids(t.step(frame(4, {kBox.at(0, 0)}))), std::vector<int>{2});  // a fresh identity
}

TEST(Tracker, LostTracksEmittedWithConfiguredScore) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.max_age = 2;
  c.defaults.emit_lost = true;
  c.defaults.lost_score = 0.0;
  Tracker t(c, s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0).score(0.8)}));
  auto out = t.step(frame(1, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_DOUBLE_EQ(out[0].det.score, 0.0);
  EXPECT_EQ(out[0].det.frame, 1);
  EXPECT_DOUBLE_EQ(out[0].det.box.x, 0.0);
  c.defaults.lost_score.reset();  // "kept"
  Tracker t2(c, s);
  t2.begin_sequence("seq");
  t2.step(frame(0, {kBox.at(0, 0).score(0.8)}));
  out = t2.step(frame(1, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].det.score, 0.8);
}

TEST(Tracker, ClassGateKeepsClassesApart) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.class_gate = true;
  Tracker t(c, s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  EXPECT_EQ(ids(t.step(frame(1, {kBox.label("pedestrian").at(0.1, 0)}))), std::vector<int>{2});
  c.class_gate = false;
  Tracker open(c, s);
  open.begin_sequence("seq");
  open.step(frame(0, {kBox.at(0, 0)}));
  const auto out = open.step(frame(1, {kBox.label("pedestrian").at(0.1, 0)}));
  EXPECT_EQ(ids(out), std::vector<int>{1});
  EXPECT_EQ(out[0].det.label, "pedestrian");  // the detection becomes the track's label
}

TEST(Tracker, DistanceGateAndPerClassThresholds) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.detection_threshold = 0.1;
  c.defaults.birth_threshold = 0.5;
  c.classes["pedestrian"] = c.defaults;
  c.classes["pedestrian"].detection_threshold = 0.06;
  c.classes["pedestrian"].gate = 0.5;  // [m]
  Tracker t(c, s);
  t.begin_sequence("seq");
  // Car 0.08 is below its detection threshold; pedestrian 0.08 passes but is below birth.
  EXPECT_TRUE(t.step(frame(0, {kBox.at(0, 0).score(0.08), kBox.label("pedestrian").at(10, 0).score(0.08)})).empty());
  EXPECT_TRUE(t.tracks().empty());
  t.step(frame(1, {kBox.label("pedestrian").at(10, 0).score(0.9)}));
  // A weak detection (above the detection threshold) may continue a track without starting one.
  EXPECT_EQ(ids(t.step(frame(2, {kBox.label("pedestrian").at(10.2, 0).score(0.07)}))), std::vector<int>{1});
  // 0.8 m away: p = 0.6 passes the yes threshold but the 0.5 m pedestrian gate rejects it.
  EXPECT_EQ(ids(t.step(frame(3, {kBox.label("pedestrian").at(11.0, 0).score(0.9)}))), std::vector<int>{2});
}

TEST(Tracker, YesThresholdBeforeVersusThresholdAfter) {
  // p(A,a)=0.95, p(A,b)=0.45, p(B,a)=0.55, p(B,b)=0; threshold 0.5.
  // NOVA rule: feasible {A-a, B-a} → one match, the cheaper A-a.
  // AB3DMOT rule: Hungarian on all cells picks A-b + B-a (cost 1.0 < 1.05), then A-b is dropped.
  for (auto rule : {FeasibilityRule::YesThresholdBefore, FeasibilityRule::ThresholdAfter}) {
    TestScorer s;
    TrackerConfig c = base_config();
    c.rule = rule;
    Tracker t(c, s);
    t.begin_sequence("seq");
    t.step(frame(0, {kBox.at(0, 0), kBox.at(30, 0)}));  // A = 1, B = 2
    s.table = {{{1, 0}, 0.95}, {{1, 1}, 0.45}, {{2, 0}, 0.55}, {{2, 1}, 0.0}};
    t.step(frame(1, {kBox.at(0, 0), kBox.at(60, 0)}));
    if (rule == FeasibilityRule::YesThresholdBefore) EXPECT_EQ(matched_ids(t), std::vector<int>{1});
    else EXPECT_EQ(matched_ids(t), std::vector<int>{2});
  }
}

TEST(Tracker, DistanceWeightBreaksTiesTowardsTheNearerDetection) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.distance_weight = 0.1;
  Tracker t(c, s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  s.table = {{{1, 0}, 0.9}, {{1, 1}, 0.9}};
  const auto out = t.step(frame(1, {kBox.at(1.0, 0), kBox.at(0.2, 0)}));
  ASSERT_EQ(t.tracks().size(), 2u);
  EXPECT_DOUBLE_EQ(t.tracks()[0].last.box.x, 0.2);
}

TEST(Tracker, HistoryKeepsTheLastLObservationsOldestFirst) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.history_length = 3;
  Tracker t(c, s);
  t.begin_sequence("seq");
  for (int f = 0; f < 5; ++f) t.step(frame(f, {kBox.at(0.1 * f, 0).score(0.5 + f)}));
  const Track& tr = t.tracks().at(0);
  ASSERT_EQ(tr.history.size(), 3u);
  EXPECT_EQ(tr.history[0].frame, 2);
  EXPECT_EQ(tr.history[2].frame, 4);
  EXPECT_DOUBLE_EQ(tr.history[2].score, 4.5);
  EXPECT_EQ(tr.last.frame, 4);
}

TEST(Tracker, AScorerFailureNeverEscapesAFrame) {
  TestScorer s;
  s.fail_at = 1;
  Tracker t(base_config(), s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  std::vector<TrackedObject> out;
  EXPECT_NO_THROW(out = t.step(frame(1, {kBox.at(0.1, 0)})));
  EXPECT_TRUE(t.last_frame_stats().scorer_failed);
  EXPECT_EQ(t.run_stats().scorer_failures, 1);
  EXPECT_NE(t.run_stats().first_scorer_error.find("boom"), std::string::npos);
  EXPECT_EQ(ids(out), std::vector<int>{2});  // unmatched: the detection started a track
  EXPECT_EQ(ids(t.step(frame(2, {kBox.at(0.2, 0)}))), std::vector<int>{2});
}

// A FatalError (a model giving NaN) ends the run: skipping it frame after frame would track
// without the model while appearing to use it.
TEST(Tracker, AFatalScorerErrorEndsTheRun) {
  TestScorer s;
  s.fatal_at = 1;
  Tracker t(base_config(), s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  EXPECT_THROW(t.step(frame(1, {kBox.at(0.1, 0)})), FatalError);
}

TEST(Tracker, BadBoxesAreGatedOutNotFatal) {
  TestScorer s;
  Tracker t(base_config(), s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.at(0, 0)}));
  Detection bad = kBox.at(0.1, 0);
  bad.box.x = std::nan("");
  Detection flat = kBox.at(0.1, 0);
  flat.box.l = 0;
  std::vector<TrackedObject> out;
  EXPECT_NO_THROW(out = t.step(frame(1, {bad, flat})));
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(t.tracks().size(), 1u);  // no births from invalid boxes
}

TEST(Tracker, PerClassLifecycle) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.class_gate = true;
  c.classes["car"] = c.defaults;
  c.classes["car"].min_hits = 2;
  c.classes["car"].max_age = 0;
  c.classes["pedestrian"] = c.defaults;
  c.classes["pedestrian"].max_age = 3;
  Tracker t(c, s);
  t.begin_sequence("seq");
  EXPECT_EQ(ids(t.step(frame(0, {kBox.at(0, 0), kBox.label("pedestrian").at(10, 0)}))), std::vector<int>{2});
  EXPECT_EQ(ids(t.step(frame(1, {kBox.at(0, 0), kBox.label("pedestrian").at(10, 0)}))), (std::vector<int>{1, 2}));
  t.step(frame(2, {}));
  ASSERT_EQ(t.tracks().size(), 1u);  // car removed after one miss, pedestrian kept
  EXPECT_EQ(t.tracks()[0].label, "pedestrian");
}

TEST(Tracker, RunResetsBetweenSequences) {
  TestScorer s;
  Tracker t(base_config(), s);
  Sequence seq;
  seq.name = "a";
  seq.frames = {frame(0, {kBox.at(0, 0)}), frame(1, {kBox.at(0.1, 0), kBox.at(9, 0)})};
  const SequenceResult r1 = t.run(seq);
  const SequenceResult r2 = t.run(seq);
  ASSERT_EQ(r2.frames.size(), 2u);
  EXPECT_EQ(ids(r1.frames[1]), (std::vector<int>{1, 2}));
  EXPECT_EQ(ids(r2.frames[1]), (std::vector<int>{1, 2}));  // ids restart at 1
}

TEST(Tracker, ConstantVelocityMotionGatesOnThePrediction) {
  // 1.5 m/frame with a 1 m gate: from the last box every detection is out of the gate; from the
  // constant-velocity prediction it is inside once the velocity is learned.
  for (auto motion : {MotionModel::None, MotionModel::ConstantVelocity}) {
    TestScorer s;
    TrackerConfig c = base_config();
    c.defaults.gate = 1.0;
    c.motion.model = motion;
    Tracker t(c, s);
    t.begin_sequence("seq");
    // First two frames 0.5 m apart (inside the gate either way) teach the filter a velocity.
    t.step(frame(0, {kBox.at(0.0, 0)}));
    t.step(frame(1, {kBox.at(0.5, 0)}));
    s.table.clear();
    for (int f = 2; f < 6; ++f) {
      s.table[{1, 0}] = 0.9;  // the scorer would say yes; only the gate decides
      t.step(frame(f, {kBox.at(0.5 + 0.5 * (f - 1) + 0.6 * (f - 1), 0)}));
    }
    if (motion == MotionModel::None) EXPECT_GT(t.tracks().back().id, 1);
    else EXPECT_EQ(t.tracks().back().id, 1);
  }
}

TEST(Tracker, ReportedScoreModes) {
  // Detections scoring 1, 3, 8 on one track (min_hits 1), then a miss with lost output.
  auto run = [](ReportedScore mode, double bonus, int cap, std::optional<double> lost) {
    TestScorer s;
    TrackerConfig c = base_config();
    c.defaults.score = mode;
    c.defaults.hit_bonus = bonus;
    c.defaults.hit_cap = cap;
    c.defaults.emit_lost = true;
    c.defaults.lost_score = lost;
    Tracker t(c, s);
    t.begin_sequence("seq");
    std::vector<double> out;
    out.push_back(t.step(frame(0, {kBox.at(0.0, 0).score(1.0)}))[0].det.score);
    out.push_back(t.step(frame(1, {kBox.at(0.1, 0).score(3.0)}))[0].det.score);
    out.push_back(t.step(frame(2, {kBox.at(0.2, 0).score(8.0)}))[0].det.score);
    out.push_back(t.step(frame(3, {}))[0].det.score);
    return out;
  };
  // Detection: the matched detection's score; a lost track keeps it (lost_score kept).
  EXPECT_EQ(run(ReportedScore::Detection, 0, 1, std::nullopt), (std::vector<double>{1, 3, 8, 8}));
  // Mean: 1, (1+3)/2 = 2, (1+3+8)/3 = 4, and 4 while lost.
  EXPECT_EQ(run(ReportedScore::Mean, 0, 1, std::nullopt), (std::vector<double>{1, 2, 4, 4}));
  // + 0.5 per hit up to 2 hits: 1+0.5, 2+1, 4+1, 4+1.
  EXPECT_EQ(run(ReportedScore::Mean, 0.5, 2, std::nullopt), (std::vector<double>{1.5, 3, 5, 5}));
  // A numeric lost_score still wins for lost tracks.
  EXPECT_EQ(run(ReportedScore::Mean, 0.5, 2, -1.0), (std::vector<double>{1.5, 3, 5, -1}));
}

TEST(Tracker, HitCreditByPYesCreditsEachMatchByTheJudgesConfidence) {
  // One track matched twice; the scorer states a confidence of 0.25 then 0.5 for the matches.
  // hit_credit p_yes: credited hits 1 (birth), 1.25, 1.75; bonus 2 per credited hit on score 1.
  // hit_credit one, or no confidence stated: 1, 2, 3 hits.
  class JudgingScorer : public TestScorer {
   public:
    void score(const ScoreRequest& req, PairScores& s) override {
      TestScorer::score(req, s);
      if (!judge) return;
      for (int r = 0; r < s.rows; ++r)
        for (int c = 0; c < s.cols; ++c) s.set_confidence(r, c, req.frame == 1 ? 0.25f : 0.5f);
    }
    bool judge = true;
  };
  auto run = [](HitCredit credit, bool judge) {
    JudgingScorer s;
    s.judge = judge;
    TrackerConfig c = base_config();
    c.defaults.hit_bonus = 2;
    c.defaults.hit_cap = 10;
    c.defaults.hit_credit = credit;
    Tracker t(c, s);
    t.begin_sequence("seq");
    std::vector<double> out;
    for (int f = 0; f < 3; ++f) out.push_back(t.step(frame(f, {kBox.at(0.1 * f, 0).score(1.0)}))[0].det.score);
    EXPECT_EQ(t.tracks().size(), 1u);
    return out;
  };
  EXPECT_EQ(run(HitCredit::PYes, true), (std::vector<double>{3, 3.5, 4.5}));
  EXPECT_EQ(run(HitCredit::One, true), (std::vector<double>{3, 5, 7}));
  EXPECT_EQ(run(HitCredit::PYes, false), (std::vector<double>{3, 5, 7}));
}

TEST(Tracker, ConfirmScoreConfirmsAHighScoringBirthAtOnce) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.min_hits = 3;
  c.defaults.confirm_score = 5.0;
  Tracker t(c, s);
  t.begin_sequence("seq");
  // Track 1 born at score 6 (>= 5): reported at once. Track 2 (x = 10) born at score 2: tentative.
  EXPECT_EQ(ids(t.step(frame(0, {kBox.at(0.0, 0).score(6.0), kBox.at(10.0, 0).score(2.0)}))), std::vector<int>{1});
  // Track 2 matched with score 5: confirmed by that detection at hits 2 < 3.
  EXPECT_EQ(ids(t.step(frame(1, {kBox.at(0.1, 0).score(1.0), kBox.at(10.1, 0).score(5.0)}))), (std::vector<int>{1, 2}));
  // Without confirm_score neither would be reported before their third hit.
  TestScorer s2;
  c.defaults.confirm_score.reset();
  Tracker t2(c, s2);
  t2.begin_sequence("seq");
  EXPECT_TRUE(t2.step(frame(0, {kBox.at(0.0, 0).score(6.0), kBox.at(10.0, 0).score(2.0)})).empty());
  EXPECT_TRUE(t2.step(frame(1, {kBox.at(0.1, 0).score(1.0), kBox.at(10.1, 0).score(5.0)})).empty());
  EXPECT_EQ(ids(t2.step(frame(2, {kBox.at(0.2, 0).score(1.0), kBox.at(10.2, 0).score(1.0)}))),
            (std::vector<int>{1, 2}));
}

TEST(Tracker, ReportStateWritesTheKalmanPosteriorAndTheLostPrediction) {
  // A track moving +1 m/frame: with report: state a lost frame reports the constant-velocity
  // prediction (moved on), not the stale last detection; a matched frame reports the posterior,
  // which lies between the prediction and the detection.
  TestScorer s;
  TrackerConfig c = base_config();
  c.defaults.max_age = 2;
  c.defaults.emit_lost = true;
  c.motion.model = MotionModel::ConstantVelocity;
  c.motion.report = ReportedBox::State;
  Tracker t(c, s);
  t.begin_sequence("seq");
  std::vector<TrackedObject> out;
  for (int f = 0; f < 6; ++f) out = t.step(frame(f, {kBox.at(1.0 * f, 0)}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].det.box.x, 5.0, 0.2);   // posterior ≈ the detection after a steady run
  out = t.step(frame(6, {}));                 // missed
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].det.box.x, 6.0, 0.3);   // predicted on, not the last detection's 5.0
  EXPECT_GT(out[0].det.box.x, 5.5);
  // report: detection — a matched frame writes the detection itself, a lost one still the
  // prediction (the detection is stale); without motion (the release) the last detection.
  c.motion.report = ReportedBox::Detection;
  Tracker t2(c, s);
  t2.begin_sequence("seq");
  for (int f = 0; f < 5; ++f) t2.step(frame(f, {kBox.at(1.0 * f, 0)}));
  out = t2.step(frame(5, {kBox.at(5.0, 0)}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].det.box.x, 5.0);
  out = t2.step(frame(6, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_GT(out[0].det.box.x, 5.5);
  c.motion.model = MotionModel::None;
  Tracker t3(c, s);
  t3.begin_sequence("seq");
  for (int f = 0; f < 6; ++f) t3.step(frame(f, {kBox.at(1.0 * f, 0)}));
  out = t3.step(frame(6, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].det.box.x, 5.0);
}

// Label-robust association: a car whose detector calls it "truck" in one frame keeps one track and
// one class with track_class: vote and a [car, truck] group; the release's rule (last label, class
// gate without groups) splits it into a short wrong-class track.
TEST(Tracker, TrackKeepsOneClassAcrossLabelFlips) {
  const std::vector<std::string> labels = {"car", "car", "truck", "car", "truck", "car"};
  auto run = [&](TrackerConfig c) {
    TestScorer s;
    Tracker t(c, s);
    t.begin_sequence("seq");
    std::vector<std::pair<int, std::string>> out;  // (id, reported class) per frame
    for (int i = 0; i < static_cast<int>(labels.size()); ++i) {
      const auto& objs = t.step(frame(i, {kBox.label(labels[i]).at(0.2 * i, 0)}));
      for (const auto& o : objs) out.emplace_back(o.track_id, o.det.label);
    }
    return out;
  };
  TrackerConfig robust = base_config();
  robust.class_groups = {{"car", "truck"}};
  robust.track_class = TrackClassRule::Vote;
  const auto r = run(robust);
  ASSERT_EQ(r.size(), labels.size());
  for (const auto& [id, label] : r) {
    EXPECT_EQ(id, 1);
    EXPECT_EQ(label, "car");
  }

  // Groups without the vote: one track, but its class follows the flips.
  TrackerConfig groups_only = base_config();
  groups_only.class_groups = {{"car", "truck"}};
  const auto g = run(groups_only);
  ASSERT_EQ(g.size(), labels.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(g[i].first, 1);
    EXPECT_EQ(g[i].second, labels[i]);
  }

  // The release's class gate: the truck frames form a track of their own, reported as truck.
  const auto plain = run(base_config());
  std::set<int> ids_seen;
  int truck_rows = 0;
  for (const auto& [id, label] : plain) {
    ids_seen.insert(id);
    truck_rows += label == "truck";
  }
  EXPECT_EQ(ids_seen.size(), 2u);
  EXPECT_EQ(truck_rows, 2);
}

TEST(Tracker, VoteNeedsStrictlyMoreMatchesToChangeClass) {
  TestScorer s;
  TrackerConfig c = base_config();
  c.class_gate = false;
  c.track_class = TrackClassRule::Vote;
  Tracker t(c, s);
  t.begin_sequence("seq");
  t.step(frame(0, {kBox.label("bus").at(0.0, 0)}));
  t.step(frame(1, {kBox.label("truck").at(0.1, 0)}));  // 1 : 1 — a tie keeps bus
  EXPECT_EQ(t.tracks().at(0).label, "bus");
  t.step(frame(2, {kBox.label("truck").at(0.2, 0)}));  // 1 : 2 — truck
  EXPECT_EQ(t.tracks().at(0).label, "truck");
}

TEST(TrackerConfig, ClassGroupsAndTrackClassParse) {
  const TrackerConfig c = parse_tracker_config(
      YAML::Load("{class_groups: [[car, truck, bus], [bicycle, motorcycle]], track_class: vote}"), "p.yaml");
  ASSERT_EQ(c.class_groups.size(), 2u);
  EXPECT_EQ(c.track_class, TrackClassRule::Vote);
  EXPECT_EQ(c.group_of("truck"), c.group_of("bus"));
  EXPECT_NE(c.group_of("truck"), c.group_of("bicycle"));
  EXPECT_EQ(c.group_of("pedestrian"), "pedestrian");
  EXPECT_TRUE(c.may_match("car", "bus"));
  EXPECT_FALSE(c.may_match("car", "bicycle"));
  EXPECT_FALSE(c.may_match("pedestrian", "car"));
  EXPECT_NE(format_tracker_config(c).find("class_groups: [[car, truck, bus], [bicycle, motorcycle]]"),
            std::string::npos);
  EXPECT_NE(format_tracker_config(c).find("track_class: vote"), std::string::npos);
  auto error_of = [](const char* yaml) {
    try {
      parse_tracker_config(YAML::Load(yaml), "p.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("{class_groups: [[car, truck], [truck]]}"),
            "p.yaml: tracker.class_groups: class 'truck' is in more than one group");
  EXPECT_EQ(error_of("{class_groups: [car, truck]}"),
            "p.yaml: tracker.class_groups: each group must be a non-empty list of classes");
  EXPECT_EQ(error_of("{track_class: majority}"), "p.yaml: tracker.track_class: expected last or vote, got 'majority'");
}
