#include "nova/model/checkpoint.hpp"

#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/model/hf_config.hpp"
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
    param.copy_(read_tensor(*file, *info).to(param.scalar_type()));
    ++loaded;
  }
  return loaded;
}

void save_parameters(torch::nn::Module& module, const std::string& path, DType dtype,
                     const std::map<std::string, std::string>& metadata,
                     const std::function<bool(const std::string&)>& select, const std::string& key_prefix) {
  auto type = to_torch_dtype(dtype);
  if (dtype != DType::F32 && dtype != DType::BF16 && dtype != DType::F16)
    throw Error(path + ": weights are saved as F32, BF16 or F16, not " + dtype_name(dtype));
  std::vector<torch::Tensor> keep;  // owns the bytes until the file is written
  std::vector<TensorToWrite> out;
  for (const auto& item : module.named_parameters(true)) {
    if (select && !select(item.key())) continue;
    keep.push_back(item.value().detach().to(*type).contiguous());
    const auto& t = keep.back();
    out.push_back({key_prefix + item.key(), dtype, t.sizes().vec(), t.data_ptr(), static_cast<size_t>(t.nbytes())});
  }
  write_safetensors(path, out, metadata);
}

Qwen2ForCausalLM load_qwen2(const std::string& dir) {
  const Qwen2Config cfg = read_qwen2_config((std::filesystem::path(dir) / "config.json").string());
  Qwen2ForCausalLM m(cfg);
  LoadOptions opt;
  opt.may_be_missing = [](const std::string&) { return false; };
  load_parameters(*m, resolve_checkpoint_files(dir), opt);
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
  save_parameters(*m, (std::filesystem::path(dir) / "model.safetensors").string(), dtype, {{"format", "pt"}},
                  base_only);
}

}  // namespace nova::model
