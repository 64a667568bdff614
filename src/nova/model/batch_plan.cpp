#include "nova/model/batch_plan.hpp"

#include <algorithm>

namespace nova::model {

void group_pairs_by_history(std::span<const PairRef> pairs, std::size_t histories, BatchPlan& plan) {
  plan.group_begin.assign(histories + 1, 0);
  for (const auto& pr : pairs) ++plan.group_begin[pr.history + 1];
  for (std::size_t h = 0; h < histories; ++h) plan.group_begin[h + 1] += plan.group_begin[h];
  plan.order.assign(pairs.size(), 0);
  std::vector<int> fill(plan.group_begin.begin(), plan.group_begin.end() - 1);
  for (std::size_t i = 0; i < pairs.size(); ++i) plan.order[fill[pairs[i].history]++] = static_cast<int>(i);
}

void plan_rows(std::span<const int> history_tokens, std::span<const int> pair_tokens, int max_candidates_per_row,
               BatchPlan& plan) {
  plan.rows.clear();
  const std::size_t histories = plan.group_begin.size() - 1;
  for (std::size_t h = 0; h < histories; ++h) {
    for (int b = plan.group_begin[h]; b < plan.group_begin[h + 1]; b += max_candidates_per_row) {
      PlannedRow r;
      r.history = static_cast<int>(h);
      r.first = b;
      r.count = std::min(max_candidates_per_row, plan.group_begin[h + 1] - b);
      r.history_length = history_tokens[h];
      for (int k = 0; k < r.count; ++k) r.block_length = std::max(r.block_length, pair_tokens[plan.order[b + k]]);
      plan.rows.push_back(r);
    }
  }
}

namespace {

// Grows f's layout to hold row r too.
void widen(PlannedForward& f, const PlannedRow& r) {
  f.history_pad = std::max<std::int64_t>(f.history_pad, r.history_length);
  f.blocks = std::max<std::int64_t>(f.blocks, r.count);
  f.block_length = std::max<std::int64_t>(f.block_length, r.block_length);
  f.padded_length = f.history_pad + f.blocks * f.block_length;
}

}  // namespace

void plan_forwards(std::int64_t max_tokens_per_forward, BatchPlan& plan) {
  plan.forwards.clear();
  std::size_t r0 = 0;
  while (r0 < plan.rows.size()) {
    // Greedy: as many rows as fit the token budget at the padded length.
    PlannedForward f;
    f.first_row = r0;
    f.rows = 1;
    widen(f, plan.rows[r0]);
    while (r0 + f.rows < plan.rows.size()) {
      PlannedForward wider = f;
      widen(wider, plan.rows[r0 + f.rows]);
      ++wider.rows;
      if (static_cast<std::int64_t>(wider.rows) * wider.padded_length > max_tokens_per_forward) break;
      f = wider;
    }
    plan.forwards.push_back(f);
    r0 += f.rows;
  }
}

}  // namespace nova::model
