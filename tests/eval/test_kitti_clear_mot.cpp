// Hand-worked cases for the AB3DMOT-style CLEAR-MOT core (nova/eval/clear_mot.hpp): every
// expected number below is derived in the comment next to it from the reference's rules.
#include <gtest/gtest.h>

#include <random>

#include "nova/eval/clear_mot.hpp"
#include "nova/eval/clear_mot_assignment.hpp"

namespace nova {
namespace {

// One GT object per frame (track `gt_id`) and at most one prediction: pred_ids[f] = −1 for none.
ClearMotSequence single_track(const std::vector<int>& pred_ids, double iou = 0.9, double score = 1.0, int gt_id = 0) {
  ClearMotSequence s;
  s.name = "0000";
  s.far_frames = static_cast<long>(pred_ids.size());
  for (int id : pred_ids) {
    ClearMotFrame f;
    f.gt.push_back({gt_id, false});
    if (id >= 0) {
      f.preds.push_back({id, score, false});
      f.iou.push_back(iou);
    }
    s.frames.push_back(f);
  }
  return s;
}

TEST(ClearMot, IdSwitchCountsOneIdsAndOneFrag) {
  // g = [10, 10, 11, 11]: at f = 2 the id changes while both frames are tracked → IDS; the
  // reference's FRAG rule (g[f−1] ≠ g[f], next frame tracked) also fires there.
  ClearMotEvaluator ev({single_track({10, 10, 11, 11})});
  const ClearMotResult r = ev.evaluate();
  EXPECT_EQ(r.best.ids, 1);
  EXPECT_EQ(r.best.frag, 1);
  EXPECT_EQ(r.best.tp, 4);
  EXPECT_EQ(r.best.fp, 0);
  EXPECT_EQ(r.best.fn, 0);
  EXPECT_DOUBLE_EQ(r.best.mota, 0.75);  // 1 − 1/4
  EXPECT_DOUBLE_EQ(r.best.mt, 1.0);
  // 4 TP scores, num_gt 4: every rank is sampled (recall steps 1/4 > 1/40), recall levels
  // 0.025, 0.05, 0.075 after dropping the first → 3 levels, each sMOTA clipped to 1.
  EXPECT_EQ(r.num_levels, 3);
  EXPECT_NEAR(r.samota, 3.0 / 40, 1e-12);
  EXPECT_NEAR(r.amota, 3 * 0.75 / 40, 1e-12);
  EXPECT_NEAR(r.amotp, 3 * 0.9 / 40, 1e-12);
}

TEST(ClearMot, FragmentationAfterAGap) {
  // g = [10, 10, −1, 10, 10]: tracked → lost → tracked is one FRAG, no IDS; 4/5 tracked is not
  // > 0.8, so the trajectory is partially tracked.
  ClearMotEvaluator ev({single_track({10, 10, -1, 10, 10})});
  const ClearMotRun r = ev.evaluate().best;
  EXPECT_EQ(r.ids, 0);
  EXPECT_EQ(r.frag, 1);
  EXPECT_EQ(r.fn, 1);
  EXPECT_DOUBLE_EQ(r.mota, 0.8);
  EXPECT_EQ(r.n_mt, 0);
  EXPECT_EQ(r.n_pt, 1);
  EXPECT_EQ(r.n_ml, 0);
}

TEST(ClearMot, SwitchRightAfterAGapIsNotAnIdSwitch) {
  // g = [10, −1, 11]: the previous appearance was missed, so no IDS; the last-frame FRAG rule fires.
  const ClearMotRun r = ClearMotEvaluator({single_track({10, -1, 11})}).evaluate().best;
  EXPECT_EQ(r.ids, 0);
  EXPECT_EQ(r.frag, 1);
}

TEST(ClearMot, GatedAssignmentIsAMissAndAnFp) {
  // IoU 0.2 < 0.25: the Hungarian pairs them but the gate rejects it → FN and FP.
  const ClearMotRun r = ClearMotEvaluator({single_track({5}, 0.2)}).run();
  EXPECT_EQ(r.tp, 0);
  EXPECT_EQ(r.fn, 1);
  EXPECT_EQ(r.fp, 1);
  EXPECT_DOUBLE_EQ(r.mota, -1.0);
}

TEST(ClearMot, UnreachedRecallLevelsAddZero) {
  // 80 GT frames, predictions in the first 40 only (same score): recall reaches 0.5, so levels
  // 0.025 … 0.5 are sampled (20 levels), each with sMOTA = 0.5 / r clipped to 1; the 20
  // unreached levels add 0 and the sum is divided by 40 → sAMOTA 0.5. MOTA = 1 − 40/80.
  std::vector<int> ids(80, -1);
  for (int f = 0; f < 40; ++f) ids[f] = 3;
  const ClearMotResult r = ClearMotEvaluator({single_track(ids)}).evaluate();
  EXPECT_EQ(r.num_levels, 20);
  EXPECT_NEAR(r.samota, 0.5, 1e-9);
  EXPECT_NEAR(r.amota, 20 * 0.5 / 40, 1e-9);
  EXPECT_DOUBLE_EQ(r.best.mota, 0.5);
  EXPECT_DOUBLE_EQ(r.best.recall, 0.5);
}

TEST(ClearMot, IgnoredGtMatchIsNeitherTpNorFp) {
  ClearMotSequence s = single_track({7, 7});
  s.frames[1].gt[0].ignored = true;
  const ClearMotRun r = ClearMotEvaluator({s}).run();
  EXPECT_EQ(r.tp, 2);   // the reference's TP count includes the ignored one …
  EXPECT_EQ(r.itp, 1);  // … and reports it separately
  EXPECT_EQ(r.fp, 0);
  EXPECT_EQ(r.n_gt, 1);
  EXPECT_DOUBLE_EQ(r.mota, 1.0);
}

TEST(ClearMot, IgnoredGtMissIsNotAnFn) {
  ClearMotSequence s = single_track({7, -1});
  s.frames[1].gt[0].ignored = true;
  const ClearMotRun r = ClearMotEvaluator({s}).run();
  EXPECT_EQ(r.fn, 0);
  EXPECT_EQ(r.ifn, 1);
  EXPECT_EQ(r.n_gt, 1);
}

TEST(ClearMot, MatchedFlagIsNeverReset) {
  // GT 0, GT 1; predictions A (track 1), B (track 2, ignorable when unmatched, e.g. in a DontCare
  // region), D (track 3, low score). IoU: GT0–A 0.9, GT0–B 0.8, GT1–A 0.95, GT1–D 0.98.
  // With D present the optimum is GT0–A + GT1–D (cost 0.12): B is unmatched → ignored.
  // Without D (threshold 0.5) it is GT0–B + GT1–A (0.25): B is matched. The reference never
  // clears that flag, so a later pass with D present counts the unmatched B as an FP.
  ClearMotFrame f;
  f.gt = {{0, false}, {1, false}};
  f.preds = {{1, 0.9, false}, {2, 0.9, true}, {3, 0.1, false}};
  f.iou = {0.9, 0.8, 0.0, 0.95, 0.0, 0.98};
  ClearMotSequence s;
  s.frames = {f};
  s.far_frames = 1;
  ClearMotEvaluator fresh({s});
  const ClearMotRun first = fresh.run();
  EXPECT_EQ(first.fp, 0);
  EXPECT_EQ(first.n_itr, 1);
  ClearMotEvaluator quirk({s});
  const ClearMotRun filtered = quirk.run(0.5);
  EXPECT_EQ(filtered.tp, 2);
  EXPECT_EQ(filtered.fp, 0);
  const ClearMotRun again = quirk.run();
  EXPECT_EQ(again.tp, 2);
  EXPECT_EQ(again.fp, 1);  // B: unmatched, but matched in an earlier pass → not ignored
  EXPECT_EQ(again.n_itr, 0);
}

TEST(ClearMot, TrackMeanScoresDecideTheThreshold) {
  // One track with scores 0.2 and 0.8 (mean 0.5): kept at 0.5, dropped at 0.50001.
  ClearMotSequence s = single_track({4, 4});
  s.frames[0].preds[0].score = 0.2;
  s.frames[1].preds[0].score = 0.8;
  ClearMotEvaluator ev({s});
  EXPECT_EQ(ev.run(0.5).tp, 2);
  EXPECT_EQ(ev.run(0.50001).tp, 0);
  ev.run();
  for (double sc : ev.last_tp_scores()) EXPECT_DOUBLE_EQ(sc, 0.5);
}

TEST(ClearMot, SweepThresholdsFollowsTheReference) {
  // 4 scores, num_gt 4: every score is sampled, the first dropped.
  auto [t, r] = sweep_thresholds({0.1, 0.9, 0.5, 0.7}, 4);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0], 0.7);
  EXPECT_DOUBLE_EQ(t[2], 0.1);
  EXPECT_NEAR(r[0], 0.025, 1e-15);
  // 400 TPs of 400 GT: one threshold per 10 ranks → 40 levels ending at recall 1.
  std::vector<double> many(400);
  for (int i = 0; i < 400; ++i) many[i] = i;
  auto [t2, r2] = sweep_thresholds(many, 400);
  EXPECT_EQ(t2.size(), 40u);
  EXPECT_NEAR(r2.back(), 1.0, 1e-9);
  EXPECT_TRUE(sweep_thresholds({}, 10).first.empty());
}

