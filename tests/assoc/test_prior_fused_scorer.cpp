// PriorFusedScorer (a refiner on top of the kinematic prior): with weight = veto = 0 the tracker
// is the prior's tracker bit for bit; the refiner is asked only about cells the prior accepts;
// hand-computed fused values; the floor keeps accepted cells accepted (float rounding included);
// the veto rejects (and with suppress_vetoed starts no track); veto_margin spares the cells the
// prior is sure of; a strong "No" re-ranks the prior's two candidates; rescue accepts a rejected
// cell on a clear "Yes", below every accepted one; bad settings are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nova/assoc/kinematic_scorer.hpp"
#include "nova/assoc/pair_log.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/core/error.hpp"
#include "nova/track/tracker.hpp"
#include "kinematic_fixture.hpp"

using namespace nova;

namespace {

using nova::testing::det;
using nova::testing::frame;
using nova::testing::kitti_like;

// The kinematic fixture's AB3DMOT settings, reporting lost tracks.
TrackerConfig ab3dmot_tracker() {
  TrackerConfig c = nova::testing::ab3dmot_tracker();
  c.defaults.emit_lost = true;
  return c;
}

// A refiner whose p_yes is a function of (track id, detection x); records the cells it was asked.
struct TableRefiner : PairScorer {
  std::function<double(int, double)> p = [](int, double) { return 1.0; };
  std::vector<std::pair<int, int>>* asked = nullptr;  // (track id, column)
  std::string name() const override { return "table"; }
  void score(const ScoreRequest& req, PairScores& s) override {
    for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r)
      for (int c = 0; c < static_cast<int>(req.detections.size()); ++c) {
        if (!req.gate->at(r, c)) continue;
        if (asked) asked->push_back({req.tracks[r]->id, c});
        s.set(r, c, static_cast<float>(p(req.tracks[r]->id, req.detections[c].box.x)));
      }
  }
};

// Two cars driving side by side, crossing lanes, one missed frame, a clutter box, a cyclist.
std::vector<Frame> scene() {
  std::vector<Frame> f;
  for (int i = 0; i < 12; ++i) {
    std::vector<Detection> d;
    const double a = 10 + 1.2 * i, b = 12 + 1.0 * i;
    d.push_back(det().at(a, 0.3 * i));
    if (i != 5) d.push_back(det().at(b, 4.0 - 0.3 * i));
    if (i % 4 == 1) d.push_back(det().at(a + 2.5, 1.0 + 0.3 * i).score(0.5));  // clutter near car 1
    d.push_back(det("cyclist").at(30 - 0.8 * i, -5));
    f.push_back(frame(i, std::move(d)));
  }
  return f;
}

std::vector<std::vector<TrackedObject>> run(PairScorer& s, const std::vector<Frame>& frames) {
  Tracker t(ab3dmot_tracker(), s);
  t.begin_sequence("s");
  std::vector<std::vector<TrackedObject>> out;
  for (const Frame& f : frames) out.push_back(t.step(f));
  return out;
}

std::unique_ptr<PriorFusedScorer> fused(std::function<double(int, double)> p, PriorFusion f,
                                        std::vector<std::pair<int, int>>* asked = nullptr) {
  auto refiner = std::make_unique<TableRefiner>();
  refiner->p = std::move(p);
  refiner->asked = asked;
  return std::make_unique<PriorFusedScorer>(std::make_unique<KinematicScorer>(kitti_like()), std::move(refiner), f);
}

// A prior with a fixed p for each column of its one row (the kinematic scorer's thresholds).
struct FixedRowPrior : KinematicScorer {
  std::vector<float> p;
  FixedRowPrior(std::vector<float> row) : KinematicScorer(kitti_like()), p(std::move(row)) {}
  void score(const ScoreRequest&, PairScores& s) override {
    for (int c = 0; c < static_cast<int>(p.size()); ++c) s.set(0, c, p[c]);
  }
};

struct RowResult {
  PriorFusionStats stats;
  std::string summary;
};

