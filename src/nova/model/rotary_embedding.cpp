#include "nova/model/rotary_embedding.hpp"

#include <cmath>

namespace nova::model {

namespace {

// Llama-3 ("llama3"): long wavelengths λ = 2π / f slowed by `factor`, short ones kept, the band
// between blended by s = (L / λ − low) / (high − low), L the original context [tokens].
torch::Tensor llama3_frequencies(const torch::Tensor& inv64, const RopeScaling& scaling) {
  const double L = scaling.original_max_position_embeddings, low = scaling.low_freq_factor,
               high = scaling.high_freq_factor, factor = scaling.factor;
  auto wavelen = (2.0 * M_PI) / inv64;
  auto scaled = torch::where(wavelen > L / low, inv64 / factor, inv64);
  auto s = (L / wavelen - low) / (high - low);
  auto smoothed = (1.0 - s) * scaled / factor + s * scaled;
  auto medium = (wavelen >= L / high) & (wavelen <= L / low);
  return torch::where(medium, smoothed, scaled);
}

// LongRoPE: frequency i divided by its own factor, from the short list inside the original
// context and the long one beyond it.
torch::Tensor longrope_frequencies(const torch::Tensor& inv64, const RopeScaling& scaling, int64_t max_position) {
  const bool beyond = max_position + 1 > scaling.original_max_position_embeddings;
  const auto& factors = beyond ? scaling.long_factor : scaling.short_factor;
  return inv64 / torch::tensor(factors, torch::kFloat64);
}

}  // namespace

torch::Tensor rope_inverse_frequencies(int64_t head_dim, double theta, const std::optional<RopeScaling>& scaling,
                                       int64_t max_position) {
  // inv_freq[i] = θ^(−2i/hd), i < hd/2.
  auto inv64 = torch::pow(theta, torch::arange(0, head_dim, 2, torch::kFloat64) / double(head_dim)).reciprocal();
  if (!scaling) return inv64;
  if (scaling->type == "longrope") return longrope_frequencies(inv64, *scaling, max_position);
  return llama3_frequencies(inv64, *scaling);
}

std::pair<torch::Tensor, torch::Tensor> rotary_cos_sin(const torch::Tensor& position_ids, int64_t head_dim,
                                                        double theta, const std::optional<RopeScaling>& scaling) {
  const bool longrope = scaling && scaling->type == "longrope";
  // Only longrope depends on the positions' range (one host read per forward).
  const int64_t max_position = longrope && position_ids.numel() > 0 ? position_ids.max().item<int64_t>() : 0;
  auto inv_freq = rope_inverse_frequencies(head_dim, theta, scaling, max_position).to(torch::kFloat32);
  auto angle = position_ids.to(torch::kFloat32).unsqueeze(-1) * inv_freq;  // [B, T, hd/2]
  auto emb = torch::cat({angle, angle}, -1).unsqueeze(1);                   // [B, 1, T, hd]
  if (!longrope) return {emb.cos(), emb.sin()};
  const double a = longrope_attention_factor(*scaling);
  return {emb.cos() * a, emb.sin() * a};
}

}  // namespace nova::model
