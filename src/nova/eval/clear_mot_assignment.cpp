#include "nova/eval/clear_mot_assignment.hpp"

#include "nova/core/error.hpp"
#include "nova/core/hungarian.hpp"

namespace nova {

std::vector<int> min_cost_assignment(const std::vector<double>& cost, int rows, int cols) {
  NOVA_ASSERT(rows >= 0 && cols >= 0 && cost.size() == static_cast<size_t>(rows) * cols);
  if (rows == 0 || cols == 0) return std::vector<int>(rows, -1);
  if (rows <= cols) return hungarian_rows_le_cols(cost, rows, cols);
  // More rows than columns: solve the transpose and invert the mapping.
  std::vector<double> t(cost.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) t[static_cast<size_t>(c) * rows + r] = cost[static_cast<size_t>(r) * cols + c];
  const std::vector<int> row_of_col = hungarian_rows_le_cols(t, cols, rows);
  std::vector<int> out(rows, -1);
  for (int c = 0; c < cols; ++c) out[row_of_col[c]] = c;
  return out;
}

}  // namespace nova