// One car track (id 1, prediction at the origin) against one detection per prior p, at x = 0, 1,
// 2, …; the refiner answers q(track id, x). Fills `s` and `asked` (the cells the refiner was asked).
RowResult score_car_row(std::vector<float> prior_p, std::function<double(int, double)> q, PriorFusion f,
                        std::vector<std::pair<int, int>>& asked, PairScores& s, PairLog* log = nullptr) {
  const int n = static_cast<int>(prior_p.size());
  auto refiner = std::make_unique<TableRefiner>();
  refiner->p = std::move(q);
  refiner->asked = &asked;
  PriorFusedScorer fused(std::make_unique<FixedRowPrior>(std::move(prior_p)), std::move(refiner), f);
  if (log) fused.set_observer(log->observer());
  Track t;
  t.id = 1;
  t.label = "car";
  const Track* rows[] = {&t};
  std::vector<Detection> d;
  for (int c = 0; c < n; ++c) d.push_back(det().at(c, 0));
  GateMask g{1, n, std::vector<std::uint8_t>(static_cast<std::size_t>(n), 1)};
  s.reset(1, n);
  fused.score(ScoreRequest{0, rows, std::span<const Detection>(d), &g}, s);
  return {fused.stats(), fused.run_summary()};
}

}  // namespace

TEST(PriorFusedScorer, ZeroWeightAndVetoIsThePriorBitForBit) {
  KinematicScorer prior(kitti_like());
  const auto expected = run(prior, scene());
  // Whatever the refiner says (here: an arbitrary, id- and position-dependent p), it changes nothing.
  auto f = fused([](int id, double x) { return std::fmod(0.37 * id + 0.11 * x, 1.0); }, PriorFusion{0, 0});
  const auto got = run(*f, scene());
  ASSERT_EQ(got.size(), expected.size());
  long boxes = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].size(), expected[i].size()) << "frame " << i;
    for (std::size_t k = 0; k < got[i].size(); ++k) {
      EXPECT_EQ(got[i][k].track_id, expected[i][k].track_id);
      EXPECT_EQ(got[i][k].det.box.x, expected[i][k].det.box.x);
      EXPECT_EQ(got[i][k].det.box.y, expected[i][k].det.box.y);
      EXPECT_EQ(got[i][k].det.score, expected[i][k].det.score);
      ++boxes;
    }
  }
  EXPECT_GT(boxes, 30);
  EXPECT_GT(f->stats().refined, 20);
  EXPECT_EQ(f->stats().vetoed, 0);
  EXPECT_EQ(f->name(), "table+kinematic");
  EXPECT_EQ(f->run_summary(), "table scored " + std::to_string(f->stats().refined) +
                                  " pairs the kinematic scorer accepted and vetoed 0 (0.0 %)");
}

TEST(PriorFusedScorer, StatesTheRefinersPYesAsConfidenceForHitCredit) {
  // The refiner says 0.25 for every cell; with the veto off nothing changes the association,
  // but each match of a track credits 0.25 of a hit under hit_credit: p_yes.
  auto f = fused([](int, double) { return 0.25; }, PriorFusion{0, 0});
  TrackerConfig c = ab3dmot_tracker();
  c.defaults.hit_credit = HitCredit::PYes;
  Tracker t(c, *f);
  t.begin_sequence("s");
  for (int i = 0; i < 4; ++i) t.step(frame(i, {det().at(10 + 1.0 * i, 0)}));
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].hits, 4);
  EXPECT_DOUBLE_EQ(t.tracks()[0].credited_hits, 1 + 3 * 0.25);
  // The same run with hit_credit: one counts every match fully.
  auto g = fused([](int, double) { return 0.25; }, PriorFusion{0, 0});
  Tracker u(ab3dmot_tracker(), *g);
  u.begin_sequence("s");
  for (int i = 0; i < 4; ++i) u.step(frame(i, {det().at(10 + 1.0 * i, 0)}));
  EXPECT_DOUBLE_EQ(u.tracks()[0].credited_hits, 4.0);
}

TEST(PriorFusedScorer, RefinerIsAskedOnlyAboutCellsThePriorAccepts) {
  KinematicScorer k(kitti_like());
  std::vector<std::pair<int, int>> asked;
  auto f = fused([](int, double) { return 0.9; }, PriorFusion{0.5, 0.1}, &asked);
  Tracker t(ab3dmot_tracker(), *f);
  t.begin_sequence("s");
  t.step(frame(0, {det().at(10, 0), det().at(30, 0)}));
  // Frame 1: car 1 (x 10) moves to 11 — GIoU high; the far box (x 45) is gated in by class but
  // GIoU ≈ −1 (p ≈ 0), below the prior's 0.4: never shown to the refiner.
  asked.clear();
  t.step(frame(1, {det().at(11, 0), det().at(45, 0)}));
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0], (std::pair<int, int>{1, 0}));
  EXPECT_EQ(f->stats().refined, 1);
}

