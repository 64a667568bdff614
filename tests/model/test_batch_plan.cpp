// The LM fast path's batch planner (model/batch_plan.hpp): plain data, checked without a model.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "nova/model/batch_plan.hpp"

using namespace nova::model;

TEST(BatchPlan, GroupsPairsByHistoryKeepingTheirOrder) {
  const std::vector<PairRef> pairs = {{2, 0}, {0, 1}, {2, 2}, {0, 3}, {1, 4}, {2, 5}};
  BatchPlan plan;
  group_pairs_by_history(pairs, 4, plan);
  EXPECT_EQ(plan.group_begin, (std::vector<int>{0, 2, 3, 6, 6}));
  EXPECT_EQ(plan.order, (std::vector<int>{1, 3, 4, 0, 2, 5}));
  EXPECT_TRUE(plan.has_pairs(2));
  EXPECT_FALSE(plan.has_pairs(3));
}

TEST(BatchPlan, RowsHoldAtMostKCandidatesAndTheirSectionLengths) {
  // History 0: 5 pairs → rows of 2, 2, 1 with K = 2; history 1: no pairs → no row.
  const std::vector<PairRef> pairs = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {2, 5}};
  BatchPlan plan;
  group_pairs_by_history(pairs, 3, plan);
  const std::vector<int> hist = {10, 99, 7}, cand = {3, 4, 5, 6, 7, 8};
  plan_rows(hist, cand, 2, plan);
  ASSERT_EQ(plan.rows.size(), 4u);
  EXPECT_EQ(plan.rows[0].count, 2);
  EXPECT_EQ(plan.rows[0].history_length, 10);
  EXPECT_EQ(plan.rows[0].block_length, 4);  // its longest candidate section
  EXPECT_EQ(plan.rows[1].block_length, 6);
  EXPECT_EQ(plan.rows[2].count, 1);
  EXPECT_EQ(plan.rows[2].block_length, 7);
  EXPECT_EQ(plan.rows[3].history, 2);
  EXPECT_EQ(plan.rows[3].history_length, 7);
  EXPECT_EQ(plan.rows[3].block_length, 8);
}

TEST(BatchPlan, AForwardsLayoutIsItsRowsLongestHistoryMostCandidatesAndLongestSection) {
  // Rows (history tokens, candidates, longest section): (10, 2, 4), (10, 2, 6), (10, 1, 7), (7, 1, 8).
  const std::vector<PairRef> pairs = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {2, 5}};
  BatchPlan plan;
  group_pairs_by_history(pairs, 3, plan);
  plan_rows(std::vector<int>{10, 99, 7}, std::vector<int>{3, 4, 5, 6, 7, 8}, 2, plan);
  plan_forwards(1000, plan);
  ASSERT_EQ(plan.forwards.size(), 1u);
  const PlannedForward& f = plan.forwards[0];
  EXPECT_EQ(f.history_pad, 10);
  EXPECT_EQ(f.blocks, 2);
  EXPECT_EQ(f.block_length, 8);
  EXPECT_EQ(f.padded_length, 10 + 2 * 8);
  // Budget 80: three rows at 24 tokens (72) fit, a fourth would make 4 × 26 > 80.
  plan_forwards(80, plan);
  ASSERT_EQ(plan.forwards.size(), 2u);
  EXPECT_EQ(plan.forwards[0].rows, 3u);
  EXPECT_EQ(plan.forwards[0].padded_length, 10 + 2 * 7);
  EXPECT_EQ(plan.forwards[1].padded_length, 7 + 1 * 8);
}

TEST(BatchPlan, ForwardsCoverEveryRowOnceWithinTheBudget) {
  // Properties on random calls: every pair in exactly one row; rows in order, each in exactly one
  // forward; a forward's rows × padded length fits the budget unless it is a single row; its
  // layout is its rows' longest history + most candidates × longest section; and the next row
  // would not have fitted (greedy).
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int H = 1 + static_cast<int>(rng() % 12), n = static_cast<int>(rng() % 80);
    std::vector<PairRef> pairs(n);
    std::vector<int> cand(n), hist(H);
    for (int i = 0; i < n; ++i) pairs[i] = {static_cast<int>(rng() % H), i}, cand[i] = 1 + static_cast<int>(rng() % 30);
    for (int& h : hist) h = 5 + static_cast<int>(rng() % 200);
    const int K = 1 + static_cast<int>(rng() % 6);
    const std::int64_t budget = 64 + static_cast<std::int64_t>(rng() % 1500);
    BatchPlan plan;
    group_pairs_by_history(pairs, H, plan);
    plan_rows(hist, cand, K, plan);
    plan_forwards(budget, plan);
    std::vector<int> seen(n, 0);
    for (const PlannedRow& r : plan.rows) {
      EXPECT_LE(r.count, K);
      for (int k = 0; k < r.count; ++k) {
        const int pair = plan.order[r.first + k];
        ++seen[pair];
        EXPECT_EQ(pairs[pair].history, r.history);
      }
    }
    for (int i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "pair " << i;
    std::size_t next = 0;
    for (const PlannedForward& f : plan.forwards) {
      EXPECT_EQ(f.first_row, next);
      ASSERT_GE(f.rows, 1u);
      int hp = 0, most = 0, section = 0;
      auto padded_with = [&](const PlannedRow& r) {
        return std::int64_t(std::max(hp, r.history_length)) +
               std::int64_t(std::max(most, r.count)) * std::max(section, r.block_length);
      };
      for (std::size_t r = f.first_row; r < f.first_row + f.rows; ++r) {
        const PlannedRow& row = plan.rows[r];
        EXPECT_LE(row.history_length + row.count * row.block_length, f.padded_length);
        hp = std::max(hp, row.history_length);
        most = std::max(most, row.count);
        section = std::max(section, row.block_length);
      }
      EXPECT_EQ(f.history_pad, hp);
      EXPECT_EQ(f.blocks, most);
      EXPECT_EQ(f.block_length, section);
      EXPECT_EQ(f.padded_length, hp + std::int64_t(most) * section);
      if (f.rows > 1) EXPECT_LE(static_cast<std::int64_t>(f.rows) * f.padded_length, budget);
      const std::size_t after = f.first_row + f.rows;
      if (after < plan.rows.size())
        EXPECT_GT(static_cast<std::int64_t>(f.rows + 1) * padded_with(plan.rows[after]), budget);
      next = after;
    }
    EXPECT_EQ(next, plan.rows.size());
  }
}
