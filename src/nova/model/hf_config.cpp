#include "nova/model/hf_config.hpp"

#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"

namespace nova {

namespace {

// Upper bounds that no real decoder reaches; they keep a hostile file from asking for
// absurd allocations (vocab 2^31 × hidden 2^20 floats) before anything else fails.
constexpr int64_t kMaxVocab = 10'000'000;
constexpr int64_t kMaxWidth = 1 << 20;
constexpr int64_t kMaxLayers = 10'000;
constexpr int64_t kMaxPositions = 1 << 24;

int read_int_field(const Json& j, const char* name, int64_t lo, int64_t hi, const std::string& where) {
  const int64_t v = json_int(require_member(j, name, where), where, name);
  if (v < lo || v > hi)
    throw Error(where + ": field '" + name + "': " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
                std::to_string(hi) + "]");
  return static_cast<int>(v);
}

int optional_int_field(const Json& j, const char* name, int fallback, int64_t lo, int64_t hi, const std::string& where) {
  auto it = j.find(name);
  if (it == j.end() || it->is_null()) return fallback;
  return read_int_field(j, name, lo, hi, where);
}

double optional_positive_number(const Json& j, const char* name, double fallback, const std::string& where) {
  auto it = j.find(name);
  if (it == j.end() || it->is_null()) return fallback;
  const double v = json_number(*it, where, name);
  if (!(v > 0)) throw Error(where + ": field '" + std::string(name) + "': must be > 0, got " + it->dump());
  return v;
}

bool optional_bool_field(const Json& j, const char* name, bool fallback, const std::string& where) {
  auto it = j.find(name);
  if (it == j.end()) return fallback;
  return json_bool(*it, where, name);
}

bool known_dtype(const std::string& s) { return s == "float32" || s == "bfloat16" || s == "float16"; }

}  // namespace

void validate_qwen2_config(const Qwen2Config& c, const std::string& where) {
  auto bad = [&](const std::string& msg) { return Error(where + ": " + msg); };
  if (c.vocab_size <= 0 || c.hidden_size <= 0 || c.intermediate_size <= 0 || c.num_hidden_layers <= 0 ||
      c.num_attention_heads <= 0 || c.num_key_value_heads <= 0 || c.head_dim <= 0 || c.max_position_embeddings <= 0)
    throw bad("sizes, layer and head counts must be positive");
  if (c.vocab_size > kMaxVocab || c.hidden_size > kMaxWidth || c.intermediate_size > kMaxWidth ||
      c.num_hidden_layers > kMaxLayers || c.num_attention_heads > kMaxWidth || c.head_dim > kMaxWidth)
    throw bad("a size is beyond what any decoder uses (vocab <= " + std::to_string(kMaxVocab) + ", widths <= " +
              std::to_string(kMaxWidth) + ", layers <= " + std::to_string(kMaxLayers) + ")");
  if (c.num_attention_heads % c.num_key_value_heads != 0)
    throw bad("field 'num_key_value_heads': " + std::to_string(c.num_key_value_heads) + " does not divide num_attention_heads " +
              std::to_string(c.num_attention_heads));
  if (c.head_dim % 2 != 0) throw bad("field 'head_dim': " + std::to_string(c.head_dim) + " must be even for RoPE");
  if (!(c.rope_theta > 0)) throw bad("field 'rope_theta': must be > 0");
  if (!(c.rms_norm_eps > 0)) throw bad("field 'rms_norm_eps': must be > 0");
  if (c.rope_scaling && c.rope_scaling->type == "longrope") {
    // One factor per rotary pair; a shape override that changes head_dim must resize the lists.
    for (const auto& [key, list] : {std::pair<const char*, const std::vector<double>*>{"short_factor", &c.rope_scaling->short_factor},
                                    {"long_factor", &c.rope_scaling->long_factor}})
      if (list->size() != size_t(c.head_dim / 2))
        throw bad(std::string("field 'rope_scaling.") + key + "': " + std::to_string(list->size()) +
                  " values, expected head_dim / 2 = " + std::to_string(c.head_dim / 2));
    if (c.rope_scaling->original_max_position_embeddings <= 0)
      throw bad("field 'original_max_position_embeddings': must be positive");
  }
  if (!known_dtype(c.torch_dtype))
    throw bad("field 'torch_dtype': '" + c.torch_dtype + "' is not one of float32, bfloat16, float16");
  // The decoder is built in fp32 before any weight is read: refuse, before allocating, a shape
  // whose parameters would not fit this machine's memory (a hostile or mistyped config.json).
  const double bytes = 4.0 * qwen2_parameter_count(c);
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > memory) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the decoder would need %.1f GB for its fp32 parameters, more than the %.1f GB of "
                  "memory of this machine", bytes / 1e9, memory / 1e9);
    throw bad(buf);
  }
}