TEST(PriorFusedScorer, FusedValueIsTheShrunkMarginAndStaysAccepted) {
  auto check = [](const std::string& label, double prior_p, double q, double weight, double expected) {
    // A prior that returns a fixed p for its one cell; the kinematic scorer's thresholds.
    struct FixedPrior : KinematicScorer {
      double p = 0;
      using KinematicScorer::KinematicScorer;
      void score(const ScoreRequest&, PairScores& s) override { s.set(0, 0, static_cast<float>(p)); }
    };
    auto prior = std::make_unique<FixedPrior>(kitti_like());
    prior->p = prior_p;
    const double thr = *prior->yes_threshold(label);
    auto refiner = std::make_unique<TableRefiner>();
    refiner->p = [q](int, double) { return q; };
    PriorFusedScorer f(std::move(prior), std::move(refiner), PriorFusion{weight, 0.05});
    Track t;
    t.id = 1;
    t.label = label;
    const Track* rows[] = {&t};
    const Detection d = det(label).at(0, 0);
    GateMask g{1, 1, {1}};
    PairScores s;
    s.reset(1, 1);
    f.score(ScoreRequest{0, rows, std::span<const Detection>(&d, 1), &g}, s);
    ASSERT_TRUE(s.was_evaluated(0, 0));
    EXPECT_NEAR(s.at(0, 0), expected, 1e-6) << label << " p " << prior_p << " q " << q;
    EXPECT_GE(static_cast<double>(s.at(0, 0)), thr);
  };
  // Car: threshold 0.4, room 0.6. p 0.8 → margin 2/3; q 0.5, w 0.5 → 2/3 − 0.25 = 5/12 → 0.65.
  check("car", 0.8, 0.5, 0.5, 0.65);
  check("car", 0.8, 1.0, 3.0, 0.8);   // a full "Yes" keeps the prior's value
  check("car", 0.8, 0.2, 3.0, 0.4);   // floored at the threshold, not dropped
  // Cyclist: 2 m distance gate → threshold 0.96 (not exact in float), room 0.04. 1 m away:
  // p 0.98 → margin 0.5; q 0.6, w 0.5 → 0.3 → 0.972. Floored: stays >= 0.96 as a double.
  check("cyclist", 0.98, 0.6, 0.5, 0.972);
  check("cyclist", 0.98, 0.06, 5.0, 0.96);
}

