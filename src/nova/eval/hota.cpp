#include "nova/eval/hota.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "nova/core/error.hpp"

namespace nova {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // numpy's finfo(float).eps
constexpr int kNumAlphas = 19;

// Per-α accumulators of one sequence (or of the combination of several).
struct HotaAccum {
  std::vector<double> tp, fn, fp, assa, assre, asspr, loca;
  HotaAccum()
      : tp(kNumAlphas, 0), fn(kNumAlphas, 0), fp(kNumAlphas, 0), assa(kNumAlphas, 0), assre(kNumAlphas, 0),
        asspr(kNumAlphas, 0), loca(kNumAlphas, 0) {}
};

// Maps arbitrary ids of one sequence to 0..n−1 in order of first appearance.
int dense_id(std::unordered_map<int, int>& map, int id) {
  auto [it, inserted] = map.try_emplace(id, static_cast<int>(map.size()));
  return it->second;
}

void validate_frame(const HotaFrame& f, size_t seq, size_t t) {
  const std::string where = "HOTA input: sequence " + std::to_string(seq) + ", frame " + std::to_string(t) + ": ";
  if (f.similarity.size() != f.gt_ids.size() * f.pred_ids.size())
    throw Error(where + "similarity has " + std::to_string(f.similarity.size()) + " values, expected " +
                std::to_string(f.gt_ids.size()) + " x " + std::to_string(f.pred_ids.size()));
  for (double s : f.similarity)
    if (!std::isfinite(s) || s < 0 || s > 1) throw Error(where + "similarity " + std::to_string(s) + " outside [0, 1]");
  for (const auto* ids : {&f.gt_ids, &f.pred_ids}) {
    std::vector<int> sorted = *ids;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty() && sorted.front() < 0) throw Error(where + "negative id");
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) throw Error(where + "repeated id in one frame");
  }
}

