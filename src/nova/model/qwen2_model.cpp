#include "nova/model/qwen2_model.hpp"

#include <cmath>
#include <limits>

#include "nova/core/error.hpp"
#include "nova/model/parameter_init.hpp"

namespace nova::model {
namespace F = torch::nn::functional;

namespace {

void validate(const Qwen2Config& c) {
  auto positive = [](int v, const char* name) {
    if (v <= 0) throw Error(std::string("qwen2 config: ") + name + " must be positive, got " + std::to_string(v));
  };
  positive(c.vocab_size, "vocab_size");
  positive(c.hidden_size, "hidden_size");
  positive(c.intermediate_size, "intermediate_size");
  positive(c.num_hidden_layers, "num_hidden_layers");
  positive(c.num_attention_heads, "num_attention_heads");
  positive(c.num_key_value_heads, "num_key_value_heads");
  positive(c.head_dim, "head_dim");
  if (c.num_attention_heads % c.num_key_value_heads != 0)
    throw Error("qwen2 config: num_attention_heads (" + std::to_string(c.num_attention_heads) +
                ") is not a multiple of num_key_value_heads (" + std::to_string(c.num_key_value_heads) + ")");
  if (c.head_dim % 2 != 0) throw Error("qwen2 config: head_dim must be even for rotary embeddings");
}

// [.., hd] → [-x2, x1] (the rotate-half convention of the HF implementation).
torch::Tensor rotate_half(const torch::Tensor& x) {
  const int64_t h = x.size(-1) / 2;
  return torch::cat({-x.narrow(-1, h, h), x.narrow(-1, 0, h)}, -1);
}

}  // namespace

KVCache KVCache::index_select(const torch::Tensor& index) const {
  KVCache out;
  for (size_t l = 0; l < key.size(); ++l) {
    out.key.push_back(key[l].index_select(0, index));
    out.value.push_back(value[l].index_select(0, index));
  }
  return out;
}

Qwen2RMSNormImpl::Qwen2RMSNormImpl(int64_t dim, double eps) : eps_(eps) {
  weight = register_parameter("weight", torch::ones({dim}));
}

torch::Tensor Qwen2RMSNormImpl::forward(const torch::Tensor& x) {
  const auto in_type = x.scalar_type();
  torch::Tensor h = x.to(torch::kFloat32);
  h = h * torch::rsqrt(h.pow(2).mean(-1, true) + eps_);
  return weight * h.to(in_type);
}

Qwen2AttentionImpl::Qwen2AttentionImpl(const Qwen2Config& c)
    : heads(c.num_attention_heads), kv_heads(c.num_key_value_heads), head_dim(c.head_dim) {
  const int64_t d = c.hidden_size;
  q_proj = register_module("q_proj", LoraLinear(d, heads * head_dim, c.attention_bias));
  k_proj = register_module("k_proj", LoraLinear(d, kv_heads * head_dim, c.attention_bias));
  v_proj = register_module("v_proj", LoraLinear(d, kv_heads * head_dim, c.attention_bias));
  o_proj = register_module("o_proj", LoraLinear(heads * head_dim, d, false));
}

torch::Tensor Qwen2AttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& cos, const torch::Tensor& sin,
                                          const torch::Tensor& mask, const torch::Tensor& past_k,
                                          const torch::Tensor& past_v, torch::Tensor* k_out, torch::Tensor* v_out,
                                          const BlockLayout* blocks) {
  const int64_t B = x.size(0), T = x.size(1);
  auto q = q_proj->forward(x).view({B, T, heads, head_dim}).transpose(1, 2);     // [B, H, T, hd]
  auto k = k_proj->forward(x).view({B, T, kv_heads, head_dim}).transpose(1, 2);  // [B, kvH, T, hd]
  auto v = v_proj->forward(x).view({B, T, kv_heads, head_dim}).transpose(1, 2);
  // Rotary embedding in the activations' dtype (HF casts cos/sin to it).
  auto c = cos.to(q.scalar_type()), s = sin.to(q.scalar_type());
  q = q * c + rotate_half(q) * s;
  k = k * c + rotate_half(k) * s;
  if (blocks) {
    NOVA_ASSERT(past_k.defined() && !k_out && !v_out);
    auto out = block_attention(q, k, v, past_k, past_v, *blocks);  // [B, H, T, hd]
    return o_proj->forward(out.transpose(1, 2).reshape({B, T, heads * head_dim}));
  }
  if (past_k.defined()) {
    k = torch::cat({past_k.to(k.scalar_type()), k}, 2);
    v = torch::cat({past_v.to(v.scalar_type()), v}, 2);
  }
  if (k_out) *k_out = k;
  if (v_out) *v_out = v;
  const int64_t S = k.size(2), group = heads / kv_heads;
  // Grouped-query attention without repeating K/V: the `group` query heads that share one KV
  // head are stacked along the query axis. q [B, kvH, group·T, hd] · kᵀ → [B, kvH, group·T, S].
  auto qg = q.reshape({B, kv_heads, group * T, head_dim});
  auto scores = torch::matmul(qg, k.transpose(2, 3)) * (1.0 / std::sqrt(double(head_dim)));
  scores = scores.view({B, kv_heads, group, T, S});
  scores = scores.masked_fill(mask.logical_not().reshape({B, 1, 1, T, S}), -std::numeric_limits<float>::infinity());
  // Softmax in f32 as HF does, then back to the value dtype.
  auto probs = torch::softmax(scores, -1, torch::kFloat32).to(v.scalar_type()).view({B, kv_heads, group * T, S});
  auto out = torch::matmul(probs, v).view({B, heads, T, head_dim});  // [B, H, T, hd]
  out = out.transpose(1, 2).reshape({B, T, heads * head_dim});
  return o_proj->forward(out);
}

