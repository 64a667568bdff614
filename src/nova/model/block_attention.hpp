#pragma once
// Block-structured attention for the LM fast path. Each row of a fast-path forward is, after the
// P cached header tokens,
//   [history: Hp tokens][candidate slot 0: C tokens] … [candidate slot K−1: C tokens]
// (batch_plan.hpp plans Hp, K and C). A history token sees the header and the history up to
// itself; a candidate token sees the header, its row's history and its own slot up to itself,
// never another candidate. The dense form computes every (query, key) of the row and masks most
// of them away — with K candidates per row it does ~K/2 times the work of this one, which
// computes only
//   context scores: every token × (header + history)   [B, H, R, P + Hp]
//   slot scores:    a candidate token × its own slot    [B, H, K, C, C]
// and takes one softmax over both parts of a candidate's keys. The result equals the dense
// masked attention to float rounding (tests/model/test_block_attention.cpp).
#include <torch/torch.h>

namespace nova::model {

struct BlockLayout {
  int64_t history = 0;  // Hp: tokens of every row's history part (padded)
  int64_t blocks = 0;   // K: candidate slots per row
  int64_t block = 0;    // C: tokens per slot (padded)
  // Additive masks, f32: 0 where a query may attend, −inf where not. Every query must see at least
  // one key (the header), so no softmax row is all −inf.
  torch::Tensor history_bias;  // [B, Hp, P + Hp]: a history token's view of header + history
  torch::Tensor context_bias;  // [B, K, C, P + Hp]: a candidate token's view of header + its history
  torch::Tensor slot_bias;     // [B, K, C, C]: a candidate token's view of its own slot
  int64_t row_length() const { return history + blocks * block; }
};

// q [B, H, R, hd] (R = layout.row_length()); k, v [B, kvH, R, hd] of these tokens; past_k/past_v
// [B, kvH, P, hd], the header's (may be expanded over B). H must be a multiple of kvH (grouped
// query heads share a KV head). Returns the attention output [B, H, R, hd] in v's dtype; scores
// are scaled by 1/√hd and the softmax runs in f32 (as the dense path).
torch::Tensor block_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                              const torch::Tensor& past_k, const torch::Tensor& past_v, const BlockLayout& layout);

// The dense bool mask [B, R, P + R] (true = may attend) that the layout's biases stand for: the
// reference block_attention is checked against.
torch::Tensor dense_mask(const BlockLayout& layout, int64_t past);

}  // namespace nova::model
