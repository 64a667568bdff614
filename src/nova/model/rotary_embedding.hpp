#pragma once
// Rotary position embedding tables (rotate-half form, as Hugging Face's decoders): the inverse
// frequencies θ^(−2i/hd) of each rotary pair, rescaled by the config's rope_scaling (Llama-3's
// "llama3" or Phi-3's "longrope", hf_config.hpp), and their cos/sin at explicit positions.
#include <optional>
#include <utility>

#include <torch/torch.h>

#include "nova/model/hf_config.hpp"

namespace nova::model {

// Inverse frequencies [hd/2] (f64) for a call whose largest position is `max_position`:
// longrope picks short_factor while max_position + 1 <= original_max_position_embeddings and
// long_factor beyond (HF's rule per forward; nova's prompts, a few hundred tokens, always take
// short_factor).
torch::Tensor rope_inverse_frequencies(int64_t head_dim, double theta, const std::optional<RopeScaling>& scaling,
                                       int64_t max_position);

// cos/sin tables for explicit positions: position_ids [B, T] → each [B, 1, T, head_dim] (f32);
// `scaling` rescales the frequencies first, and longrope multiplies cos and sin by its
// attention factor (longrope_attention_factor).
std::pair<torch::Tensor, torch::Tensor> rotary_cos_sin(const torch::Tensor& position_ids, int64_t head_dim,
                                                        double theta,
                                                        const std::optional<RopeScaling>& scaling = std::nullopt);

}  // namespace nova::model
