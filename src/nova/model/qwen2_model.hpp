#pragma once
// The Qwen2 decoder family (Qwen2 / Qwen2.5) in libtorch, parameter names as Hugging Face writes
// them so that named_parameters() of Qwen2ForCausalLM are the checkpoint keys:
//   model.embed_tokens.weight, model.layers.N.self_attn.{q,k,v,o}_proj.*,
//   model.layers.N.mlp.{gate,up,down}_proj.weight, model.layers.N.{input,post_attention}_layernorm.weight,
//   model.norm.weight, lm_head.weight (absent when embeddings are tied).
// Architecture: RMSNorm (pre-norm), rotary position embedding (rotate-half form, θ from config),
// grouped-query attention with q/k/v bias and no o bias, SwiGLU MLP.
// The forward pass takes input embeddings (so `<box>` embeddings can be swapped in), explicit
// position ids, an explicit attention mask and an optional KV cache (a shared prefix).
#include <vector>

#include <torch/torch.h>

#include "nova/model/block_attention.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/lora_linear.hpp"
#include "nova/model/rotary_embedding.hpp"  // rotary_cos_sin

namespace nova::model {

// Keys and values of a computed prefix, per layer: [B, kv_heads, S, head_dim].
struct KVCache {
  std::vector<torch::Tensor> key, value;
  int64_t length() const { return key.empty() ? 0 : key[0].size(2); }
  // Rows `index` [N] of every layer (e.g. one prefix repeated for N sequences).
  KVCache index_select(const torch::Tensor& index) const;
};

class Qwen2RMSNormImpl : public torch::nn::Module {
 public:
  Qwen2RMSNormImpl(int64_t dim, double eps);
  torch::Tensor forward(const torch::Tensor& x);  // [..., dim]; statistics in f32
  torch::Tensor weight;                           // [dim]
 private:
  double eps_;
};
TORCH_MODULE(Qwen2RMSNorm);

class Qwen2AttentionImpl : public torch::nn::Module {
 public:
  explicit Qwen2AttentionImpl(const Qwen2Config& c);
  // x [B, T, d]; cos/sin [B, 1, T, hd]; mask [B, T, S] bool (true = may attend) with S = past + T.
  // past_k/past_v [B, kvH, P, hd] or undefined. Returns the output [B, T, d]; writes the
  // layer's full keys/values [B, kvH, S, hd] to *k_out/*v_out when given.
  // With `blocks` the mask is that block layout's instead (block_attention.hpp; `mask` unused,
  // past required, no k_out/v_out).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& cos, const torch::Tensor& sin,
                        const torch::Tensor& mask, const torch::Tensor& past_k, const torch::Tensor& past_v,
                        torch::Tensor* k_out, torch::Tensor* v_out, const BlockLayout* blocks = nullptr);
  LoraLinear q_proj{nullptr}, k_proj{nullptr}, v_proj{nullptr}, o_proj{nullptr};
  int64_t heads, kv_heads, head_dim;
};
TORCH_MODULE(Qwen2Attention);

class Qwen2MLPImpl : public torch::nn::Module {
 public:
  explicit Qwen2MLPImpl(const Qwen2Config& c);
  torch::Tensor forward(const torch::Tensor& x);  // down(silu(gate(x)) · up(x))
  LoraLinear gate_proj{nullptr}, up_proj{nullptr}, down_proj{nullptr};  // no adapters here; LoraLinear for its init
};
TORCH_MODULE(Qwen2MLP);

class Qwen2DecoderLayerImpl : public torch::nn::Module {
 public:
  explicit Qwen2DecoderLayerImpl(const Qwen2Config& c);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& cos, const torch::Tensor& sin,
                        const torch::Tensor& mask, const torch::Tensor& past_k, const torch::Tensor& past_v,
                        torch::Tensor* k_out, torch::Tensor* v_out, const BlockLayout* blocks = nullptr);
  Qwen2Attention self_attn{nullptr};
  Qwen2MLP mlp{nullptr};
  Qwen2RMSNorm input_layernorm{nullptr}, post_attention_layernorm{nullptr};
};
TORCH_MODULE(Qwen2DecoderLayer);

class Qwen2ModelImpl : public torch::nn::Module {
 public:
  explicit Qwen2ModelImpl(const Qwen2Config& c);
  // inputs_embeds [B, T, d], position_ids [B, T] int64, mask [B, T, past + T] bool.
  // Returns the final-normed hidden states [B, T, d]; fills *present with the keys/values of
  // past + these tokens when given.
  torch::Tensor forward(const torch::Tensor& inputs_embeds, const torch::Tensor& position_ids,
                        const torch::Tensor& mask, const KVCache* past = nullptr, KVCache* present = nullptr);
  // The same after the cached prefix `past`, rows laid out as `blocks` says (the LM fast path):
  // inputs_embeds [B, R, d] with R = blocks.row_length().
  torch::Tensor forward_blocks(const torch::Tensor& inputs_embeds, const torch::Tensor& position_ids,
                               const BlockLayout& blocks, const KVCache& past);
  torch::nn::Embedding embed_tokens{nullptr};
  torch::nn::ModuleList layers{nullptr};
  Qwen2RMSNorm norm{nullptr};
  std::vector<Qwen2DecoderLayer> layer_list;  // typed view of `layers`
  Qwen2Config config;
};
TORCH_MODULE(Qwen2Model);

class Qwen2ForCausalLMImpl : public torch::nn::Module {
 public:
  explicit Qwen2ForCausalLMImpl(const Qwen2Config& c);
  // Token ids [B, T] → embeddings [B, T, d].
  torch::Tensor embed(const torch::Tensor& ids);
  // Hidden states [..., d] → logits [..., V] (all rows of the LM head).
  torch::Tensor logits(const torch::Tensor& hidden);
  // Logits of selected vocabulary rows only: hidden [..., d], token_ids [K] → [..., K].
  torch::Tensor logits_for(const torch::Tensor& hidden, const torch::Tensor& token_ids);
  // The LM head matrix [V, d] (the embedding matrix when tied).
  torch::Tensor lm_head_weight() const;
  // Plain causal forward over ids [B, T] (positions 0..T-1) → logits [B, T, V].
  torch::Tensor forward_ids(const torch::Tensor& ids);
  // Every q/k/v/o projection, in layer order (for LoRA).
  std::vector<std::pair<std::string, LoraLinear>> attention_projections();

  Qwen2Model model{nullptr};
  LoraLinear lm_head{nullptr};  // null when tie_word_embeddings
  Qwen2Config config;
};
TORCH_MODULE(Qwen2ForCausalLM);

// Causal mask for T new tokens after P cached ones, every row alike: [B, T, P + T] bool.
torch::Tensor causal_mask(int64_t batch, int64_t new_tokens, int64_t past_tokens = 0);

// Matrix-multiply FLOPs of one token through the decoder stack (linear layers only, no LM
// head, no attention scores): 2 · (number of linear weights).
// A copy of `src` (same config, eval mode, no gradients) with every parameter converted to
// `dtype` once — e.g. kBFloat16 for bf16 inference without autocast.
Qwen2ForCausalLM cast_decoder(Qwen2ForCausalLM src, torch::ScalarType dtype);
double decoder_linear_flops_per_token(const Qwen2Config& c);

}  // namespace nova::model
