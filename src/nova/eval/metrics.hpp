#pragma once
// Result types of the AB3DMOT-style CLEAR-MOT protocol (KITTI and V2X-Seq-SPD, docs/design.md §1.6,
// Appendix A). Ratios are fractions in [0, 1] (MOTA/AMOTA may be negative); counts are integers
// stored as long.
#include <string>
#include <vector>

namespace nova {

// Everything one pass of the matcher measures at one score threshold.
struct ClearMotRun {
  double threshold = -10000;  // track-mean score threshold (tracks below it are dropped)
  double recall_level = 1.0;  // the sweep's recall level r this threshold stands for
  long tp = 0;                // true positives, ignored ones included (as the reference counts them)
  long itp = 0;               // true positives on ignored ground truth
  long fp = 0, fn = 0;        // false positives / negatives, ignored ones excluded
  long ifn = 0;               // misses of ignored ground truth
  long ids = 0, frag = 0;     // identity switches, fragmentations
  long n_gt = 0;              // ground-truth boxes that are not ignored
  long n_igt = 0;             // ignored ground-truth boxes
  long n_tr = 0;              // predictions taking part (track mean ≥ threshold)
  long n_itr = 0;             // predictions ignored (DontCare / small / neighbouring class)
  long n_gt_trajectories = 0, n_ignored_trajectories = 0;
  long n_mt = 0, n_pt = 0, n_ml = 0;  // trajectory counts
  double mt = 0, pt = 0, ml = 0;      // fractions of the non-ignored trajectories
  double total_iou = 0;               // Σ IoU over true positives
  double mota = 0, moda = 0, smota = 0, motp = 0;
  double recall = 0, precision = 0, f1 = 0, far = 0;
};

// One point of the recall sweep, for curves.
struct ClearMotCurvePoint {
  double recall_level = 0;  // r = k/40 (as the reference accumulates it)
  double threshold = 0;
  double recall = 0;        // measured recall at that threshold
  double smota = 0, mota = 0, motp = 0, precision = 0, f1 = 0;
  long fp = 0, fn = 0, ids = 0;
};

// The full protocol result for one class.
struct ClearMotResult {
  double samota = 0, amota = 0, amotp = 0;  // Σ over sampled levels / 40
  int num_levels = 0;                       // thresholds actually sampled (≤ 40 normally)
  ClearMotRun best;                         // metrics at the best-MOTA threshold
  std::vector<ClearMotCurvePoint> curve;    // one point per sampled threshold, in sweep order
};

}  // namespace nova
