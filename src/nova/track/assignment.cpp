#include "nova/track/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "nova/core/error.hpp"
#include "nova/core/hungarian.hpp"

namespace nova {

std::vector<Match> solve_hungarian(const CostMatrix& m) {
  // Keep only rows and columns with at least one feasible cell (cheap, and the common case of a
  // track far from everything then costs nothing).
  std::vector<int> rows, cols;
  std::vector<char> col_used(m.cols, 0);
  double max_abs = 0;
  for (int r = 0; r < m.rows; ++r) {
    bool any = false;
    for (int c = 0; c < m.cols; ++c) {
      if (!m.feasible(r, c)) continue;
      const double x = m.at(r, c);
      NOVA_ASSERT(std::isfinite(x));
      any = true;
      col_used[c] = 1;
      max_abs = std::max(max_abs, std::fabs(x));
    }
    if (any) rows.push_back(r);
  }
  for (int c = 0; c < m.cols; ++c)
    if (col_used[c]) cols.push_back(c);
  if (rows.empty()) return {};

  // Infeasible cells get a cost larger than any feasible matching can add up to, so the optimum
  // first maximises the number of feasible matches, then minimises their cost.
  const bool transpose = rows.size() > cols.size();
  const int n = static_cast<int>(transpose ? cols.size() : rows.size());
  const int k = static_cast<int>(transpose ? rows.size() : cols.size());
  const double big = (max_abs + 1.0) * (static_cast<double>(n) + 1.0) * 2.0;
  std::vector<double> c(static_cast<std::size_t>(n) * k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const int r = transpose ? rows[j] : rows[i];
      const int cc = transpose ? cols[i] : cols[j];
      const double x = m.at(r, cc);
      c[static_cast<std::size_t>(i) * k + j] = m.feasible(r, cc) ? x : big;
    }
  const std::vector<int> assign = hungarian_rows_le_cols(c, n, k);
  std::vector<Match> out;
  for (int i = 0; i < n; ++i) {
    const int j = assign[i];
    if (j < 0) continue;
    const int r = transpose ? rows[j] : rows[i];
    const int cc = transpose ? cols[i] : cols[j];
    if (m.feasible(r, cc)) out.emplace_back(r, cc);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Match> solve_greedy(const CostMatrix& m) {
  std::vector<int> cells;
  cells.reserve(m.cost.size());
  for (int i = 0; i < static_cast<int>(m.cost.size()); ++i)
    if (m.cost[i] != CostMatrix::kInfeasible) cells.push_back(i);
  // Index order breaks ties by row, then column.
  std::stable_sort(cells.begin(), cells.end(), [&](int a, int b) { return m.cost[a] < m.cost[b]; });
  std::vector<char> row_used(m.rows, 0), col_used(m.cols, 0);
  std::vector<Match> out;
  for (int i : cells) {
    const int r = i / m.cols, c = i % m.cols;
    if (row_used[r] || col_used[c]) continue;
    row_used[r] = col_used[c] = 1;
    out.emplace_back(r, c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Match> solve_assignment(const CostMatrix& m, AssignmentMethod method) {
  return method == AssignmentMethod::Hungarian ? solve_hungarian(m) : solve_greedy(m);
}

double matching_cost(const CostMatrix& m, const std::vector<Match>& matches) {
  double s = 0;
  for (auto [r, c] : matches) s += m.at(r, c);
  return s;
}

}  // namespace nova