double qwen2_parameter_count(const Qwen2Config& c) {
  const double d = c.hidden_size, q = double(c.num_attention_heads) * c.head_dim,
               kv = double(c.num_key_value_heads) * c.head_dim, V = c.vocab_size;
  const double attention = d * q + 2 * d * kv + q * d + (c.attention_bias ? q + 2 * kv : 0);
  const double layer = attention + 3.0 * d * c.intermediate_size + 2 * d;
  return V * d * (c.tie_word_embeddings ? 1 : 2) + c.num_hidden_layers * layer + d;
}

double longrope_attention_factor(const RopeScaling& s) {
  if (s.attention_factor) return *s.attention_factor;
  if (s.factor <= 1.0) return 1.0;
  return std::sqrt(1.0 + std::log(s.factor) / std::log(double(s.original_max_position_embeddings)));
}

RopeScaling longrope_scaling(std::vector<double> short_factor, std::vector<double> long_factor, int original,
                             int max_positions) {
  RopeScaling s;
  s.type = "longrope";
  s.original_max_position_embeddings = original;
  s.factor = double(max_positions) / double(original);
  s.low_freq_factor = s.high_freq_factor = 0;  // not a longrope parameter
  s.short_factor = std::move(short_factor);
  s.long_factor = std::move(long_factor);
  return s;
}

namespace {

// rope_scaling of type "llama3": {factor, low_freq_factor, high_freq_factor,
// original_max_position_embeddings}, all required.
RopeScaling parse_llama3_scaling(const Json& r, const std::string& where) {
  RopeScaling s;
  s.factor = optional_positive_number(r, "factor", 0, where);
  s.low_freq_factor = optional_positive_number(r, "low_freq_factor", 0, where);
  s.high_freq_factor = optional_positive_number(r, "high_freq_factor", 0, where);
  s.original_max_position_embeddings = optional_int_field(r, "original_max_position_embeddings", 0, 1, kMaxPositions, where);
  for (const char* k : {"factor", "low_freq_factor", "high_freq_factor", "original_max_position_embeddings"})
    if (!r.contains(k)) throw Error(where + ": field 'rope_scaling." + k + "': missing (llama3 needs it)");
  if (!(s.high_freq_factor > s.low_freq_factor))
    throw Error(where + ": field 'rope_scaling.high_freq_factor': must exceed low_freq_factor");
  return s;
}

// One of longrope's per-pair factor lists: head_dim / 2 positive numbers.
std::vector<double> read_factor_list(const Json& r, const char* key, int pairs, const std::string& where) {
  const std::string field = std::string("rope_scaling.") + key;
  auto it = r.find(key);
  if (it == r.end()) throw Error(where + ": field '" + field + "': missing (longrope needs it)");
  if (!it->is_array()) throw Error(where + ": field '" + field + "': expected an array, got " + json_type_name(*it));
  if (it->size() != size_t(pairs))
    throw Error(where + ": field '" + field + "': " + std::to_string(it->size()) +
                " values, expected head_dim / 2 = " + std::to_string(pairs));
  std::vector<double> out;
  for (size_t i = 0; i < it->size(); ++i) {
    const double v = json_number((*it)[i], where, field + "[" + std::to_string(i) + "]");
    if (!(v > 0)) throw Error(where + ": field '" + field + "[" + std::to_string(i) + "]': must be > 0, got " + (*it)[i].dump());
    out.push_back(v);
  }
  return out;
}

// rope_scaling of type "longrope" for a phi3 config `j` (c: its sizes, already read). As HF's
// Phi3Config: original_max_position_embeddings is a top-level field, and the context extension
// `factor` is max_position_embeddings / original (rope_scaling.factor, if any, is not used).
RopeScaling parse_longrope_scaling(const Json& r, const Json& j, const Qwen2Config& c, const std::string& where) {
  const int original = optional_int_field(j, "original_max_position_embeddings", 4096, 1, kMaxPositions, where);
  RopeScaling s = longrope_scaling(read_factor_list(r, "short_factor", c.head_dim / 2, where),
                                   read_factor_list(r, "long_factor", c.head_dim / 2, where), original,
                                   c.max_position_embeddings);
  if (auto it = r.find("attention_factor"); it != r.end() && !it->is_null())
    s.attention_factor = optional_positive_number(r, "attention_factor", 1.0, where);
  return s;
}

// rope_scaling: "rope_type" (or the older "type") names the kind; llama3 for any family, longrope
// (and its older name "su") for phi3; other types are refused by name.
RopeScaling parse_rope_scaling(const Json& r, const Json& j, const Qwen2Config& c, const std::string& where) {
  if (!r.is_object()) throw Error(where + ": field 'rope_scaling': expected an object or null, got " + json_type_name(r));
  std::string type;
  if (auto t = r.find("rope_type"); t != r.end()) type = json_string(*t, where, "rope_scaling.rope_type");
  else if (auto t2 = r.find("type"); t2 != r.end()) type = json_string(*t2, where, "rope_scaling.type");
  const bool phi3 = c.model_type == "phi3";
  if (type == "llama3" && !phi3) return parse_llama3_scaling(r, where);
  if ((type == "longrope" || type == "su") && phi3) return parse_longrope_scaling(r, j, c, where);
  throw Error(where + ": field 'rope_scaling': type '" + type + "' is not implemented for model_type " + c.model_type +
              " (nova implements " + (phi3 ? "'longrope'" : "'llama3'") + ")");
}

}  // namespace

