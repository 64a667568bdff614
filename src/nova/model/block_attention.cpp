#include "nova/model/block_attention.hpp"

#include <cmath>

#include "nova/core/error.hpp"

namespace nova::model {

torch::Tensor block_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                              const torch::Tensor& past_k, const torch::Tensor& past_v, const BlockLayout& L) {
  const int64_t B = q.size(0), H = q.size(1), R = q.size(2), hd = q.size(3);
  const int64_t kvH = k.size(1), g = H / kvH, P = past_k.size(2);
  const int64_t Hp = L.history, K = L.blocks, C = L.block, N = P + Hp;
  NOVA_ASSERT(R == L.row_length() && H % kvH == 0 && k.size(2) == R && v.size(2) == R);
  const auto f32 = torch::kFloat32;
  // Context keys: the header's and the history's [B, kvH, N, hd].
  const auto k_ctx = torch::cat({past_k.to(k.scalar_type()), k.narrow(2, 0, Hp)}, 2);
  const auto v_ctx = torch::cat({past_v.to(v.scalar_type()), v.narrow(2, 0, Hp)}, 2);
  const auto k_ctx_t = k_ctx.transpose(2, 3);  // [B, kvH, hd, N]
  // Scores scaled after the product and biased in f32, as the dense path rounds them in bf16.
  const double scale = 1.0 / std::sqrt(double(hd));

  // History tokens: grouped heads stacked along the query axis, [B, kvH, g·Hp, hd].
  const auto q_hist = q.narrow(2, 0, Hp).reshape({B, kvH, g * Hp, hd});
  auto s_hist = (torch::matmul(q_hist, k_ctx_t) * scale).view({B, kvH, g, Hp, N}) + L.history_bias.view({B, 1, 1, Hp, N});
  auto p_hist = torch::softmax(s_hist, -1, f32).to(v.scalar_type()).view({B, kvH, g * Hp, N});
  auto out_hist = torch::matmul(p_hist, v_ctx).view({B, H, Hp, hd});
  if (K == 0) return out_hist;

  // Candidate tokens, slot-major: [B, kvH, K, g, C, hd].
  const auto q_cand = q.narrow(2, Hp, K * C).reshape({B, kvH, g, K, C, hd}).permute({0, 1, 3, 2, 4, 5}).contiguous();
  const auto k_slot = k.narrow(2, Hp, K * C).reshape({B, kvH, K, C, hd});
  const auto v_slot = v.narrow(2, Hp, K * C).reshape({B, kvH, K, C, hd});
  auto s_ctx = (torch::matmul(q_cand.view({B, kvH, K * g * C, hd}), k_ctx_t) * scale).view({B, kvH, K, g, C, N}) +
               L.context_bias.view({B, 1, K, 1, C, N});
  auto s_slot =
      (torch::matmul(q_cand.view({B, kvH, K, g * C, hd}), k_slot.transpose(3, 4)) * scale).view({B, kvH, K, g, C, C}) +
      L.slot_bias.view({B, 1, K, 1, C, C});
  // One softmax over a candidate token's keys — header + history, then its own slot — and one
  // product with their values [B, kvH, K, N + C, hd] (one rounding in bf16, as the dense path).
  auto p = torch::softmax(torch::cat({s_ctx, s_slot}, -1), -1, f32).to(v.scalar_type());
  auto v_keys = torch::cat({v_ctx.unsqueeze(2).expand({B, kvH, K, N, hd}), v_slot}, 3);
  auto out_cand = torch::matmul(p.view({B, kvH, K, g * C, N + C}), v_keys)
                      .view({B, kvH, K, g, C, hd})
                      .permute({0, 1, 3, 2, 4, 5})
                      .reshape({B, H, K * C, hd});
  return torch::cat({out_hist, out_cand}, 2);
}

torch::Tensor dense_mask(const BlockLayout& L, int64_t P) {
  const int64_t B = L.history_bias.size(0), Hp = L.history, K = L.blocks, C = L.block, R = L.row_length();
  const int64_t N = P + Hp;
  auto m = torch::zeros({B, R, P + R}, torch::kBool);
  // The context columns [0, N) of every query; a candidate's own slot at columns P + Hp + k·C.
  m.narrow(1, 0, Hp).narrow(2, 0, N).copy_(L.history_bias == 0);
  auto cand = m.narrow(1, Hp, K * C).view({B, K, C, P + R});
  cand.narrow(3, 0, N).copy_(L.context_bias == 0);
  for (int64_t k = 0; k < K; ++k)
    cand.select(1, k).narrow(2, N + k * C, C).copy_(L.slot_bias.select(1, k) == 0);
  return m;
}

}  // namespace nova::model
