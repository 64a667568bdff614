#pragma once
// Parameters of a torch module ↔ safetensors files, by name. The module's parameter names are
// the checkpoint keys (optionally behind a prefix, e.g. PEFT's "base_model.model."). Stored
// f32 / bf16 / f16 weights are converted to the parameter's dtype; any other dtype, a shape
// mismatch or a missing parameter is a one-line nova::Error naming the file and the tensor.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "nova/model/qwen2_model.hpp"
#include "nova/model/safetensors.hpp"

namespace nova::model {

struct LoadOptions {
  std::string key_prefix;  // file key = key_prefix + parameter name
  // Which parameters to load (default all); parameters not selected keep their values.
  std::function<bool(const std::string& name)> select;
  // Parameters missing from the files that are not an error (e.g. lm_head when tied).
  std::function<bool(const std::string& name)> may_be_missing;
};

// Returns how many parameters were loaded. Tensors in the files that match no parameter are
// ignored (HF checkpoints carry e.g. rotary buffers or a tied lm_head copy).
size_t load_parameters(torch::nn::Module& module, const std::vector<std::string>& files, const LoadOptions& opt);
// The same from files already open (e.g. to read their metadata without parsing them twice).
size_t load_parameters(torch::nn::Module& module, const std::vector<SafetensorsFile>& files, const LoadOptions& opt);

// Writes (name, tensor) pairs as `dtype` (F32, BF16 or F16), keys = key_prefix + name, in order.
void save_named_tensors(const std::vector<std::pair<std::string, torch::Tensor>>& named, const std::string& path,
                        DType dtype, const std::map<std::string, std::string>& metadata = {},
                        const std::string& key_prefix = "");

// Writes the (selected) parameters as `dtype` (F32, BF16 or F16), keys = key_prefix + name.
void save_parameters(torch::nn::Module& module, const std::string& path, DType dtype,
                     const std::map<std::string, std::string>& metadata = {},
                     const std::function<bool(const std::string&)>& select = {},
                     const std::string& key_prefix = "");

// The decoder's (selected) parameters in its family's stored layout (phi3: fused qkv_proj and
// gate_up_proj, fused_projections.hpp), as `dtype`, metadata {"format": "pt"}.
void save_decoder_weights(Qwen2ForCausalLM& model, const std::string& path, DType dtype,
                          const std::function<bool(const std::string&)>& select = {});

// A Hugging Face decoder directory (Qwen2, Llama or Phi-3 family): config.json + model.safetensors
// (or shards with an index). Phi-3's fused projections are split into nova's parameters; every
// shape is checked against the config before the decoder is allocated.
Qwen2ForCausalLM load_qwen2(const std::string& model_dir);
// Writes config.json and model.safetensors (weights as `dtype`) into model_dir (created).
void save_qwen2(Qwen2ForCausalLM& model, const std::string& model_dir, DType dtype = DType::F32);

}  // namespace nova::model
