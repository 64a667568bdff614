// Block-structured attention (model/block_attention.hpp) against dense masked attention over the
// same queries, keys and mask — the form the per-pair path and training use.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "nova/model/block_attention.hpp"

using namespace nova::model;

namespace {

// A random layout for B rows: history lengths ≤ Hp, 0..K used slots with lengths ≤ C, biases as
// the fast path builds them (padding sees the header only).
BlockLayout random_layout(std::mt19937& rng, int64_t B, int64_t P, int64_t Hp, int64_t K, int64_t C) {
  BlockLayout L;
  L.history = Hp;
  L.blocks = K;
  L.block = C;
  const float inf = std::numeric_limits<float>::infinity();
  const int64_t N = P + Hp;
  L.history_bias = torch::full({B, Hp, N}, -inf);
  L.context_bias = torch::full({B, K, C, N}, -inf);
  L.slot_bias = torch::full({B, K, C, C}, -inf);
  for (int64_t b = 0; b < B; ++b) {
    const int64_t hl = 1 + rng() % Hp, used = rng() % (K + 1);
    for (int64_t i = 0; i < Hp; ++i) L.history_bias[b][i].narrow(0, 0, i < hl ? P + i + 1 : P).zero_();
    for (int64_t k = 0; k < K; ++k) {
      const int64_t cl = k < used ? 1 + rng() % C : 0;
      for (int64_t j = 0; j < C; ++j) {
        L.context_bias[b][k][j].narrow(0, 0, j < cl ? N - (Hp - hl) : P).zero_();
        if (j < cl) L.slot_bias[b][k][j].narrow(0, 0, j + 1).zero_();
      }
    }
  }
  return L;
}

// softmax(q·kᵀ/√hd masked) · v with K/V heads repeated for the grouped query heads.
torch::Tensor dense_attention(const torch::Tensor& q, const torch::Tensor& k_all, const torch::Tensor& v_all,
                              const torch::Tensor& mask) {
  const int64_t g = q.size(1) / k_all.size(1);
  auto k = k_all.repeat_interleave(g, 1), v = v_all.repeat_interleave(g, 1);
  auto s = torch::matmul(q, k.transpose(2, 3)) / std::sqrt(double(q.size(3)));
  s = s.masked_fill(mask.logical_not().unsqueeze(1), -std::numeric_limits<float>::infinity());
  return torch::matmul(torch::softmax(s, -1), v);
}

}  // namespace

TEST(BlockAttention, EqualsDenseMaskedAttentionOnRandomLayouts) {
  torch::manual_seed(3);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int64_t B = 1 + rng() % 4, P = 1 + rng() % 6, Hp = 1 + rng() % 9, K = rng() % 5, C = 1 + rng() % 7;
    const int64_t kvH = 1 + rng() % 2, H = kvH * (1 + rng() % 3), hd = 8, R = Hp + K * C;
    const BlockLayout L = random_layout(rng, B, P, Hp, K, C);
    auto q = torch::randn({B, H, R, hd}), k = torch::randn({B, kvH, R, hd}), v = torch::randn({B, kvH, R, hd});
    auto pk = torch::randn({1, kvH, P, hd}).expand({B, -1, -1, -1}), pv = torch::randn({1, kvH, P, hd}).expand({B, -1, -1, -1});
    const auto got = block_attention(q, k, v, pk, pv, L);
    const auto want = dense_attention(q, torch::cat({pk, k}, 2), torch::cat({pv, v}, 2), dense_mask(L, P));
    ASSERT_EQ(got.sizes(), want.sizes());
    EXPECT_LT((got - want).abs().max().item<float>(), 2e-6f) << "trial " << trial;
  }
}

TEST(BlockAttention, ACandidateDoesNotSeeAnotherCandidate) {
  // Changing slot 1's keys and values leaves slot 0's and the history's outputs unchanged.
  torch::manual_seed(5);
  std::mt19937 rng(2);
  const int64_t B = 2, P = 3, Hp = 4, K = 2, C = 3, R = Hp + K * C;
  BlockLayout L = random_layout(rng, B, P, Hp, K, C);
  L.slot_bias[0][1][0][0] = 0.0f;  // row 0 uses slot 1 (its first token sees itself)
  L.context_bias[0][1][0].narrow(0, 0, P).zero_();
  auto q = torch::randn({B, 2, R, 8}), k = torch::randn({B, 1, R, 8}), v = torch::randn({B, 1, R, 8});
  auto pk = torch::randn({B, 1, P, 8}), pv = torch::randn({B, 1, P, 8});
  const auto a = block_attention(q, k, v, pk, pv, L);
  auto k2 = k.clone(), v2 = v.clone();
  k2.narrow(2, Hp + C, C).normal_();
  v2.narrow(2, Hp + C, C).normal_();
  const auto b = block_attention(q, k2, v2, pk, pv, L);
  EXPECT_TRUE(torch::equal(a.narrow(2, 0, Hp + C), b.narrow(2, 0, Hp + C)));
  // … while slot 1's own output does change (the test can fail).
  EXPECT_FALSE(torch::equal(a.narrow(2, Hp + C, C), b.narrow(2, Hp + C, C)));
}
