#pragma once
// The AB3DMOT-style CLEAR-MOT protocol core (docs/design.md §1.6, Appendix A), independent of how
// boxes are stored: the caller supplies per frame the ground truth, the predictions, their
// pairwise 3D IoU and the protocol's ignore decisions. The KITTI protocol fills it from
// camera-frame files with the image-based ignore rules; the V2X-Seq-SPD protocol from LiDAR
// boxes with none.
//
// What the evaluator reproduces, quirks included:
//   * every prediction's score is replaced by its track's mean score (per sequence and track id),
//     recomputed in place at every pass like the reference does;
//   * per frame, minimum-cost assignment on 1 − IoU with gated cells (IoU < threshold) at 1e9;
//     a gated assignment is a miss;
//   * ignored GT take part in matching (a match is neither TP nor FP, a miss is not an FN);
//     an *unmatched* prediction is ignored when it is `ignorable` and has never been matched in
//     this or any earlier pass (the reference never resets its matched flag);
//   * thresholds from the unfiltered pass's TP scores, the recall sweep, sMOTA/MOTA/MOTP per
//     level, sums divided by 40, and the single-threshold metrics at the best-MOTA threshold;
//   * IDS / FRAG / MT / ML from each GT trajectory's per-appearance list, as the reference.
#include <functional>
#include <string>
#include <vector>

#include "nova/eval/clear_mot_match_log.hpp"
#include "nova/eval/metrics.hpp"

namespace nova {

struct ClearMotGt {
  int track_id = 0;
  bool ignored = false;  // truncated / occluded / neighbouring class: never an FN, never a TP
  long source = -1;      // where the protocol took the box from (for viewers; the evaluator ignores it)
};

struct ClearMotPred {
  int track_id = 0;
  double score = 0;        // the box's own score (the evaluator averages it per track)
  bool ignorable = false;  // ignored when unmatched: neighbouring class, ≤ min height, in DontCare
  long source = -1;        // where the protocol took the box from (for viewers; the evaluator ignores it)
};

struct ClearMotFrame {
  std::vector<ClearMotGt> gt;
  std::vector<ClearMotPred> preds;
  std::vector<double> iou;  // row-major [gt.size() × preds.size()], 3D IoU in [0, 1]
};

struct ClearMotSequence {
  std::string name;
  std::vector<ClearMotFrame> frames;  // the evaluated frames, in order
  // Predictions of frames past the evaluated range: they only count in their track's mean score.
  std::vector<ClearMotPred> unevaluated;
  long far_frames = 0;  // frames counted in the false-alarm rate (reference: seqmap end − start + 1)
};

// How a track's scores are added up for its mean. The reference uses Python's sum(), which adds
// left to right up to Python 3.11 and with Neumaier compensation from Python 3.12 on. The mean is
// recomputed from the previous pass's means at every pass, so the last bits decide whether the
// track whose mean *is* a sampled threshold survives its own pass.
enum class ScoreSummation { Sequential, Compensated };

struct ClearMotOptions {
  double iou_threshold = 0.25;  // a pair matches when 1 − IoU ≤ 1 − threshold
  int num_levels = 40;          // recall levels (the reference's num_sample_pts − 1)
  ScoreSummation summation = ScoreSummation::Sequential;
};

// Python's sum() of floats in the given mode (Compensated = CPython ≥ 3.12's algorithm).
double python_float_sum(const std::vector<double>& values, ScoreSummation mode);

// What one pass has summed over the sequences so far (counts, Σ IoU in sequence order), before
// finish_clear_mot_pass turns it into rates.
struct ClearMotPassTotals {
  ClearMotRun run;      // counts only; threshold, recall level and ratios are set by finish
  long far_frames = 0;  // Σ ClearMotSequence::far_frames
};

// One sequence as the evaluator carries it from pass to pass: its boxes (every pass rewrites the
// scores to track means), the matched-ever flags of its predictions, and dense track slots (ids in
// order of first appearance, made once, so that each of the ~40 passes indexes vectors instead of
// hashing track ids). A pass over many sequences is run() on each in order, then
// finish_clear_mot_pass; the passes of one sequence only ever depend on that sequence, which is
// what lets ClearMotStream (clear_mot_stream.hpp) hold one at a time.
class ClearMotSequenceState {
 public:
  // Throws nova::Error when a frame's IoU matrix is not gt × predictions.
  explicit ClearMotSequenceState(ClearMotSequence sequence);