// TrackEval's HOTA.eval_sequence.
HotaAccum eval_sequence(const std::vector<HotaFrame>& frames, size_t seq_index) {
  HotaAccum r;
  const auto& alphas = hota_alphas();
  std::unordered_map<int, int> gt_map, pr_map;
  std::vector<std::vector<int>> gt_dense(frames.size()), pr_dense(frames.size());
  long n_gt_dets = 0, n_pr_dets = 0;
  for (size_t t = 0; t < frames.size(); ++t) {
    validate_frame(frames[t], seq_index, t);
    for (int id : frames[t].gt_ids) gt_dense[t].push_back(dense_id(gt_map, id));
    for (int id : frames[t].pred_ids) pr_dense[t].push_back(dense_id(pr_map, id));
    n_gt_dets += static_cast<long>(frames[t].gt_ids.size());
    n_pr_dets += static_cast<long>(frames[t].pred_ids.size());
  }
  if (n_pr_dets == 0 || n_gt_dets == 0) {
    for (int a = 0; a < kNumAlphas; ++a) {
      r.fn[a] = static_cast<double>(n_gt_dets);
      r.fp[a] = static_cast<double>(n_pr_dets);
      r.loca[a] = 1.0;  // TrackEval reports LocA = 1 when nothing can match
    }
    return r;
  }
  const size_t ng = gt_map.size(), np = pr_map.size();

  // First pass: id presence counts and the accumulated per-frame similarity IoU.
  std::vector<double> potential(ng * np, 0.0), gt_count(ng, 0.0), pr_count(np, 0.0);
  std::vector<double> row_sum, col_sum;
  for (size_t t = 0; t < frames.size(); ++t) {
    const auto& g = gt_dense[t];
    const auto& p = pr_dense[t];
    const auto& s = frames[t].similarity;
    row_sum.assign(g.size(), 0.0);
    col_sum.assign(p.size(), 0.0);
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j) {
        row_sum[i] += s[i * p.size() + j];
        col_sum[j] += s[i * p.size() + j];
      }
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j) {
        const double sim = s[i * p.size() + j];
        const double denom = row_sum[i] + col_sum[j] - sim;
        if (denom > kEps) potential[g[i] * np + p[j]] += sim / denom;
      }
    for (int id : g) gt_count[id] += 1;
    for (int id : p) pr_count[id] += 1;
  }
  std::vector<double> alignment(ng * np);
  for (size_t i = 0; i < ng; ++i)
    for (size_t j = 0; j < np; ++j) {
      const double pm = potential[i * np + j];
      alignment[i * np + j] = pm / (gt_count[i] + pr_count[j] - pm);
    }

  // Second pass: one assignment per frame on alignment × similarity, thresholded per α.
  std::vector<std::vector<double>> matches(kNumAlphas, std::vector<double>(ng * np, 0.0));
  std::vector<double> cost;
  for (size_t t = 0; t < frames.size(); ++t) {
    const auto& g = gt_dense[t];
    const auto& p = pr_dense[t];
    const auto& s = frames[t].similarity;
    if (g.empty() || p.empty()) {
      for (int a = 0; a < kNumAlphas; ++a) {
        r.fp[a] += static_cast<double>(p.size());
        r.fn[a] += static_cast<double>(g.size());
      }
      continue;
    }
    cost.resize(g.size() * p.size());
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t j = 0; j < p.size(); ++j)
        cost[i * p.size() + j] = -(alignment[g[i] * np + p[j]] * s[i * p.size() + j]);
    const std::vector<int> col_of_row =
        linear_sum_assignment(cost, static_cast<int>(g.size()), static_cast<int>(p.size()));
    for (int a = 0; a < kNumAlphas; ++a) {
      int n_matched = 0;
      for (size_t i = 0; i < g.size(); ++i) {
        const int j = col_of_row[i];
        if (j < 0) continue;
        const double sim = s[i * p.size() + j];
        if (sim < alphas[a] - kEps) continue;
        ++n_matched;
        r.loca[a] += sim;
        matches[a][g[i] * np + p[j]] += 1;
      }
      r.tp[a] += n_matched;
      r.fn[a] += static_cast<double>(g.size()) - n_matched;
      r.fp[a] += static_cast<double>(p.size()) - n_matched;
    }
  }

  for (int a = 0; a < kNumAlphas; ++a) {
    double assa = 0, assre = 0, asspr = 0;
    for (size_t i = 0; i < ng; ++i)
      for (size_t j = 0; j < np; ++j) {
        const double m = matches[a][i * np + j];
        if (m == 0) continue;
        assa += m * m / std::max(1.0, gt_count[i] + pr_count[j] - m);
        assre += m * m / std::max(1.0, gt_count[i]);
        asspr += m * m / std::max(1.0, pr_count[j]);
      }
    const double tp = std::max(1.0, r.tp[a]);
    r.assa[a] = assa / tp;
    r.assre[a] = assre / tp;
    r.asspr[a] = asspr / tp;
    r.loca[a] = std::max(1e-10, r.loca[a]) / std::max(1e-10, r.tp[a]);
  }
  return r;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

const std::vector<double>& hota_alphas() {
  // numpy.arange(0.05, 0.99, 0.05) fills start + i·step, so thresholds match bit for bit.
  static const std::vector<double> a = [] {
    std::vector<double> v;
    for (int i = 0; i < kNumAlphas; ++i) v.push_back(0.05 + i * 0.05);
    return v;
  }();
  return a;
}

HotaAccumulator::HotaAccumulator()
    : tp_(kNumAlphas, 0), fn_(kNumAlphas, 0), fp_(kNumAlphas, 0), assa_(kNumAlphas, 0), assre_(kNumAlphas, 0),
      asspr_(kNumAlphas, 0), loca_weighted_(kNumAlphas, 0) {}

void HotaAccumulator::add(const std::vector<HotaFrame>& sequence) {
  // TrackEval's combine_sequences: counts summed, association scores and LocA weighted by TP.
  const HotaAccum r = eval_sequence(sequence, sequences_++);
  for (int a = 0; a < kNumAlphas; ++a) {
    tp_[a] += r.tp[a];
    fn_[a] += r.fn[a];
    fp_[a] += r.fp[a];
    assa_[a] += r.assa[a] * r.tp[a];
    assre_[a] += r.assre[a] * r.tp[a];
    asspr_[a] += r.asspr[a] * r.tp[a];
    loca_weighted_[a] += r.loca[a] * r.tp[a];
  }
}

