#pragma once
// The LM fast path's batch layout as plain data, planned before any tensor is built (the forward
// in lm_pair_engine.cpp only fills and runs what this says):
//   1. pairs grouped by track history (stable: a track's candidates keep their order);
//   2. rows: one history followed by up to max_candidates_per_row of its candidates, each
//      candidate block attending to the header, the history and itself;
//   3. forwards: runs of consecutive rows batched while rows × padded length fits
//      max_tokens_per_forward; a row longer than the budget goes alone. Every row of a forward has
//      the same block layout (block_attention.hpp): its history padded to the forward's longest,
//      then `blocks` candidate slots of `block_length` tokens (its longest candidate section), so
//      padded length = history_pad + blocks · block_length.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace nova::model {

// One (track history, candidate) pair of a score_batch call, by index.
struct PairRef {
  int history = 0;
  int candidate = 0;
};

struct PlannedRow {
  int history = 0;           // index into the call's histories
  int first = 0, count = 0;  // its candidates: BatchPlan::order[first, first + count)
  int history_length = 0;    // tokens of its history section
  int block_length = 0;      // tokens of its longest candidate section
};

struct PlannedForward {
  std::size_t first_row = 0, rows = 0;  // BatchPlan::rows[first_row, first_row + rows)
  std::int64_t history_pad = 0;         // tokens: the longest history of its rows
  std::int64_t blocks = 0;              // candidate slots per row: the most candidates of a row
  std::int64_t block_length = 0;        // tokens per slot: the longest candidate section of its rows
  std::int64_t padded_length = 0;       // tokens per row: history_pad + blocks · block_length
};

struct BatchPlan {
  std::vector<int> order;        // pair indices grouped by history
  std::vector<int> group_begin;  // per history h: its pairs are order[group_begin[h], group_begin[h + 1])
  std::vector<PlannedRow> rows;
  std::vector<PlannedForward> forwards;
  bool has_pairs(std::size_t history) const { return group_begin[history] != group_begin[history + 1]; }
};

// Step 1 for `histories` histories (every pair's history index must be < histories).
void group_pairs_by_history(std::span<const PairRef> pairs, std::size_t histories, BatchPlan& plan);
// Step 2: history_tokens[h] and pair_tokens[pair] are the section lengths in tokens.
void plan_rows(std::span<const int> history_tokens, std::span<const int> pair_tokens, int max_candidates_per_row,
               BatchPlan& plan);
// Step 3.
void plan_forwards(std::int64_t max_tokens_per_forward, BatchPlan& plan);

}  // namespace nova::model