Qwen2MLPImpl::Qwen2MLPImpl(const Qwen2Config& c) {
  // LoraLinear, not torch::nn::Linear: the same init, which SkipParameterInit can skip.
  auto lin = [](int64_t i, int64_t o) { return LoraLinear(i, o, false); };
  gate_proj = register_module("gate_proj", lin(c.hidden_size, c.intermediate_size));
  up_proj = register_module("up_proj", lin(c.hidden_size, c.intermediate_size));
  down_proj = register_module("down_proj", lin(c.intermediate_size, c.hidden_size));
}

torch::Tensor Qwen2MLPImpl::forward(const torch::Tensor& x) {
  return down_proj->forward(F::silu(gate_proj->forward(x)) * up_proj->forward(x));
}

Qwen2DecoderLayerImpl::Qwen2DecoderLayerImpl(const Qwen2Config& c) {
  self_attn = register_module("self_attn", Qwen2Attention(c));
  mlp = register_module("mlp", Qwen2MLP(c));
  input_layernorm = register_module("input_layernorm", Qwen2RMSNorm(c.hidden_size, c.rms_norm_eps));
  post_attention_layernorm = register_module("post_attention_layernorm", Qwen2RMSNorm(c.hidden_size, c.rms_norm_eps));
}

torch::Tensor Qwen2DecoderLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& cos,
                                             const torch::Tensor& sin, const torch::Tensor& mask,
                                             const torch::Tensor& past_k, const torch::Tensor& past_v,
                                             torch::Tensor* k_out, torch::Tensor* v_out, const BlockLayout* blocks) {
  auto h = x + self_attn->forward(input_layernorm->forward(x), cos, sin, mask, past_k, past_v, k_out, v_out, blocks);
  return h + mlp->forward(post_attention_layernorm->forward(h));
}

Qwen2ModelImpl::Qwen2ModelImpl(const Qwen2Config& c) : config(c) {
  validate(c);
  torch::nn::EmbeddingOptions embedding(c.vocab_size, c.hidden_size);
  if (parameter_init_skipped()) embedding._weight(torch::empty({c.vocab_size, c.hidden_size}));  // no normal_ draw
  embed_tokens = register_module("embed_tokens", torch::nn::Embedding(embedding));
  layers = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < c.num_hidden_layers; ++i) {
    layer_list.push_back(Qwen2DecoderLayer(c));
    layers->push_back(layer_list.back());
  }
  norm = register_module("norm", Qwen2RMSNorm(c.hidden_size, c.rms_norm_eps));
}

torch::Tensor Qwen2ModelImpl::forward(const torch::Tensor& inputs_embeds, const torch::Tensor& position_ids,
                                      const torch::Tensor& mask, const KVCache* past, KVCache* present) {
  const int64_t B = inputs_embeds.size(0), T = inputs_embeds.size(1);
  const int64_t P = past ? past->length() : 0;
  NOVA_ASSERT(position_ids.size(0) == B && position_ids.size(1) == T);
  NOVA_ASSERT(mask.size(0) == B && mask.size(1) == T && mask.size(2) == P + T);
  if (past) NOVA_ASSERT(past->key.size() == layer_list.size() && past->key[0].size(0) == B);
  auto [cos, sin] = rotary_cos_sin(position_ids, config.head_dim, config.rope_theta, config.rope_scaling);
  if (present) {
    present->key.assign(layer_list.size(), {});
    present->value.assign(layer_list.size(), {});
  }
  torch::Tensor h = inputs_embeds;
  for (size_t l = 0; l < layer_list.size(); ++l) {
    torch::Tensor pk = past ? past->key[l] : torch::Tensor(), pv = past ? past->value[l] : torch::Tensor();
    h = layer_list[l]->forward(h, cos, sin, mask, pk, pv, present ? &present->key[l] : nullptr,
                               present ? &present->value[l] : nullptr);
  }
  return norm->forward(h);
}