HotaResult HotaAccumulator::result() const {
  HotaResult out;
  std::vector<double> hota(kNumAlphas), deta(kNumAlphas), detre(kNumAlphas), detpr(kNumAlphas),
      assa(kNumAlphas), assre(kNumAlphas), asspr(kNumAlphas), loca(kNumAlphas);
  for (int a = 0; a < kNumAlphas; ++a) {
    const double tp = tp_[a], fn = fn_[a], fp = fp_[a];
    assa[a] = assa_[a] / std::max(1.0, tp);
    assre[a] = assre_[a] / std::max(1.0, tp);
    asspr[a] = asspr_[a] / std::max(1.0, tp);
    loca[a] = std::max(1e-10, loca_weighted_[a]) / std::max(1e-10, tp);
    detre[a] = tp / std::max(1.0, tp + fn);
    detpr[a] = tp / std::max(1.0, tp + fp);
    deta[a] = tp / std::max(1.0, tp + fn + fp);
    hota[a] = std::sqrt(deta[a] * assa[a]);
  }
  out.hota = mean(hota);
  out.deta = mean(deta);
  out.assa = mean(assa);
  out.loca = mean(loca);
  out.detre = mean(detre);
  out.detpr = mean(detpr);
  out.assre = mean(assre);
  out.asspr = mean(asspr);
  out.hota0 = hota[0];
  out.loca0 = loca[0];
  out.hota_per_alpha = hota;
  out.tp_per_alpha = tp_;
  out.fn_per_alpha = fn_;
  out.fp_per_alpha = fp_;
  return out;
}

HotaResult compute_hota(const std::vector<std::vector<HotaFrame>>& sequences) {
  HotaAccumulator acc;
  for (const auto& s : sequences) acc.add(s);
  return acc.result();
}

std::vector<int> linear_sum_assignment(const std::vector<double>& cost_in, int rows, int cols) {
  NOVA_ASSERT(rows >= 0 && cols >= 0 && cost_in.size() == static_cast<size_t>(rows) * cols);
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;
  // Work on n ≤ m (transpose when there are more rows than columns), as scipy does.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  std::vector<double> c(static_cast<size_t>(n) * m);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double v = cost_in[static_cast<size_t>(i) * cols + j];
      NOVA_ASSERT(!std::isnan(v));
      if (transpose) c[static_cast<size_t>(j) * m + i] = v;
      else c[static_cast<size_t>(i) * m + j] = v;
    }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n, 0), v(m, 0), shortest(m);
  std::vector<int> path(m, -1), col4row(n, -1), row4col(m, -1), remaining(m);
  std::vector<char> in_sr(n), in_sc(m);
  for (int cur = 0; cur < n; ++cur) {
    // Dijkstra-like search for the shortest augmenting path from row `cur` to a free column.
    double min_val = 0;
    int num_remaining = m;
    for (int it = 0; it < m; ++it) remaining[it] = m - it - 1;
    std::fill(in_sr.begin(), in_sr.end(), 0);
    std::fill(in_sc.begin(), in_sc.end(), 0);
    std::fill(shortest.begin(), shortest.end(), inf);
    int sink = -1, i = cur;
    while (sink == -1) {
      int index = -1;
      double lowest = inf;
      in_sr[i] = 1;
      for (int it = 0; it < num_remaining; ++it) {
        const int j = remaining[it];
        const double r = min_val + c[static_cast<size_t>(i) * m + j] - u[i] - v[j];
        if (r < shortest[j]) {
          path[j] = i;
          shortest[j] = r;
        }
        // Ties prefer a free column, which ends the search early.
        if (shortest[j] < lowest || (shortest[j] == lowest && row4col[j] == -1)) {
          lowest = shortest[j];
          index = it;
        }
      }
      min_val = lowest;
      NOVA_ASSERT(index >= 0 && min_val < inf);  // finite costs: always feasible
      const int j = remaining[index];
      if (row4col[j] == -1) sink = j;
      else i = row4col[j];
      in_sc[j] = 1;
      remaining[index] = remaining[--num_remaining];
    }
    // Dual update, then augment along the path.
    u[cur] += min_val;
    for (int r = 0; r < n; ++r)
      if (in_sr[r] && r != cur) u[r] += min_val - shortest[col4row[r]];
    for (int j = 0; j < m; ++j)
      if (in_sc[j]) v[j] -= min_val - shortest[j];
    int j = sink;
    while (true) {
      const int r = path[j];
      row4col[j] = r;
      std::swap(col4row[r], j);
      if (r == cur) break;
    }
  }
  if (!transpose) {
    for (int i = 0; i < n; ++i) result[i] = col4row[i];
  } else {
    for (int i = 0; i < n; ++i) result[col4row[i]] = i;  // column i of the transposed = original column
  }
  return result;
}

}  // namespace nova
