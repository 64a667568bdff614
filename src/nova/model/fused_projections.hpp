#pragma once
// Phi-3's checkpoint layout. Its safetensors store each layer's attention input projections as one
//   model.layers.N.self_attn.qkv_proj.weight  [(H + 2·kvH)·hd, d]   rows: q, then k, then v
// and the MLP's two input projections as one
//   model.layers.N.mlp.gate_up_proj.weight    [2·I, d]              rows: gate, then up.
// nova's decoder keeps one parameter per projection (the Qwen2 / Llama names), so the forward,
// LoRA and the fast path have no per-family cases: the fused tensors are split on load (every
// shape checked before anything is allocated) and concatenated again on save.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "nova/model/hf_config.hpp"
#include "nova/model/safetensors.hpp"

namespace nova::model {

// One stored projection and the nova projections its rows hold, in order.
struct FusedProjection {
  std::string stored;                                  // module path, e.g. "model.layers.0.self_attn.qkv_proj"
  std::vector<std::pair<std::string, int64_t>> parts;  // nova module path, rows
  int64_t rows() const;                                // sum of the parts' rows
};

// Whether the family's checkpoints store fused projections (phi3).
bool stores_fused_projections(const Qwen2Config& c);
// Every layer's fused projections (qkv_proj, gate_up_proj), in layer order; empty when the family
// does not fuse.
std::vector<FusedProjection> fused_projections(const Qwen2Config& c);
// Whether `parameter` (e.g. "model.layers.0.self_attn.k_proj.weight") is read from / written to a
// fused tensor in this family.
bool is_fused_part(const Qwen2Config& c, const std::string& parameter);

// Every fused weight present with the shape the config implies ([rows, hidden_size]) and a weight
// dtype; throws "file: tensor: ..." (or "checkpoint: tensor: missing") otherwise. Header-only: call
// it before the decoder is allocated.
void check_fused_weights(const Qwen2Config& c, const std::vector<SafetensorsFile>& files);
// Copies each fused weight's row blocks into the matching parameters of `model` (after
// check_fused_weights). Returns the number of parameters filled.
size_t load_fused_weights(torch::nn::Module& model, const Qwen2Config& c, const std::vector<SafetensorsFile>& files);

// The parameters `select` keeps, under the names the family stores them: fused projections
// concatenated (every part must be selected), everything else as it is. Detached, contiguous.
std::vector<std::pair<std::string, torch::Tensor>> stored_weights(
    torch::nn::Module& model, const Qwen2Config& c, const std::function<bool(const std::string&)>& select = {});

}  // namespace nova::model