torch::Tensor Qwen2ModelImpl::forward_blocks(const torch::Tensor& inputs_embeds, const torch::Tensor& position_ids,
                                             const BlockLayout& blocks, const KVCache& past) {
  NOVA_ASSERT(inputs_embeds.size(1) == blocks.row_length() && past.key.size() == layer_list.size());
  auto [cos, sin] = rotary_cos_sin(position_ids, config.head_dim, config.rope_theta, config.rope_scaling);
  torch::Tensor h = inputs_embeds;
  for (size_t l = 0; l < layer_list.size(); ++l)
    h = layer_list[l]->forward(h, cos, sin, {}, past.key[l], past.value[l], nullptr, nullptr, &blocks);
  return norm->forward(h);
}

Qwen2ForCausalLMImpl::Qwen2ForCausalLMImpl(const Qwen2Config& c) : config(c) {
  model = register_module("model", Qwen2Model(c));
  if (!c.tie_word_embeddings)
    lm_head = register_module("lm_head", LoraLinear(c.hidden_size, c.vocab_size, false));
}

torch::Tensor Qwen2ForCausalLMImpl::embed(const torch::Tensor& ids) { return model->embed_tokens->forward(ids); }

torch::Tensor Qwen2ForCausalLMImpl::lm_head_weight() const {
  return lm_head ? lm_head->weight : model->embed_tokens->weight;
}

torch::Tensor Qwen2ForCausalLMImpl::logits(const torch::Tensor& hidden) {
  return F::linear(hidden, lm_head_weight());
}

torch::Tensor Qwen2ForCausalLMImpl::logits_for(const torch::Tensor& hidden, const torch::Tensor& token_ids) {
  return F::linear(hidden, lm_head_weight().index_select(0, token_ids));
}

torch::Tensor Qwen2ForCausalLMImpl::forward_ids(const torch::Tensor& ids) {
  const int64_t B = ids.size(0), T = ids.size(1);
  auto pos = torch::arange(T, torch::kInt64).unsqueeze(0).expand({B, T});
  return logits(model->forward(embed(ids), pos, causal_mask(B, T)));
}

std::vector<std::pair<std::string, LoraLinear>> Qwen2ForCausalLMImpl::attention_projections() {
  std::vector<std::pair<std::string, LoraLinear>> out;
  for (size_t l = 0; l < model->layer_list.size(); ++l) {
    auto& a = model->layer_list[l]->self_attn;
    const std::string p = "model.layers." + std::to_string(l) + ".self_attn.";
    out.emplace_back(p + "q_proj", a->q_proj);
    out.emplace_back(p + "k_proj", a->k_proj);
    out.emplace_back(p + "v_proj", a->v_proj);
    out.emplace_back(p + "o_proj", a->o_proj);
  }
  return out;
}

torch::Tensor causal_mask(int64_t batch, int64_t new_tokens, int64_t past_tokens) {
  // Row t may see cached positions and new positions ≤ t.
  auto cols = torch::arange(past_tokens + new_tokens, torch::kInt64).unsqueeze(0);
  auto rows = torch::arange(new_tokens, torch::kInt64).unsqueeze(1) + past_tokens;
  return (cols <= rows).unsqueeze(0).expand({batch, new_tokens, past_tokens + new_tokens});
}

Qwen2ForCausalLM cast_decoder(Qwen2ForCausalLM src, torch::ScalarType dtype) {
  // An unmerged adapter would be lost: the copy has plain projections (merged ones are already
  // folded into the weights, so their lora_* tensors are not needed).
  for (auto& [path, lin] : src->attention_projections())
    if (lin->has_lora() && !lin->merged()) throw Error("cast_decoder: " + path + " has an unmerged LoRA adapter");
  torch::NoGradGuard no_grad;
  Qwen2ForCausalLM dst = [&] {
    SkipParameterInit every_parameter_is_replaced_below;
    return Qwen2ForCausalLM(src->config);
  }();
  const auto from = src->named_parameters(true);
  for (auto& item : dst->named_parameters(true)) {
    const torch::Tensor* s = from.find(item.key());
    NOVA_ASSERT(s != nullptr);
    item.value().set_data(s->detach().to(dtype).contiguous());
    item.value().set_requires_grad(false);
  }
  dst->eval();
  return dst;
}

double decoder_linear_flops_per_token(const Qwen2Config& c) {
  const double d = c.hidden_size, hd = c.head_dim, H = c.num_attention_heads, kvH = c.num_key_value_heads;
  const double attn = d * H * hd * 2 + d * kvH * hd * 2;  // q, o ; k, v
  const double mlp = 3.0 * d * c.intermediate_size;
  return 2.0 * c.num_hidden_layers * (attn + mlp);
}

}  // namespace nova::model