TEST(ClearMot, DroppingAllPredictionsScoresZero) {
  const ClearMotResult r = ClearMotEvaluator({single_track(std::vector<int>(50, -1))}).evaluate();
  EXPECT_EQ(r.num_levels, 0);
  EXPECT_DOUBLE_EQ(r.samota, 0);
  EXPECT_DOUBLE_EQ(r.amota, 0);
  EXPECT_DOUBLE_EQ(r.best.mota, 0);
  EXPECT_DOUBLE_EQ(r.best.recall, 0);
  EXPECT_EQ(r.best.fn, 50);
}

TEST(ClearMot, PerfectTrackerScoresOne) {
  // 3 GT tracks over 30 frames (90 boxes), predictions identical (IoU 1) with one constant score.
  ClearMotSequence s;
  s.far_frames = 30;
  for (int f = 0; f < 30; ++f) {
    ClearMotFrame fr;
    for (int g = 0; g < 3; ++g) {
      fr.gt.push_back({g, false});
      fr.preds.push_back({100 + g, 2.0, false});
    }
    fr.iou.assign(9, 0.0);
    for (int g = 0; g < 3; ++g) fr.iou[g * 3 + g] = 1.0;
    s.frames.push_back(fr);
  }
  const ClearMotResult r = ClearMotEvaluator({s}).evaluate();
  EXPECT_EQ(r.num_levels, 40);
  EXPECT_NEAR(r.samota, 1.0, 1e-12);
  EXPECT_NEAR(r.amota, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.best.mota, 1.0);
  EXPECT_EQ(r.best.ids, 0);
}