  // This sequence's part of a pass at `threshold`, added to `totals`; the TP scores (track
  // means) appended to `tp_scores`, and with `frames_log` / `events_log` every box's outcome and
  // every IDS / FRAG of the pass (clear_mot_match_log.hpp), when given.
  void run(double threshold, const ClearMotOptions& options, ClearMotPassTotals& totals,
           std::vector<double>* tp_scores = nullptr, std::vector<ClearMotFrameMatches>* frames_log = nullptr,
           std::vector<TrajectoryEvent>* events_log = nullptr);

  const ClearMotSequence& sequence() const { return seq_; }
  const std::vector<std::vector<char>>& matched_ever() const { return matched_ever_; }  // [frame][pred]
  // The state as it stands (restored by ClearMotStream from its spill): boxes with their current
  // scores and the matched-ever flags; the slots are rebuilt from the ids.
  ClearMotSequenceState(ClearMotSequence sequence, std::vector<std::vector<char>> matched_ever);

 private:
  struct Slots {
    std::vector<std::vector<int>> pred, gt;  // [frame][k] → slot
    std::vector<int> unevaluated;            // [k] → pred slot
    int n_pred = 0, n_gt = 0;
  };
  void make_slots();

  ClearMotSequence seq_;
  std::vector<std::vector<char>> matched_ever_;  // [frame][pred]
  Slots slots_;
};

// The pass's rates (recall, precision, MOTA, sMOTA at `recall_level`, MOTP, …) from its totals.
ClearMotRun finish_clear_mot_pass(const ClearMotPassTotals& totals, double threshold, double recall_level);

class ClearMotEvaluator {
 public:
  ClearMotEvaluator(std::vector<ClearMotSequence> sequences, ClearMotOptions options = {});

  // One pass at a score threshold (tracks whose mean score < threshold are dropped). Passes
  // change state the way the reference's do (mean scores recomputed, matched flags kept), so
  // call them in protocol order; `evaluate()` does. With `log`, also records every box's outcome
  // and every IDS / FRAG of the pass (clear_mot_match_log.hpp); the numbers are the same.
  ClearMotRun run(double threshold = -10000, double recall_level = 1.0, ClearMotMatchLog* log = nullptr);

  // The whole protocol: unfiltered pass, thresholds, sweep, best-MOTA pass. `best_log` receives
  // the best-MOTA pass's matching, the one the single-threshold metrics come from.
  ClearMotResult evaluate(ClearMotMatchLog* best_log = nullptr);

  // TP scores of the last pass (track means), in matching order.
  const std::vector<double>& last_tp_scores() const { return tp_scores_; }

 private:
  std::vector<ClearMotSequenceState> seqs_;
  ClearMotOptions opt_;
  std::vector<double> tp_scores_;
};

// The reference's threshold selection: TP scores sorted descending, the score nearest each
// recall step 1/num_levels (recall = rank / num_gt), the first (recall 0) point dropped.
// Returns (thresholds, recall levels).
std::pair<std::vector<double>, std::vector<double>> sweep_thresholds(std::vector<double> tp_scores, long num_gt,
                                                                     int num_levels = 40);
// The same from the TP scores as (score, how many) runs in descending score order, so that a
// streamed evaluation keeps one entry per distinct score rather than one per true positive.
std::pair<std::vector<double>, std::vector<double>> sweep_thresholds_of_runs(
    const std::vector<std::pair<double, long>>& descending_runs, long num_gt, int num_levels = 40);

// The recall sweep of both evaluators (whole-set and streamed): `pass(k)` runs the CLEAR-MOT pass
// at thresholds[k] / levels[k]; fills res.curve, num_levels and the sAMOTA / AMOTA / AMOTP means
// over `num_levels`, and returns the threshold of the best MOTA (-10000 when none beats 0).
double summarise_recall_sweep(const std::vector<double>& thresholds, const std::vector<double>& levels,
                              int num_levels, const std::function<ClearMotRun(std::size_t k)>& pass,
                              ClearMotResult& res);

}  // namespace nova
