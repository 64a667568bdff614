#pragma once
// Hugging Face config.json of a Qwen2-family decoder (model_type "qwen2"), a Llama-family one
// (model_type "llama": the same decoder without q/k/v bias, Llama-3's RoPE frequency scaling) or
// a Phi-3-family one (model_type "phi3": no bias, untied head, LongRoPE; its checkpoints store
// q/k/v and gate/up fused, model/fused_projections.hpp): what the decoder needs to build itself,
// validated field by field with one-line errors that name the field.
#include <optional>
#include <string>
#include <vector>

namespace nova {

// rope_scaling (model/rotary_embedding.hpp applies it).
// "llama3" (Llama-3.1/3.2): RoPE frequencies whose wavelength exceeds
// original_max_position_embeddings / low_freq_factor are divided by `factor`, those shorter than
// .../ high_freq_factor kept, and the band between interpolated smoothly.
// "longrope" (Phi-3 / Phi-3.5): frequency i is divided by short_factor[i] while a call's positions
// stay within original_max_position_embeddings, by long_factor[i] beyond, and cos/sin are scaled
// by the attention factor (attention_factor when given, else sqrt(1 + ln(factor) / ln(original))
// with factor = max_position_embeddings / original, 1 when factor <= 1).
struct RopeScaling {
  std::string type = "llama3";     // "llama3" | "longrope"
  double factor = 8.0;             // llama3: slow-down of long wavelengths; longrope: context extension
  double low_freq_factor = 1.0;    // llama3 only
  double high_freq_factor = 4.0;   // llama3 only
  int original_max_position_embeddings = 8192;  // the pretraining context [tokens]
  std::vector<double> short_factor, long_factor;  // longrope: one per rotary pair (head_dim / 2)
  std::optional<double> attention_factor;         // longrope: as given in rope_scaling
};

// LongRoPE's cos/sin multiplier (see above).
double longrope_attention_factor(const RopeScaling& s);

// A longrope scaling for a phi3 config (factor = max_positions / original).
RopeScaling longrope_scaling(std::vector<double> short_factor, std::vector<double> long_factor, int original,
                             int max_positions);

struct Qwen2Config {
  std::string model_type = "qwen2";  // "qwen2" | "llama" | "phi3" (written back into config.json)
  int vocab_size = 0;              // rows of the token embedding / LM head
  int hidden_size = 0;             // d_model
  int intermediate_size = 0;       // SwiGLU MLP width
  int num_hidden_layers = 0;
  int num_attention_heads = 0;
  int num_key_value_heads = 0;     // grouped-query attention: divides num_attention_heads
  int head_dim = 0;                // hidden_size / num_attention_heads unless given
  double rope_theta = 1e6;         // RoPE base θ
  double rms_norm_eps = 1e-6;
  bool tie_word_embeddings = true;  // LM head shares the embedding matrix
  int max_position_embeddings = 32768;
  std::string torch_dtype = "float32";  // "float32" | "bfloat16" | "float16": how weights are stored
  bool attention_bias = true;      // q/k/v bias (Qwen2; Llama: none); o_proj never has one
  std::optional<RopeScaling> rope_scaling;  // none: plain RoPE
  // phi3 only, kept to be written back: attention is over the whole sequence, which equals the
  // window's for sequences shorter than it (nova's prompts are a few hundred tokens).
  std::optional<int> sliding_window;
};

// Reads and validates config.json. Required: vocab_size, hidden_size, intermediate_size,
// num_hidden_layers, num_attention_heads (positive integers). Optional with Hugging Face's
// Qwen2Config defaults: num_key_value_heads (= num_attention_heads), head_dim
// (= hidden_size / num_attention_heads, which must then divide), rope_theta (1e4 in HF's class;
// Qwen2.5 files always give 1e6), rms_norm_eps (1e-6), tie_word_embeddings (false: HF's Qwen2
// default when the field is absent), max_position_embeddings (32768), torch_dtype, attention_bias
// (true; Llama: false). model_type, when present, must be "qwen2", "llama" or "phi3" (Llama:
// mlp_bias must be false, tie_word_embeddings defaults to false, rope_theta to 1e4 as HF's
// LlamaConfig; Phi-3 as HF's Phi3Config: no bias (attention_bias true is refused),
// rms_norm_eps 1e-5, max_position_embeddings 4096, original_max_position_embeddings 4096,
// partial_rotary_factor must be 1, sliding_window null or a positive integer); hidden_act, when
// present, "silu"; rope_scaling absent, null, of type "llama3" with factor, low_freq_factor,
// high_freq_factor, original_max_position_embeddings, or (phi3 only) of type "longrope" (or its
// older name "su") with short_factor and long_factor of head_dim / 2 positive numbers each and an
// optional attention_factor. Throws nova::Error "path: field 'x': ..." otherwise.
Qwen2Config read_qwen2_config(const std::string& config_json_path);

// Parses config.json text (the same rules); `where` names it in errors.
Qwen2Config parse_qwen2_config(const std::string& json_text, const std::string& where);

// Throws nova::Error "where: ..." when the values are inconsistent (non-positive sizes, heads not
// dividing, odd head_dim for RoPE, non-positive θ or ε, unknown dtype) or when the fp32
// parameters would not fit the machine's physical memory (checked before anything is allocated).
void validate_qwen2_config(const Qwen2Config& c, const std::string& where);

// Parameters of the decoder the config describes (embeddings, LM head when untied, every layer).
double qwen2_parameter_count(const Qwen2Config& c);

// HF-style config.json with the config's model_type and architectures (Qwen2ForCausalLM,
// LlamaForCausalLM or Phi3ForCausalLM) (atomic); it parses back to the same config.
void write_qwen2_config(const std::string& path, const Qwen2Config&);
std::string qwen2_config_json(const Qwen2Config&);  // the text write_qwen2_config writes

}  // namespace nova