TEST(ClearMot, RelabellingATrackAddsOneIdsPerAffectedTrajectory) {
  // Two GT tracks, two predicted tracks; from frame 10 on the predicted ids are swapped. Each GT
  // trajectory sees one switch → 2 IDS for the swap; relabelling only one track → 1 IDS.
  auto make = [](bool swap_both, bool swap_one) {
    ClearMotSequence s;
    for (int f = 0; f < 20; ++f) {
      ClearMotFrame fr;
      fr.gt = {{0, false}, {1, false}};
      int a = 50, b = 51;
      if (f >= 10 && swap_both) std::swap(a, b);
      if (f >= 10 && swap_one) a = 77;
      fr.preds = {{a, 1.0, false}, {b, 1.0, false}};
      fr.iou = {1.0, 0.0, 0.0, 1.0};
      s.frames.push_back(fr);
    }
    return ClearMotEvaluator({s}).evaluate().best;
  };
  EXPECT_EQ(make(false, false).ids, 0);
  EXPECT_EQ(make(true, false).ids, 2);
  EXPECT_EQ(make(false, true).ids, 1);
}

TEST(ClearMotAssignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 5, cols = 1 + (trial / 5) % 5;
    std::vector<double> c(rows * cols);
    for (auto& x : c) x = u(rng) < 0.3 ? 1e9 : u(rng);
    const auto a = min_cost_assignment(c, rows, cols);
    double got = 0;
    int assigned = 0;
    for (int r = 0; r < rows; ++r)
      if (a[r] >= 0) got += c[r * cols + a[r]], ++assigned;
    EXPECT_EQ(assigned, std::min(rows, cols));
    // Brute force over permutations of the larger side.
    const int n = std::max(rows, cols);
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    double best = 1e300;
    do {
      double s = 0;
      for (int r = 0; r < rows; ++r)
        if (perm[r] < cols) s += c[r * cols + perm[r]];
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(got, best, 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace nova

namespace nova {
namespace {

TEST(ClearMot, PythonSumModes) {
  // Reference values printed by CPython 3.11 (sequential) and 3.12 (Neumaier) for sum().
  EXPECT_EQ(python_float_sum(std::vector<double>(10, 0.1), ScoreSummation::Sequential), 0.9999999999999999);
  EXPECT_EQ(python_float_sum(std::vector<double>(10, 0.1), ScoreSummation::Compensated), 1.0);
  EXPECT_EQ(python_float_sum(std::vector<double>(30, 0.7), ScoreSummation::Sequential), 20.99999999999999);
  EXPECT_EQ(python_float_sum(std::vector<double>(30, 0.7), ScoreSummation::Compensated), 21.0);
  EXPECT_EQ(python_float_sum({1e16, 1.0, -1e16}, ScoreSummation::Compensated), 1.0);
  EXPECT_EQ(python_float_sum({0.1, 0.2, 0.3, -0.6}, ScoreSummation::Sequential), 1.1102230246251565e-16);
  EXPECT_EQ(python_float_sum({0.1, 0.2, 0.3, -0.6}, ScoreSummation::Compensated), 2.7755575615628914e-17);
}

TEST(ClearMot, MeanOfMeansDriftDropsTheThresholdTrack) {
  // A track of 30 boxes scored 0.7: under Python ≤ 3.11 the first pass's mean is
  // 0.6999999999999996, the next pass's mean of that 0.6999999999999994 < threshold, so the
  // track is dropped at its own threshold (the reference's behaviour); with 3.12's compensated
  // sum the mean stays put.
  std::vector<int> ids(30, 5);
  ClearMotOptions seq, comp;
  comp.summation = ScoreSummation::Compensated;
  ClearMotEvaluator a({single_track(ids, 0.9, 0.7)}, seq), b({single_track(ids, 0.9, 0.7)}, comp);
  a.run();
  b.run();
  EXPECT_EQ(a.last_tp_scores().front(), 0.6999999999999996);
  EXPECT_EQ(b.last_tp_scores().front(), 0.7);
  EXPECT_EQ(a.run(0.6999999999999996).tp, 0);
  EXPECT_EQ(b.run(0.7).tp, 30);
}

TEST(ClearMot, TrackMeanOutputScoresDoNotDrift) {
  // The same track written with tracker.output_score: track_mean (0.7 rounded to 45/64,
  // track/track_mean_scores.hpp): the sequential re-averaging gives the value back on every pass,
  // so the track is kept at its own threshold.
  std::vector<int> ids(30, 5);
  ClearMotEvaluator a({single_track(ids, 0.9, 0.703125)});
  a.run();
  EXPECT_EQ(a.last_tp_scores().front(), 0.703125);
  for (int pass = 0; pass < 40; ++pass) ASSERT_EQ(a.run(0.703125).tp, 30) << "pass " << pass;
}

}  // namespace
}  // namespace nova