TEST(PriorFusedScorer, VetoRejectsAndAStrongNoReRanks) {
  // Car 1 at x 10 moving +1 m/frame; at frame 2 two boxes: A at 12 (the prior's pick, on the
  // prediction) and B at 12.6 (also accepted). The refiner believes B.
  auto frames = [] {
    return std::vector<Frame>{frame(0, {det().at(10, 0)}), frame(1, {det().at(11, 0)}),
                              frame(2, {det().at(12, 0), det().at(12.6, 0.3)})};
  };
  auto matched_x = [](PairScorer& s, const std::vector<Frame>& fr) {
    const auto out = run(s, fr);
    for (const auto& o : out.back())
      if (o.track_id == 1) return o.det.box.x;
    return -1.0;
  };
  auto believes_b = [](int, double x) { return x > 12.3 ? 0.95 : 0.3; };
  KinematicScorer prior(kitti_like());
  const double prior_x = matched_x(prior, frames());
  EXPECT_LT(prior_x, 12.3);  // the reported (Kalman) box follows A
  auto weak = fused(believes_b, PriorFusion{0.0, 0.05});
  EXPECT_EQ(matched_x(*weak, frames()), prior_x);  // no weight: the prior's ranking
  auto strong = fused(believes_b, PriorFusion{1.0, 0.05});
  EXPECT_GT(matched_x(*strong, frames()), 12.0);   // A's margin is shrunk below B's: track 1 takes B
  EXPECT_GT(matched_x(*strong, frames()), prior_x);
  // Veto: the refiner says a clear No to A and B; track 1 is lost, two new tracks are born.
  auto veto = fused([](int id, double x) { return id == 1 && x > 11.5 ? 0.01 : 1.0; }, PriorFusion{0.0, 0.05});
  PairLog log;
  log.begin_sequence("s");
  veto->set_observer(log.observer());
  const auto out = run(*veto, frames());
  // One row per asked cell: frame 1 (det 0, kept), frame 2 (A and B, both vetoed at p_yes 0.01).
  std::vector<std::string> rows;
  for (std::size_t at = 0, nl; (nl = log.rows().find('\n', at)) != std::string::npos; at = nl + 1)
    rows.push_back(log.rows().substr(at, nl - at));
  ASSERT_EQ(rows.size(), 3u) << log.rows();
  EXPECT_EQ(rows[0].rfind("s,1,1,0,car,", 0), 0u) << rows[0];
  EXPECT_NE(rows[0].find(",1.000000,0,"), std::string::npos) << rows[0];  // p_refiner 1, not vetoed
  EXPECT_EQ(rows[1].rfind("s,2,1,0,car,", 0), 0u) << rows[1];
  EXPECT_NE(rows[1].find(",0.010000,1,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",0.010000,1,"), std::string::npos) << rows[2];
  EXPECT_NE(rows[2].find(",12.600,0.300"), std::string::npos) << rows[2];  // B's centre
  EXPECT_EQ(std::string(PairLog::header()).substr(0, 24), "sequence,frame,track_id,");
  EXPECT_EQ(veto->stats().vetoed, 2);
  EXPECT_EQ(veto->stats().refined, 3);  // frame 1: the one cell; frame 2: A and B
  EXPECT_EQ(veto->run_summary(), "table scored 3 pairs the kinematic scorer accepted and vetoed 2 (66.7 %)");
  int born = 0;
  for (const auto& o : out.back()) born += o.track_id > 1;
  EXPECT_EQ(born, 2);
  // suppress_vetoed: the same vetoes, but neither vetoed box starts a track; track 1 is lost
  // (reported as its prediction) and the object keeps its id.
  PriorFusion suppress{0.0, 0.05};
  suppress.suppress_vetoed = true;
  auto quiet = fused([](int id, double x) { return id == 1 && x > 11.5 ? 0.01 : 1.0; }, suppress);
  const auto held = run(*quiet, frames());
  EXPECT_EQ(quiet->stats().vetoed, 2);
  ASSERT_EQ(held.back().size(), 1u);
  EXPECT_EQ(held.back()[0].track_id, 1);
}

TEST(PriorFusedScorer, VetoMarginSparesCellsThePriorIsSureOf) {
  // One car track, two candidates the prior accepts: p 0.45 (margin (0.45 − 0.4) / 0.6 = 0.083,
  // boxes that barely overlap) and p 0.9 (margin 0.833). The refiner says "No" (0.1) to both.
  auto score = [](PriorFusion f, std::vector<std::pair<int, int>>& asked, PairScores& s) {
    return score_car_row({0.45f, 0.9f}, [](int, double) { return 0.1; }, f, asked, s).stats;
  };
  std::vector<std::pair<int, int>> asked;
  PairScores s;
  // Veto only (weight 0), veto_margin 0.17: the sure cell is not even asked about and keeps its p.
  PriorFusionStats st = score(PriorFusion{0.0, 0.5, 0.17}, asked, s);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{1, 0}}));
  EXPECT_EQ(st.refined, 1);
  EXPECT_EQ(st.vetoed, 1);
  EXPECT_FALSE(s.was_evaluated(0, 0));  // vetoed
  EXPECT_FLOAT_EQ(s.at(0, 1), 0.9f);
  // With weight 0.5 both are asked; only the unsure one is vetoed, the sure one is re-ranked:
  // 0.4 + max(0, 0.8333 − 0.5 · 0.9) · 0.6 = 0.63.
  asked.clear();
  st = score(PriorFusion{0.5, 0.5, 0.17}, asked, s);
  EXPECT_EQ(asked.size(), 2u);
  EXPECT_EQ(st.vetoed, 1);
  EXPECT_FALSE(s.was_evaluated(0, 0));
  EXPECT_NEAR(s.at(0, 1), 0.63, 1e-6);
  // veto_margin 1 (the default): the veto applies to both.
  asked.clear();
  st = score(PriorFusion{0.0, 0.5}, asked, s);
  EXPECT_EQ(st.vetoed, 2);
  EXPECT_FALSE(s.was_evaluated(0, 1));
}

