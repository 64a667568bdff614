#pragma once
// The dense Hungarian method (shortest augmenting paths with row/column potentials), shared by the
// tracker's assignment (track/assignment.hpp: infeasible cells, greedy alternative) and the
// CLEAR-MOT evaluator's per-frame matching (eval/clear_mot_assignment.hpp: AB3DMOT's Munkres).
// The HOTA / nuScenes matching keeps its own solver (eval/hota.hpp): it must break ties exactly
// as scipy's linear_sum_assignment does.
#include <vector>

namespace nova {

// cost: row-major [n × m] of finite values, n <= m. Every row gets a distinct column and the sum
// of the chosen cells is minimal. Returns the column of each row. O(n² m).
std::vector<int> hungarian_rows_le_cols(const std::vector<double>& cost, int n, int m);

}  // namespace nova
