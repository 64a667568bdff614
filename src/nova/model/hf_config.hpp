#pragma once
// Hugging Face config.json of a Qwen2-family decoder (model_type "qwen2") or a Llama-family one
// (model_type "llama": the same decoder without q/k/v bias, Llama-3's RoPE frequency scaling):
// what the decoder needs to build itself, validated field by field with one-line errors that
// name the field.
#include <optional>
#include <string>

namespace nova {

// rope_scaling of type "llama3" (Llama-3.1/3.2): RoPE frequencies whose wavelength exceeds
// original_max_position_embeddings / low_freq_factor are divided by `factor`, those shorter than
// .../ high_freq_factor kept, and the band between interpolated smoothly (model/rope_frequencies.hpp).
struct RopeScaling {
  std::string type = "llama3";
  double factor = 8.0;
  double low_freq_factor = 1.0;
  double high_freq_factor = 4.0;
  int original_max_position_embeddings = 8192;
};

struct Qwen2Config {
  std::string model_type = "qwen2";  // "qwen2" | "llama" (written back into config.json)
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
};

// Reads and validates config.json. Required: vocab_size, hidden_size, intermediate_size,
// num_hidden_layers, num_attention_heads (positive integers). Optional with Hugging Face's
// Qwen2Config defaults: num_key_value_heads (= num_attention_heads), head_dim
// (= hidden_size / num_attention_heads, which must then divide), rope_theta (1e4 in HF's class;
// Qwen2.5 files always give 1e6), rms_norm_eps (1e-6), tie_word_embeddings (false: HF's Qwen2
// default when the field is absent), max_position_embeddings (32768), torch_dtype, attention_bias
// (true; Llama: false). model_type, when present, must be "qwen2" or "llama" (Llama: mlp_bias
// must be false, tie_word_embeddings defaults to false, rope_theta to 1e4 as HF's LlamaConfig);
// hidden_act, when present, "silu"; rope_scaling absent, null, or of type "llama3" with factor,
// low_freq_factor, high_freq_factor, original_max_position_embeddings. Throws nova::Error
// "path: field 'x': ..." otherwise.
Qwen2Config read_qwen2_config(const std::string& config_json_path);

// Parses config.json text (the same rules); `where` names it in errors.
Qwen2Config parse_qwen2_config(const std::string& json_text, const std::string& where);

// Throws nova::Error "where: ..." when the values are inconsistent (non-positive sizes, heads not
// dividing, odd head_dim for RoPE, non-positive θ or ε, unknown dtype) or when the fp32
// parameters would not fit the machine's physical memory (checked before anything is allocated).
void validate_qwen2_config(const Qwen2Config& c, const std::string& where);

// Parameters of the decoder the config describes (embeddings, LM head when untied, every layer).
double qwen2_parameter_count(const Qwen2Config& c);

// HF-style config.json with the config's model_type and architectures (Qwen2ForCausalLM or
// LlamaForCausalLM) (atomic).
void write_qwen2_config(const std::string& path, const Qwen2Config&);
std::string qwen2_config_json(const Qwen2Config&);  // the text write_qwen2_config writes

}  // namespace nova