TEST(PriorFusedScorer, RescueAcceptsARejectedCellOnlyOnAClearYesAndBelowEveryAcceptedOne) {
  // One car track, three gated cells: p 0.9 (accepted), p 0.3 and p 0.1 (both below the car
  // threshold 0.4). The refiner says 0.95 to the first rejected one and 0.6 to the second.
  auto score = [](PriorFusion f, std::vector<std::pair<int, int>>& asked, PairScores& s) {
    const RowResult r = score_car_row(
        {0.9f, 0.3f, 0.1f}, [](int, double x) { return x < 0.5 ? 1.0 : x < 1.5 ? 0.95 : 0.6; }, f, asked, s);
    return std::make_pair(r.stats, r.summary);
  };
  std::vector<std::pair<int, int>> asked;
  PairScores s;
  // Off (the default): rejected cells are not asked about and keep the prior's p.
  auto [off, off_line] = score(PriorFusion{0.0, 0.05}, asked, s);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{1, 0}}));
  EXPECT_FLOAT_EQ(s.at(0, 1), 0.3f);
  EXPECT_EQ(off.rescue_asked, 0);
  // rescue 0.9: both rejected cells are asked; the 0.95 one becomes the threshold exactly (the
  // lowest accepted score, below the accepted 0.9), the 0.6 one keeps its rejected p.
  asked.clear();
  PriorFusion on{0.0, 0.05};
  on.rescue = 0.9;
  auto [st, line] = score(on, asked, s);
  EXPECT_EQ(asked.size(), 3u);
  EXPECT_EQ(st.refined, 1);
  EXPECT_EQ(st.rescue_asked, 2);
  EXPECT_EQ(st.rescued, 1);
  EXPECT_FLOAT_EQ(s.at(0, 0), 0.9f);
  EXPECT_FLOAT_EQ(s.at(0, 1), 0.4f);
  EXPECT_GE(static_cast<double>(s.at(0, 1)), 0.4);
  EXPECT_FLOAT_EQ(s.at(0, 2), 0.1f);
  EXPECT_FLOAT_EQ(s.confidence_at(0, 1), 0.95f);
  EXPECT_EQ(line, "table scored 1 pairs the kinematic scorer accepted and vetoed 0 (0.0 %), and rescued 1 of 2 it rejected");
  // The pair log has a row per question, the rescue questions marked as such, with their outcome.
  PairLog log;
  log.begin_sequence("s");
  asked.clear();
  score_car_row({0.9f, 0.3f, 0.1f}, [](int, double x) { return x < 0.5 ? 1.0 : x < 1.5 ? 0.95 : 0.6; }, on, asked, s, &log);
  EXPECT_EQ(log.rows(),
            "s,0,1,0,car,0.900000,1.000000,0,0.000,0.000,0.000,0.000,veto,0\n"
            "s,0,1,1,car,0.300000,0.950000,0,0.000,0.000,1.000,0.000,rescue,1\n"
            "s,0,1,2,car,0.100000,0.600000,0,0.000,0.000,2.000,0.000,rescue,0\n");
  EXPECT_NE(std::string(PairLog::header()).find(",det_y,question,rescued\n"), std::string::npos);
  // rescue_distance 1.5 m: the track's prediction is at the origin, so the cell 2 m away is not
  // even asked about; the one 1 m away still is.
  asked.clear();
  on.rescue_distance = 1.5;
  auto [near, near_line] = score(on, asked, s);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{1, 0}, {1, 1}}));
  EXPECT_EQ(near.rescue_asked, 1);
  EXPECT_EQ(near.rescued, 1);
}

