#pragma once
// Randomly initialised NOVA models in Hugging Face layout — for tests, for timing the real
// model's shape without its weights (`nova model init`, `nova bench lm`), and as the starting
// point of training from scratch.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/safetensors.hpp"

namespace nova {
class Tokenizer;
}

namespace nova::model {

struct NovaLm;

// "qwen2.5-0.5b": the authors' base model shape (24 layers, d 896, 14/2 heads, MLP 4864,
// vocab 151936, θ 1e6, tied). "tiny": our CPU shape (4 layers, d 128, 4/2 heads, MLP 384,
// vocab = the compact tokenizer's size rounded up to a multiple of 64).
// "qwen2.5-1.5b", "llama3.2-3b", "phi3.5-mini": those published shapes; "llama-tiny",
// "phi3-tiny": those families at the tiny shape.
Qwen2Config arch_config(const std::string& arch);

// A LongRoPE factor list (one per rotary pair) resampled to n pairs: linear in the pair index,
// end points kept — for a shrunk head_dim, whose pairs span the same frequency range.
std::vector<double> resample_factors(const std::vector<double>& factors, size_t n);
// The config with its longrope factor lists fitted to head_dim / 2 (unchanged otherwise).
Qwen2Config fit_longrope_factors(Qwen2Config c);

struct ShapeOverrides {  // `nova model init --layers … --hidden …`
  std::optional<int> layers, hidden, heads, kv_heads, intermediate, vocab;
};
// Applies overrides; head_dim follows hidden / heads (a longrope config's factor lists are
// resampled to it). Throws nova::Error on inconsistent values.
Qwen2Config apply_overrides(Qwen2Config c, const ShapeOverrides& o);

// A byte-level BPE trained on NOVA prompts for `split`'s labels (` Yes`, ` No` single tokens,
// `<box>` special), at most `vocab_size` ids.
std::shared_ptr<Tokenizer> compact_prompt_tokenizer(const ClassSplit& split, int vocab_size = 512);
// The real Qwen2.5 tokenizer.json when present under `search_root` (third_party/npm after
// scripts/fetch_npm_fixtures.sh), else empty.
std::string find_qwen25_tokenizer(const std::string& search_root);

// Random weights: N(0, init_std) for matrices and embeddings, biases N(0, init_std) too (so the
// tests see them), norms 1 + N(0, norm_jitter). Deterministic for a seed.
struct InitOptions {
  uint64_t seed = 0;
  double init_std = 0.02;
  double norm_jitter = 0.0;
};
std::shared_ptr<NovaLm> make_random_nova_lm(const Qwen2Config& cfg, std::shared_ptr<Tokenizer> tokenizer,
                                            const InitOptions& init);

// Converts the decoder's parameters to `dtype` one at a time (each f32 tensor freed as it is
// replaced), so that a model written as bf16 is never held in f32 and bf16 at once: `nova model
// init --arch llama3.2-3b` peaked at 19 GB, 12.85 of f32 plus a bf16 copy of everything.
void cast_decoder_in_place(NovaLm& m, DType dtype);

// Writes config.json, model.safetensors (weights as `dtype`), tokenizer.json and
// geo_components.safetensors (f32) into dir.
void write_model_dir(NovaLm& m, const std::string& dir, DType dtype = DType::F32);

}  // namespace nova::model