Qwen2Config parse_qwen2_config(const std::string& json_text, const std::string& where) {
  const Json j = parse_json_text(json_text, where);
  if (!j.is_object()) throw Error(where + ": expected a JSON object, got " + json_type_name(j));
  std::string model_type = "qwen2";
  if (auto it = j.find("model_type"); it != j.end()) {
    model_type = json_string(*it, where, "model_type");
    if (model_type != "qwen2" && model_type != "llama" && model_type != "phi3")
      throw Error(where + ": field 'model_type': '" + model_type +
                  "' is not a supported decoder family (expected 'qwen2', 'llama' or 'phi3')");
  }
  const bool llama = model_type == "llama", phi3 = model_type == "phi3";
  if (llama && optional_bool_field(j, "mlp_bias", false, where))
    throw Error(where + ": field 'mlp_bias': true is not supported (the MLP has no bias)");
  if (auto it = j.find("hidden_act"); it != j.end()) {
    const std::string act = json_string(*it, where, "hidden_act");
    if (act != "silu") throw Error(where + ": field 'hidden_act': '" + act + "' is not supported (expected 'silu')");
  }
  if (auto it = j.find("partial_rotary_factor"); it != j.end() && !it->is_null()) {
    const double f = json_number(*it, where, "partial_rotary_factor");
    if (f != 1.0)
      throw Error(where + ": field 'partial_rotary_factor': " + it->dump() +
                  " is not supported (nova rotates the whole head, expected 1.0)");
  }
  Qwen2Config c;
  c.model_type = model_type;
  c.vocab_size = read_int_field(j, "vocab_size", 1, kMaxVocab, where);
  c.hidden_size = read_int_field(j, "hidden_size", 1, kMaxWidth, where);
  c.intermediate_size = read_int_field(j, "intermediate_size", 1, kMaxWidth, where);
  c.num_hidden_layers = read_int_field(j, "num_hidden_layers", 1, kMaxLayers, where);
  c.num_attention_heads = read_int_field(j, "num_attention_heads", 1, kMaxWidth, where);
  c.num_key_value_heads = optional_int_field(j, "num_key_value_heads", c.num_attention_heads, 1, kMaxWidth, where);
  if (j.contains("head_dim") && !j["head_dim"].is_null()) {
    c.head_dim = read_int_field(j, "head_dim", 1, kMaxWidth, where);
  } else {
    if (c.hidden_size % c.num_attention_heads != 0)
      throw Error(where + ": field 'num_attention_heads': " + std::to_string(c.num_attention_heads) +
                  " does not divide hidden_size " + std::to_string(c.hidden_size) + " (and no head_dim is given)");
    c.head_dim = c.hidden_size / c.num_attention_heads;
  }
  c.rope_theta = optional_positive_number(j, "rope_theta", 10000.0, where);  // HF's default for every family
  c.rms_norm_eps = optional_positive_number(j, "rms_norm_eps", phi3 ? 1e-5 : 1e-6, where);
  c.tie_word_embeddings = optional_bool_field(j, "tie_word_embeddings", false, where);
  c.max_position_embeddings = optional_int_field(j, "max_position_embeddings", phi3 ? 4096 : 32768, 1, kMaxPositions, where);
  if (auto it = j.find("torch_dtype"); it != j.end() && !it->is_null()) c.torch_dtype = json_string(*it, where, "torch_dtype");
  c.attention_bias = optional_bool_field(j, "attention_bias", !llama && !phi3, where);
  if (phi3 && c.attention_bias)
    throw Error(where + ": field 'attention_bias': true is not supported for phi3 (its qkv_proj has no bias)");
  if (phi3) {
    if (auto it = j.find("sliding_window"); it != j.end() && !it->is_null())
      c.sliding_window = read_int_field(j, "sliding_window", 1, kMaxPositions, where);
  }
  if (auto it = j.find("rope_scaling"); it != j.end() && !it->is_null()) c.rope_scaling = parse_rope_scaling(*it, j, c, where);
  validate_qwen2_config(c, where);
  return c;
}

