#pragma once
// HOTA (Higher Order Tracking Accuracy, Luiten et al. 2021) as TrackEval computes it
// (docs/design.md §1.6): for each localisation threshold α = 0.05, 0.10, …, 0.95
//   1. a first pass over a sequence accumulates, per (gt id, pred id), the per-frame
//      "IoU of similarities" sim / (row sum + column sum − sim) → global alignment score
//      A(g,p) = S(g,p) / (n_g + n_p − S(g,p)) (n_* = frames the id appears in);
//   2. per frame one assignment maximising A × similarity; matched pairs with similarity ≥ α are
//      TPs, the other GT are FN and the other predictions FP;
//   3. DetA = TP/(TP+FN+FP), AssA = mean over TPs of TPA/(TPA+FNA+FPA) of the TP's id pair,
//      HOTA_α = sqrt(DetA·AssA), LocA = mean similarity of TPs.
// Sequences are combined as TrackEval does: TP/FN/FP summed, AssA/AssRe/AssPr/LocA averaged
// weighted by each sequence's TP count (per α), then DetA/HOTA recomputed from the sums.
// Reported HOTA, DetA, … are means over the 19 α; HOTA(0)/LocA(0) are the values at α = 0.05.
#include <cstddef>
#include <vector>

namespace nova {

// One frame of one sequence. Ids are local to the sequence (any non-negative ints, need not
// be contiguous); a frame may have no GT or no predictions.
struct HotaFrame {
  std::vector<int> gt_ids;
  std::vector<int> pred_ids;
  std::vector<double> similarity;  // row-major [n_gt × n_pred], each in [0, 1]
};

struct HotaResult {
  // Means over the α thresholds.
  double hota = 0, deta = 0, assa = 0, loca = 0, detre = 0, detpr = 0, assre = 0, asspr = 0;
  double hota0 = 0, loca0 = 0;         // at the lowest threshold α = 0.05
  std::vector<double> hota_per_alpha;  // HOTA_α for α = 0.05 … 0.95 (19 values)
  // Integer counts per α (summed over sequences), for reports and combining.
  std::vector<double> tp_per_alpha, fn_per_alpha, fp_per_alpha;
};

// The localisation thresholds 0.05, 0.10, …, 0.95 (as numpy.arange(0.05, 0.99, 0.05) makes them).
const std::vector<double>& hota_alphas();

// Throws nova::Error when a frame's similarity size is not n_gt × n_pred, a value lies outside
// [0, 1] or is not finite, or an id is negative or repeated within a frame.
HotaResult compute_hota(const std::vector<std::vector<HotaFrame>>& sequences);  // ids local to each sequence

// compute_hota over sequences handed in one at a time (each is evaluated on its own and only its
// per-α sums are kept, in order, as TrackEval combines them), for streamed evaluations.
class HotaAccumulator {
 public:
  HotaAccumulator();
  void add(const std::vector<HotaFrame>& sequence);  // errors as compute_hota's
  HotaResult result() const;                          // equals compute_hota on every sequence added

 private:
  std::size_t sequences_ = 0;
  std::vector<double> tp_, fn_, fp_, assa_, assre_, asspr_, loca_weighted_;  // per α
};

// Minimum-cost assignment on a dense row-major [rows × cols] cost matrix: every row (or every
// column when cols < rows) is assigned. Returns, per row, the column or −1. Same algorithm
// family and tie-breaking as scipy.optimize.linear_sum_assignment (shortest augmenting path),
// so that matches agree with the Python reference evaluators on ties.
std::vector<int> linear_sum_assignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace nova
