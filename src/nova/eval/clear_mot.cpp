#include "nova/eval/clear_mot.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>

#include "nova/core/error.hpp"
#include "nova/eval/clear_mot_assignment.hpp"

namespace nova {
namespace {

constexpr double kGatedCost = 1e9;  // the reference's max_cost for gated cells

// Per GT trajectory: the tracker id matched at each of its appearances (−1 = missed) and
// whether that appearance was ignored.
struct Trajectory {
  std::vector<int> ids;
  std::vector<char> ignored;
  std::vector<int> frames;  // frame of each appearance; filled only when a match log is asked for
  int gt_track_id = 0;
};

// IDS, FRAG and MT/PT/ML of one trajectory, following the reference loop literally (including
// that the first appearance always counts as tracked-or-not even when ignored). With `events`,
// each IDS / FRAG is also recorded where it is counted.
// The working buffers of ClearMotSequenceState::run.
struct PassScratch {
  std::vector<std::vector<double>> acc;  // per pred slot: its boxes' scores
  std::vector<double> mean;              // per pred slot
  std::vector<int> kept;
  std::vector<double> cost;
  std::vector<char> gt_matched;
  std::vector<int> gt_tracker;
  std::vector<Trajectory> trajectories;  // per GT slot
};

// Counts go to the pass totals: ids, frag, n_mt, n_pt, n_ml, n_ignored_trajectories.
void count_trajectory(const Trajectory& t, ClearMotRun& c, std::vector<TrajectoryEvent>* events = nullptr) {
  const auto& g = t.ids;
  const auto& ign = t.ignored;
  const size_t n = g.size();
  if (std::all_of(ign.begin(), ign.end(), [](char x) { return x != 0; })) {
    ++c.n_ignored_trajectories;
    return;
  }
  if (std::all_of(g.begin(), g.end(), [](int x) { return x == -1; })) {
    ++c.n_ml;
    return;
  }
  auto record = [&](TrajectoryEventKind kind, size_t f, int previous) {
    if (events) events->push_back({kind, t.frames[f], t.gt_track_id, g[f], previous});
  };
  int last_id = g[0];
  long tracked = g[0] >= 0 ? 1 : 0;
  size_t f = 0;
  for (f = 1; f < n; ++f) {
    if (ign[f]) {
      last_id = -1;
      continue;
    }
    if (last_id != g[f] && last_id != -1 && g[f] != -1 && g[f - 1] != -1) {
      ++c.ids;
      record(TrajectoryEventKind::IdSwitch, f, last_id);
    }
    if (f < n - 1 && g[f - 1] != g[f] && last_id != -1 && g[f] != -1 && g[f + 1] != -1) {
      ++c.frag;
      record(TrajectoryEventKind::Fragmentation, f, g[f - 1]);
    }
    if (g[f] != -1) {
      ++tracked;
      last_id = g[f];
    }
  }
  if (n > 1) {
    f = n - 1;  // the reference reuses the loop variable, which ends at the last appearance
    if (g[f - 1] != g[f] && last_id != -1 && g[f] != -1 && !ign[f]) {
      ++c.frag;
      record(TrajectoryEventKind::Fragmentation, f, g[f - 1]);
    }
  }
  long n_ign = 0;
  for (char x : ign) n_ign += x ? 1 : 0;
  const double ratio = static_cast<double>(tracked) / static_cast<double>(static_cast<long>(n) - n_ign);
  if (ratio > 0.8) ++c.n_mt;
  else if (ratio < 0.2) ++c.n_ml;
  else ++c.n_pt;
}

// The outcome of every box of one frame, from the pass's own matching state (the same tests the
// counts above use).
void record_frame(const ClearMotFrame& fr, const std::vector<int>& kept, const std::vector<int>& col,
                  const std::vector<char>& gt_matched,
                  const std::vector<char>& matched_ever, ClearMotFrameMatches& m) {
  const size_t n_g = fr.gt.size(), n_t = kept.size();
  m.gt.assign(n_g, GtOutcome::Missed);
  m.gt_pred.assign(n_g, -1);
  m.pred.assign(fr.preds.size(), PredOutcome::Dropped);
  for (size_t k = 0; k < n_t; ++k) {
    const int idx = kept[k];
    m.pred[idx] = fr.preds[idx].ignorable && !matched_ever[idx] ? PredOutcome::Ignored : PredOutcome::FalsePositive;
  }
  for (size_t i = 0; i < n_g; ++i) {
    const bool ignored = fr.gt[i].ignored;
    if (gt_matched[i]) {
      const int idx = kept[col[i]];
      m.gt_pred[i] = idx;
      m.pred[idx] = ignored ? PredOutcome::MatchedIgnored : PredOutcome::Matched;
    }
    m.gt[i] = ignored ? GtOutcome::Ignored : gt_matched[i] ? GtOutcome::Matched : GtOutcome::Missed;
  }
}

}  // namespace

double python_float_sum(const std::vector<double>& values, ScoreSummation mode) {
  double sum = 0.0;
  if (mode == ScoreSummation::Sequential) {
    for (double x : values) sum += x;
    return sum;
  }
  // Neumaier's improved Kahan–Babuška summation, as CPython 3.12's sum() does it.
  double c = 0.0;
  for (double x : values) {
    const double t = sum + x;
    if (std::fabs(sum) >= std::fabs(x)) c += (sum - t) + x;
    else c += (x - t) + sum;
    sum = t;
  }
  if (c != 0.0 && std::isfinite(c)) sum += c;
  return sum;
}

ClearMotSequenceState::ClearMotSequenceState(ClearMotSequence sequence) : seq_(std::move(sequence)) {
  matched_ever_.resize(seq_.frames.size());
  for (size_t f = 0; f < seq_.frames.size(); ++f) {
    const auto& fr = seq_.frames[f];
    if (fr.iou.size() != fr.gt.size() * fr.preds.size())
      throw Error("clear-mot: sequence " + seq_.name + " frame " + std::to_string(f) +
                  ": IoU matrix size does not match gt × predictions");
    matched_ever_[f].assign(fr.preds.size(), 0);
  }
  make_slots();
}

ClearMotSequenceState::ClearMotSequenceState(ClearMotSequence sequence, std::vector<std::vector<char>> matched_ever)
    : seq_(std::move(sequence)), matched_ever_(std::move(matched_ever)) {
  NOVA_ASSERT(matched_ever_.size() == seq_.frames.size());
  make_slots();
}

void ClearMotSequenceState::make_slots() {
  std::unordered_map<int, int> pred_slot, gt_slot;
  auto slot = [](std::unordered_map<int, int>& m, int id) { return m.emplace(id, static_cast<int>(m.size())).first->second; };
  for (const auto& fr : seq_.frames) {
    slots_.pred.emplace_back();
    for (const auto& p : fr.preds) slots_.pred.back().push_back(slot(pred_slot, p.track_id));
    slots_.gt.emplace_back();
    for (const auto& g : fr.gt) slots_.gt.back().push_back(slot(gt_slot, g.track_id));
  }
  for (const auto& p : seq_.unevaluated) slots_.unevaluated.push_back(slot(pred_slot, p.track_id));
  slots_.n_pred = static_cast<int>(pred_slot.size());
  slots_.n_gt = static_cast<int>(gt_slot.size());
}

void ClearMotSequenceState::run(double threshold, const ClearMotOptions& opt, ClearMotPassTotals& totals,
                                std::vector<double>* tp_scores, std::vector<ClearMotFrameMatches>* frames_log,
                                std::vector<TrajectoryEvent>* events_log) {
  ClearMotRun& out = totals.run;
  const double max_match_cost = 1.0 - opt.iou_threshold;
  const bool log = frames_log != nullptr;
  ClearMotSequence& seq = seq_;
  const Slots& sl = slots_;
  totals.far_frames += seq.far_frames;

  // Buffers reused from call to call (a pass is one call per sequence, ~40 passes per class):
  // their capacity follows the largest sequence, not the number of sequences.
  thread_local PassScratch scratch;
  auto& [acc, mean, kept, cost, gt_matched, gt_tracker, trajectories] = scratch;

  // Track-mean scores, summed in file order like the reference (frames, then rows), and
  // written back into every box so that the next pass averages the averages.
  acc.resize(sl.n_pred);  // per pred slot: its boxes' scores in file order
  for (auto& v : acc) v.clear();
  for (size_t f = 0; f < seq.frames.size(); ++f)
    for (size_t k = 0; k < seq.frames[f].preds.size(); ++k) acc[sl.pred[f][k]].push_back(seq.frames[f].preds[k].score);
  for (size_t k = 0; k < seq.unevaluated.size(); ++k) acc[sl.unevaluated[k]].push_back(seq.unevaluated[k].score);
  mean.assign(sl.n_pred, 0.0);
  for (int i = 0; i < sl.n_pred; ++i) mean[i] = python_float_sum(acc[i], opt.summation) / static_cast<double>(acc[i].size());
  for (size_t f = 0; f < seq.frames.size(); ++f)
    for (size_t k = 0; k < seq.frames[f].preds.size(); ++k) seq.frames[f].preds[k].score = mean[sl.pred[f][k]];
  for (size_t k = 0; k < seq.unevaluated.size(); ++k) seq.unevaluated[k].score = mean[sl.unevaluated[k]];

  trajectories.resize(sl.n_gt);  // per GT slot
  for (auto& t : trajectories) {
    t.ids.clear();
    t.ignored.clear();
    t.frames.clear();
  }
  if (log) frames_log->assign(seq.frames.size(), {});
  for (size_t f = 0; f < seq.frames.size(); ++f) {
    const ClearMotFrame& fr = seq.frames[f];
    auto& matched_ever = matched_ever_[f];
    kept.clear();
    for (size_t k = 0; k < fr.preds.size(); ++k)
      if (!(fr.preds[k].score < threshold)) kept.push_back(static_cast<int>(k));
    const int n_g = static_cast<int>(fr.gt.size());
    const int n_t = static_cast<int>(kept.size());
    out.n_gt += n_g;
    out.n_tr += n_t;

    cost.assign(static_cast<size_t>(n_g) * n_t, kGatedCost);
    for (int i = 0; i < n_g; ++i)
      for (int k = 0; k < n_t; ++k) {
        const double c = 1.0 - fr.iou[static_cast<size_t>(i) * fr.preds.size() + kept[k]];
        if (c <= max_match_cost) cost[static_cast<size_t>(i) * n_t + k] = c;
      }
    const std::vector<int> col = min_cost_assignment(cost, n_g, n_t);

    gt_matched.assign(n_g, 0);
    gt_tracker.assign(n_g, -1);
    long n_matched = 0, n_assoc = 0;
    for (int i = 0; i < n_g; ++i) {
      if (col[i] < 0) continue;
      ++n_assoc;
      const double c = cost[static_cast<size_t>(i) * n_t + col[i]];
      if (c < kGatedCost) {
        const int k = kept[col[i]];
        gt_matched[i] = 1;
        gt_tracker[i] = fr.preds[k].track_id;
        matched_ever[k] = 1;
        out.total_iou += 1.0 - c;
        ++out.tp;
        ++n_matched;
        if (tp_scores) tp_scores->push_back(fr.preds[k].score);
      } else {
        ++out.fn;  // gated assignment: a miss (taken back below when the GT is ignored)
      }
    }

    long n_ignored_pred = 0;
    for (int k = 0; k < n_t; ++k) {
      const int idx = kept[k];
      if (fr.preds[idx].ignorable && !matched_ever[idx]) ++n_ignored_pred;
    }
    if (log) record_frame(fr, kept, col, gt_matched, matched_ever, (*frames_log)[f]);

    long ignored_fn = 0, ignored_tp = 0;
    for (int i = 0; i < n_g; ++i) {
      const ClearMotGt& g = fr.gt[i];
      Trajectory& t = trajectories[sl.gt[f][i]];
      t.ids.push_back(gt_matched[i] ? gt_tracker[i] : -1);
      t.ignored.push_back(g.ignored ? 1 : 0);
      if (log) {
        t.frames.push_back(static_cast<int>(f));
        t.gt_track_id = g.track_id;
      }
      if (!g.ignored) continue;
      if (gt_matched[i]) ++ignored_tp;
      else ++ignored_fn;
    }
    out.itp += ignored_tp;
    out.n_gt -= ignored_fn + ignored_tp;
    out.n_igt += ignored_fn + ignored_tp;
    out.n_itr += n_ignored_pred;
    out.fn += n_g - n_assoc - ignored_fn;
    out.ifn += ignored_fn;
    out.fp += n_t - n_matched - n_ignored_pred;
  }
  out.n_gt_trajectories += sl.n_gt;
  if (events_log) events_log->clear();
  for (const auto& t : trajectories) count_trajectory(t, out, events_log);
  if (events_log)
    std::stable_sort(events_log->begin(), events_log->end(), [](const TrajectoryEvent& a, const TrajectoryEvent& b) {
      return a.frame != b.frame ? a.frame < b.frame : a.kind < b.kind;
    });
}

ClearMotRun finish_clear_mot_pass(const ClearMotPassTotals& totals, double threshold, double recall_level) {
  ClearMotRun out = totals.run;
  out.threshold = threshold;
  out.recall_level = recall_level;
  const long far_frames = totals.far_frames;
  const long n_traj = out.n_gt_trajectories - out.n_ignored_trajectories;
  if (n_traj > 0) {
    out.mt = static_cast<double>(out.n_mt) / static_cast<double>(n_traj);
    out.pt = static_cast<double>(out.n_pt) / static_cast<double>(n_traj);
    out.ml = static_cast<double>(out.n_ml) / static_cast<double>(n_traj);
  }
  if (out.fp + out.tp == 0 || out.tp + out.fn == 0) {
    out.recall = out.precision = 0;
  } else {
    out.recall = static_cast<double>(out.tp) / static_cast<double>(out.tp + out.fn);
    out.precision = static_cast<double>(out.tp) / static_cast<double>(out.fp + out.tp);
  }
  out.f1 = out.recall + out.precision == 0 ? 0.0
                                           : 2.0 * (out.precision * out.recall) / (out.precision + out.recall);
  out.far = far_frames == 0 ? std::numeric_limits<double>::quiet_NaN()
                            : static_cast<double>(out.fp) / static_cast<double>(far_frames);
  if (out.n_gt == 0) {
    out.mota = out.moda = out.smota = -std::numeric_limits<double>::infinity();
  } else {
    const double n_gt = static_cast<double>(out.n_gt);
    out.mota = 1.0 - static_cast<double>(out.fn + out.fp + out.ids) / n_gt;
    out.moda = 1.0 - static_cast<double>(out.fn + out.fp) / n_gt;
    out.smota = std::min(
        1.0, std::max(0.0, 1.0 - (static_cast<double>(out.fn + out.fp + out.ids) - (1.0 - recall_level) * n_gt) /
                                     (recall_level * n_gt)));
  }
  out.motp = out.tp == 0 ? 0.0 : out.total_iou / static_cast<double>(out.tp);
  return out;
}

ClearMotEvaluator::ClearMotEvaluator(std::vector<ClearMotSequence> sequences, ClearMotOptions options) : opt_(options) {
  seqs_.reserve(sequences.size());
  for (auto& s : sequences) seqs_.emplace_back(std::move(s));
}

ClearMotRun ClearMotEvaluator::run(double threshold, double recall_level, ClearMotMatchLog* log) {
  if (log) {
    log->threshold = threshold;
    log->frames.assign(seqs_.size(), {});
    log->events.assign(seqs_.size(), {});
  }
  tp_scores_.clear();
  ClearMotPassTotals totals;
  for (size_t s = 0; s < seqs_.size(); ++s)
    seqs_[s].run(threshold, opt_, totals, &tp_scores_, log ? &log->frames[s] : nullptr, log ? &log->events[s] : nullptr);
  return finish_clear_mot_pass(totals, threshold, recall_level);
}

std::pair<std::vector<double>, std::vector<double>> sweep_thresholds(std::vector<double> scores, long num_gt,
                                                                     int num_levels) {
  std::sort(scores.begin(), scores.end(), std::greater<double>());
  std::vector<std::pair<double, long>> runs;
  for (double s : scores) {
    if (!runs.empty() && runs.back().first == s) ++runs.back().second;
    else runs.emplace_back(s, 1);
  }
  return sweep_thresholds_of_runs(runs, num_gt, num_levels);
}

std::pair<std::vector<double>, std::vector<double>> sweep_thresholds_of_runs(
    const std::vector<std::pair<double, long>>& runs, long num_gt, int num_levels) {
  std::vector<double> thresholds, recalls;
  double current = 0;
  size_t n = 0;
  for (const auto& r : runs) n += static_cast<size_t>(r.second);
  const double step = 1.0 / static_cast<double>(num_levels);
  // Walks the scores sorted descending (scores[i] = the value of the run holding rank i).
  size_t i = 0;
  for (const auto& [score, count] : runs)
    for (long c = 0; c < count; ++c, ++i) {
      const double l_recall = static_cast<double>(i + 1) / static_cast<double>(num_gt);
      const double r_recall = i + 1 < n ? static_cast<double>(i + 2) / static_cast<double>(num_gt) : l_recall;
      // Skip a score while the next one lies nearer the current recall level.
      if ((r_recall - current) < (current - l_recall) && i + 1 < n) continue;
      thresholds.push_back(score);
      recalls.push_back(current);
      current += step;
    }
  if (!thresholds.empty()) {  // the first sampled point stands for recall 0: dropped
    thresholds.erase(thresholds.begin());
    recalls.erase(recalls.begin());
  }
  return {thresholds, recalls};
}

ClearMotResult ClearMotEvaluator::evaluate(ClearMotMatchLog* best_log) {
  ClearMotResult res;
  const ClearMotRun first = run();
  const auto [thresholds, levels] = sweep_thresholds(tp_scores_, first.tp + first.fn, opt_.num_levels);
  const double best_threshold = summarise_recall_sweep(
      thresholds, levels, opt_.num_levels, [&](size_t k) { return run(thresholds[k], levels[k]); }, res);
  res.best = run(best_threshold, 1.0, best_log);
  return res;
}

double summarise_recall_sweep(const std::vector<double>& thresholds, const std::vector<double>& levels,
                              int num_levels, const std::function<ClearMotRun(std::size_t k)>& pass,
                              ClearMotResult& res) {
  double best_mota = 0, best_threshold = -10000;
  double sum_smota = 0, sum_mota = 0, sum_motp = 0;
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    const ClearMotRun r = pass(k);
    sum_smota += r.smota;
    sum_mota += r.mota;
    sum_motp += r.motp;
    res.curve.push_back({levels[k], thresholds[k], r.recall, r.smota, r.mota, r.motp, r.precision, r.f1, r.fp, r.fn,
                         r.ids});
    if (r.mota > best_mota) {
      best_threshold = thresholds[k];
      best_mota = r.mota;
    }
  }
  res.num_levels = static_cast<int>(thresholds.size());
  const double denom = static_cast<double>(num_levels);
  res.samota = sum_smota / denom;
  res.amota = sum_mota / denom;
  res.amotp = sum_motp / denom;
  return best_threshold;
}

}  // namespace nova