Qwen2Config read_qwen2_config(const std::string& config_json_path) {
  return parse_qwen2_config(read_text_file(config_json_path), config_json_path);
}

std::string qwen2_config_json(const Qwen2Config& c) {
  nlohmann::ordered_json j;
  const bool llama = c.model_type == "llama", phi3 = c.model_type == "phi3";
  j["architectures"] = {llama ? "LlamaForCausalLM" : phi3 ? "Phi3ForCausalLM" : "Qwen2ForCausalLM"};
  j["model_type"] = c.model_type;
  j["hidden_act"] = "silu";
  j["vocab_size"] = c.vocab_size;
  j["hidden_size"] = c.hidden_size;
  j["intermediate_size"] = c.intermediate_size;
  j["num_hidden_layers"] = c.num_hidden_layers;
  j["num_attention_heads"] = c.num_attention_heads;
  j["num_key_value_heads"] = c.num_key_value_heads;
  j["head_dim"] = c.head_dim;
  j["rope_theta"] = c.rope_theta;
  j["rms_norm_eps"] = c.rms_norm_eps;
  j["tie_word_embeddings"] = c.tie_word_embeddings;
  j["max_position_embeddings"] = c.max_position_embeddings;
  j["torch_dtype"] = c.torch_dtype;
  j["attention_bias"] = c.attention_bias;
  if (c.rope_scaling && c.rope_scaling->type == "longrope") {
    // Phi-3's layout: the original context at the top level, the factor lists under "type".
    j["original_max_position_embeddings"] = c.rope_scaling->original_max_position_embeddings;
    nlohmann::ordered_json r;
    r["type"] = "longrope";
    r["short_factor"] = c.rope_scaling->short_factor;
    r["long_factor"] = c.rope_scaling->long_factor;
    if (c.rope_scaling->attention_factor) r["attention_factor"] = *c.rope_scaling->attention_factor;
    j["rope_scaling"] = r;
  } else if (c.rope_scaling) {
    j["rope_scaling"] = {{"rope_type", c.rope_scaling->type},
                         {"factor", c.rope_scaling->factor},
                         {"low_freq_factor", c.rope_scaling->low_freq_factor},
                         {"high_freq_factor", c.rope_scaling->high_freq_factor},
                         {"original_max_position_embeddings", c.rope_scaling->original_max_position_embeddings}};
  } else {
    j["rope_scaling"] = nullptr;
  }
  if (llama) j["mlp_bias"] = false;
  else if (phi3) j["sliding_window"] = c.sliding_window ? nlohmann::ordered_json(*c.sliding_window) : nullptr;
  else j["use_sliding_window"] = false;
  return j.dump(2) + "\n";
}

void write_qwen2_config(const std::string& path, const Qwen2Config& c) {
  validate_qwen2_config(c, path);
  write_file_atomic(path, qwen2_config_json(c));
}

}  // namespace nova
