#pragma once
// LoRA adapters on the attention projections of a Qwen2 model, saved and loaded the way PEFT
// does: DIR/adapter_config.json (peft_type LORA, r, lora_alpha, lora_dropout, target_modules) and
// DIR/adapter_model.safetensors with keys
//   base_model.model.model.layers.N.self_attn.{q,k,v,o}_proj.lora_{A,B}.weight
// (Phi-3: {qkv,o}_proj, the qkv_proj adapter split into nova's q/k/v on load and fused on save;
// a phi3 model's q/k/v adapters must then share lora_A, so LoRA training of a phi3 base, whose
// default targets are q/k/v/o, is refused at attach_lora),
// plus, when the embeddings were trained too (docs/design.md §1.4), base_model.model.model.embed_tokens.weight
// and base_model.model.lm_head.weight.
#include <string>
#include <vector>

#include "nova/model/qwen2_model.hpp"

namespace nova::model {

inline constexpr const char* kPeftPrefix = "base_model.model.";

// The attention projections a family's PEFT adapters target: q_proj, k_proj, v_proj, o_proj
// (Qwen2, Llama); qkv_proj, o_proj (Phi-3, whose one qkv_proj adapter nova holds as q/k/v
// adapters sharing lora_A — exact, fused_projections.hpp). Other names are refused.
std::vector<std::string> peft_attention_targets(const Qwen2Config& c);

struct LoraConfig {
  LoraSettings settings;  // r, alpha, dropout
  std::vector<std::string> target_modules = {"q_proj", "k_proj", "v_proj", "o_proj"};
  bool save_embeddings = false;  // also store embed_tokens (and an untied lm_head)
  std::string base_model_name_or_path;
};

// Attaches fresh adapters (B = 0, so logits are unchanged) to every targeted projection.
void attach_lora(Qwen2ForCausalLM& model, const LoraConfig& cfg);
void merge_lora(Qwen2ForCausalLM& model);
void unmerge_lora(Qwen2ForCausalLM& model);
// Parameter names of the adapters (model-relative, e.g. "model.layers.0.self_attn.q_proj.lora_A.weight").
std::vector<std::string> lora_parameter_names(Qwen2ForCausalLM& model);

// Writes adapter_config.json + adapter_model.safetensors (f32) into dir (created). A merged
// adapter is saved with its own A/B (the model stays merged).
void save_lora_adapter(Qwen2ForCausalLM& model, const LoraConfig& cfg, const std::string& dir);
// Reads adapter_config.json, attaches adapters of that shape and loads their weights (and the
// embeddings when the file has them). Errors name the file and the field or tensor.
LoraConfig load_lora_adapter(Qwen2ForCausalLM& model, const std::string& dir);

}  // namespace nova::model