TEST(PriorFusedScorer, RescueRecoversATrackThePriorWouldLose) {
  // A car at x 10 moving +1 m/frame; at frame 2 its box jumps 3 m sideways (GIoU far below the
  // threshold). The prior starts a new track; a refiner sure it is the same car keeps track 1.
  const std::vector<Frame> frames = {frame(0, {det().at(10, 0)}), frame(1, {det().at(11, 0)}),
                                     frame(2, {det().at(12, 3.0)})};
  KinematicScorer prior(kitti_like());
  const auto base = run(prior, frames);
  ASSERT_EQ(base.back().size(), 2u);  // the lost track 1 and a new one
  PriorFusion on{0.0, 0.05};
  on.rescue = 0.9;
  auto f = fused([](int, double) { return 0.99; }, on);
  const auto got = run(*f, frames);
  ASSERT_EQ(got.back().size(), 1u);
  EXPECT_EQ(got.back()[0].track_id, 1);
  EXPECT_EQ(f->stats().rescued, 1);
}

TEST(PriorFusedScorer, BadSettingsAreErrors) {
  auto make = [](PriorFusion f) {
    return PriorFusedScorer(std::make_unique<KinematicScorer>(kitti_like()), std::make_unique<TableRefiner>(), f);
  };
  EXPECT_THROW(make(PriorFusion{-0.1, 0}), Error);
  EXPECT_THROW(make(PriorFusion{NAN, 0}), Error);
  EXPECT_THROW(make(PriorFusion{0, 1.5}), Error);
  EXPECT_THROW(make(PriorFusion{0, 0.1, -0.1}), Error);
  EXPECT_THROW(make(PriorFusion{0, 0.1, NAN}), Error);
  PriorFusion bad_rescue;
  bad_rescue.rescue = 1.5;
  EXPECT_THROW(make(bad_rescue), Error);
  bad_rescue.rescue = NAN;
  EXPECT_THROW(make(bad_rescue), Error);
  PriorFusion bad_distance;
  bad_distance.rescue_distance = -1;
  EXPECT_THROW(make(bad_distance), Error);
  EXPECT_THROW(PriorFusedScorer(nullptr, std::make_unique<TableRefiner>(), PriorFusion{}), Error);
}

TEST(PriorFusedScorer, AClassVetoOrWeightReplacesTheOneValueForThatClassOnly) {
  // One car track, one accepted candidate (p 0.45); the refiner says 0.1. veto 0.5 vetoes it; a car
  // veto of 0.05 spares it; a pedestrian veto of 0.05 changes nothing for the car.
  auto vetoed = [](PriorFusion f) {
    std::vector<std::pair<int, int>> asked;
    PairScores s;
    return score_car_row({0.45f}, [](int, double) { return 0.1; }, f, asked, s).stats.vetoed;
  };
  PriorFusion f{0.0, 0.5};
  EXPECT_EQ(vetoed(f), 1);
  f.class_veto["pedestrian"] = 0.05;
  EXPECT_EQ(vetoed(f), 1);
  f.class_veto["car"] = 0.05;
  EXPECT_EQ(vetoed(f), 0);
  PriorFusion only_car{0.0, 0.0};
  only_car.class_veto["car"] = 0.2;
  EXPECT_EQ(vetoed(only_car), 1);
  EXPECT_EQ(only_car.veto_for("car"), 0.2);
  EXPECT_EQ(only_car.veto_for("cyclist"), 0.0);
  // A class weight re-ranks that class's cells only: 0.4 + max(0, 0.8333 − 0.5 · 0.9) · 0.6 = 0.63.
  auto p_of_sure_cell = [](PriorFusion f) {
    std::vector<std::pair<int, int>> asked;
    PairScores s;
    score_car_row({0.9f}, [](int, double) { return 0.1; }, f, asked, s);
    return s.at(0, 0);
  };
  PriorFusion reranked{0.0, 0.0};
  reranked.class_weight["pedestrian"] = 0.5;
  EXPECT_FLOAT_EQ(p_of_sure_cell(reranked), 0.9f);
  reranked.class_weight["car"] = 0.5;
  EXPECT_NEAR(p_of_sure_cell(reranked), 0.63, 1e-6);
  EXPECT_EQ(reranked.weight_for("cyclist"), 0.0);
  PriorFusion bad_weight;
  bad_weight.class_weight["car"] = -1;
  EXPECT_THROW(PriorFusedScorer(std::make_unique<KinematicScorer>(kitti_like()), std::make_unique<TableRefiner>(), bad_weight),
               Error);
  PriorFusion bad;
  bad.class_veto["car"] = 1.5;
  EXPECT_THROW(PriorFusedScorer(std::make_unique<KinematicScorer>(kitti_like()), std::make_unique<TableRefiner>(), bad),
               Error);
}
