#include "nova/model/checkpoint.hpp"

#include "nova/model/parameter_init.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/model/fused_projections.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/safetensors.hpp"
#include "nova/model/torch_util.hpp"

namespace nova::model {

size_t load_parameters(torch::nn::Module& module, const std::vector<std::string>& files, const LoadOptions& opt) {
  std::vector<SafetensorsFile> opened;
  for (const auto& f : files) opened.push_back(SafetensorsFile::open(f));
  return load_parameters(module, opened, opt);
}

size_t load_parameters(torch::nn::Module& module, const std::vector<SafetensorsFile>& opened, const LoadOptions& opt) {
  size_t loaded = 0;
  torch::NoGradGuard ng;
  for (auto& item : module.named_parameters(true)) {
    const std::string& name = item.key();
    if (opt.select && !opt.select(name)) continue;
    torch::Tensor& param = item.value();
    const std::string key = opt.key_prefix + name;
    const SafetensorsFile* file = nullptr;
    const TensorInfo* info = nullptr;
    for (const auto& f : opened) {
      if ((info = f.find(key))) {
        file = &f;
        break;
      }
    }
    if (!info) {
      if (opt.may_be_missing && opt.may_be_missing(name)) continue;
      throw Error((opened.size() == 1 ? opened[0].path() : "checkpoint (" + std::to_string(opened.size()) + " files)") +
                  ": " + key + ": missing");
    }
    if (info->dtype != DType::F32 && info->dtype != DType::BF16 && info->dtype != DType::F16)
      throw Error(file->path() + ": " + key + ": dtype " + dtype_name(info->dtype) +
                  " not accepted for a weight (expected F32, BF16 or F16)");
    if (c10::IntArrayRef(info->shape) != param.sizes())
      throw Error(file->path() + ": " + key + ": shape " + shape_string(info->shape) + " does not match the model's " +
                  shape_string(param.sizes()));
    // Straight from the mapped file into the parameter (copy_ converts bf16 → f32 on the way): no
    // staging copy of the tensor, which for a 3B embedding was 0.8 GB bf16 plus 1.6 GB f32.
    const std::byte* bytes = file->data(*info);
    const auto type = *to_torch_dtype(info->dtype);
    if (reinterpret_cast<std::uintptr_t>(bytes) % c10::elementSize(type) == 0)
      param.copy_(torch::from_blob(const_cast<std::byte*>(bytes), info->shape, torch::TensorOptions().dtype(type)));
    else
      param.copy_(read_tensor(*file, *info));  // unaligned (an unpadded header): via an aligned copy
    file->release(*info);  // the mapped bytes leave this process's memory: no second copy stays
    ++loaded;
  }
  return loaded;
}

void save_named_tensors(const std::vector<std::pair<std::string, torch::Tensor>>& named, const std::string& path, DType dtype,
                   const std::map<std::string, std::string>& metadata, const std::string& key_prefix) {
  auto type = to_torch_dtype(dtype);
  if (dtype != DType::F32 && dtype != DType::BF16 && dtype != DType::F16)
    throw Error(path + ": weights are saved as F32, BF16 or F16, not " + dtype_name(dtype));
  std::vector<torch::Tensor> keep;  // owns the bytes until the file is written
  std::vector<TensorToWrite> out;
  keep.reserve(named.size());
  for (const auto& [name, tensor] : named) {
    keep.push_back(tensor.detach().to(*type).contiguous());
    const auto& t = keep.back();
    out.push_back({key_prefix + name, dtype, t.sizes().vec(), t.data_ptr(), static_cast<size_t>(t.nbytes())});
  }
  write_safetensors(path, out, metadata);
}

void save_parameters(torch::nn::Module& module, const std::string& path, DType dtype,
                     const std::map<std::string, std::string>& metadata,
                     const std::function<bool(const std::string&)>& select, const std::string& key_prefix) {
  std::vector<std::pair<std::string, torch::Tensor>> named;
  for (const auto& item : module.named_parameters(true))
    if (!select || select(item.key())) named.emplace_back(item.key(), item.value());
  save_named_tensors(named, path, dtype, metadata, key_prefix);
}

void save_decoder_weights(Qwen2ForCausalLM& model, const std::string& path, DType dtype,
                          const std::function<bool(const std::string&)>& select) {
  save_named_tensors(stored_weights(*model, model->config, select), path, dtype, {{"format", "pt"}}, "");
}

namespace {
// config.json against the checkpoint's own tensor shapes, before the decoder is allocated: a
// config saying hidden_size 8192 over a small checkpoint once allocated 1.8 GB first.
void check_config_matches_checkpoint(const Qwen2Config& c, const std::vector<SafetensorsFile>& files,
                                     const std::string& config_path) {
  std::map<std::string, std::vector<int64_t>> expected = {{"model.embed_tokens.weight", {c.vocab_size, c.hidden_size}}};
  if (!stores_fused_projections(c)) {  // fused ones: every layer's by check_fused_weights
    expected["model.layers.0.self_attn.q_proj.weight"] = {int64_t(c.num_attention_heads) * c.head_dim, c.hidden_size};
    expected["model.layers.0.self_attn.k_proj.weight"] = {int64_t(c.num_key_value_heads) * c.head_dim, c.hidden_size};
    expected["model.layers.0.mlp.gate_proj.weight"] = {c.intermediate_size, c.hidden_size};
  }
  const std::string last_layer = "model.layers." + std::to_string(c.num_hidden_layers - 1) + ".";
  const std::string past_last = "model.layers." + std::to_string(c.num_hidden_layers) + ".";
  bool has_last = false;
  for (const auto& f : files) {
    for (const auto& t : f.tensors()) {
      if (auto it = expected.find(t.name); it != expected.end() && t.shape != it->second)
        throw Error(config_path + ": the config implies " + t.name + " " + shape_string(it->second) + ", but " +
                    f.path() + " holds " + shape_string(t.shape));
      has_last = has_last || t.name.rfind(last_layer, 0) == 0;
      if (t.name.rfind(past_last, 0) == 0)
        throw Error(config_path + ": num_hidden_layers is " + std::to_string(c.num_hidden_layers) + ", but " +
                    f.path() + " holds " + t.name);
    }
  }
  if (!has_last)
    throw Error(config_path + ": num_hidden_layers is " + std::to_string(c.num_hidden_layers) +
                ", but the checkpoint has no tensor of layer " + std::to_string(c.num_hidden_layers - 1));
}
}  // namespace

Qwen2ForCausalLM load_qwen2(const std::string& dir) {
  const std::string config_path = (std::filesystem::path(dir) / "config.json").string();
  const Qwen2Config cfg = read_qwen2_config(config_path);
  // Opened (mmap'd, headers validated) once, for the shape check and then the load.
  std::vector<SafetensorsFile> files;
  for (const auto& path : resolve_checkpoint_files(dir)) files.push_back(SafetensorsFile::open(path));
  check_config_matches_checkpoint(cfg, files, config_path);
  check_fused_weights(cfg, files);  // phi3: every fused shape, before the decoder is allocated
  Qwen2ForCausalLM m = [&] {
    SkipParameterInit every_parameter_is_loaded_below;  // (a missing one is an error)
    return Qwen2ForCausalLM(cfg);
  }();
  LoadOptions opt;
  opt.may_be_missing = [](const std::string&) { return false; };
  opt.select = [&cfg](const std::string& name) { return !is_fused_part(cfg, name); };
  load_parameters(*m, files, opt);
  load_fused_weights(*m, cfg, files);
  m->eval();
  return m;
}

void save_qwen2(Qwen2ForCausalLM& m, const std::string& dir, DType dtype) {
  std::filesystem::create_directories(dir);
  Qwen2Config cfg = m->config;
  cfg.torch_dtype = dtype == DType::BF16 ? "bfloat16" : dtype == DType::F16 ? "float16" : "float32";
  write_qwen2_config((std::filesystem::path(dir) / "config.json").string(), cfg);
  // LoRA adapters are saved separately (lora_adapter.hpp); a merged adapter is part of W.
  auto base_only = [](const std::string& n) { return n.find(".lora_") == std::string::npos; };
  save_decoder_weights(m, (std::filesystem::path(dir) / "model.safetensors").string(), dtype, base_only);
}

}  // namespace nova::model
