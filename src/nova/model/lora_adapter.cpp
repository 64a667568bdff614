#include "nova/model/lora_adapter.hpp"

#include <algorithm>
#include <filesystem>
#include <tuple>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/fused_projections.hpp"
#include "nova/model/torch_util.hpp"
#include "nova/model/json_util.hpp"

namespace nova::model {
namespace fs = std::filesystem;

namespace {

bool is_lora_name(const std::string& n) { return n.find(".lora_A.") != std::string::npos || n.find(".lora_B.") != std::string::npos; }
bool is_embedding_name(const std::string& n) { return n == "model.embed_tokens.weight" || n == "lm_head.weight"; }

bool fuses_qkv(Qwen2ForCausalLM& model) { return stores_fused_projections(model->config); }

// The PEFT module name of one of nova's projections: Phi-3's q/k/v are rows of its qkv_proj.
std::string peft_module_of(const std::string& module_path, bool fused_qkv) {
  const std::string leaf = module_path.substr(module_path.rfind('.') + 1);
  if (fused_qkv && (leaf == "q_proj" || leaf == "k_proj" || leaf == "v_proj")) return "qkv_proj";
  return leaf;
}

bool targeted(const LoraConfig& cfg, const std::string& module_path, bool fused_qkv) {
  const std::string m = peft_module_of(module_path, fused_qkv);
  return std::find(cfg.target_modules.begin(), cfg.target_modules.end(), m) != cfg.target_modules.end();
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Phi-3's per-layer qkv_proj adapter ↔ nova's q/k/v adapters. PEFT's adapter on the fused
// projection is ΔW = (α/r)·B·A with B [(H + 2·kvH)·hd, r]: q, k and v share A and take their
// own rows of B — exactly what three adapters with the same A and those rows compute.
struct FusedLora {
  std::string peft_a, peft_b;        // model-relative names of the fused adapter's tensors
  std::vector<std::string> a, b;     // nova's q, k, v lora_A / lora_B parameter names
};

std::vector<FusedLora> fused_lora_tensors(Qwen2ForCausalLM& model) {
  std::vector<FusedLora> out;
  for (size_t l = 0; l < model->model->layer_list.size(); ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".self_attn.";
    FusedLora f{p + "qkv_proj.lora_A.weight", p + "qkv_proj.lora_B.weight", {}, {}};
    for (const char* proj : {"q_proj", "k_proj", "v_proj"}) {
      f.a.push_back(p + proj + ".lora_A.weight");
      f.b.push_back(p + proj + ".lora_B.weight");
    }
    out.push_back(f);
  }
  return out;
}

bool is_fused_lora_part(Qwen2ForCausalLM& model, const std::string& n) {
  return fuses_qkv(model) && is_lora_name(n) && peft_module_of(n.substr(0, n.find(".lora_")), true) == "qkv_proj";
}

}  // namespace

std::vector<std::string> peft_attention_targets(const Qwen2Config& c) {
  if (stores_fused_projections(c)) return {"qkv_proj", "o_proj"};
  return {"q_proj", "k_proj", "v_proj", "o_proj"};
}

void attach_lora(Qwen2ForCausalLM& model, const LoraConfig& cfg) {
  const std::vector<std::string> known = peft_attention_targets(model->config);
  for (const auto& t : cfg.target_modules)
    if (std::find(known.begin(), known.end(), t) == known.end())
      throw Error("lora: target module '" + t + "' is not one of " + joined(known) + " (the " + model->config.model_type +
                  " attention projections as PEFT names them)");
  const bool fused = fuses_qkv(model);
  for (auto& [path, lin] : model->attention_projections())
    if (targeted(cfg, path, fused)) lin->attach_lora(cfg.settings);
}

void merge_lora(Qwen2ForCausalLM& model) {
  for (auto& [path, lin] : model->attention_projections()) lin->merge();
}

void unmerge_lora(Qwen2ForCausalLM& model) {
  for (auto& [path, lin] : model->attention_projections()) lin->unmerge();
}

std::vector<std::string> lora_parameter_names(Qwen2ForCausalLM& model) {
  std::vector<std::string> out;
  for (const auto& item : model->named_parameters(true))
    if (is_lora_name(item.key())) out.push_back(item.key());
  return out;
}

namespace {
// Phi-3: the q/k/v adapters written as PEFT's one qkv_proj adapter per layer (their shared A,
// their B's rows stacked q, k, v); o_proj and the embeddings as they are.
void save_fused_lora(Qwen2ForCausalLM& model, const std::string& path, bool with_embeddings) {
  const auto params = model->named_parameters(true);
  std::vector<std::pair<std::string, torch::Tensor>> named;
  for (const auto& item : params) {
    const std::string& n = item.key();
    if ((is_lora_name(n) && !is_fused_lora_part(model, n)) || (with_embeddings && is_embedding_name(n)))
      named.emplace_back(n, item.value().detach());
  }
  for (const auto& f : fused_lora_tensors(model)) {
    const torch::Tensor* a0 = params.find(f.a[0]);
    if (!a0) continue;  // qkv_proj not targeted
    std::vector<torch::Tensor> rows;
    for (size_t i = 0; i < 3; ++i) {
      const torch::Tensor* a = params.find(f.a[i]);
      const torch::Tensor* b = params.find(f.b[i]);
      NOVA_ASSERT(a && b);
      // One PEFT qkv_proj adapter has one A: q/k/v adapters trained apart have no such form.
      if (!torch::equal(*a, *a0))
        throw Error(path + ": " + f.peft_a + ": the q, k and v adapters have different lora_A (trained separately); "
                    "phi3's PEFT qkv_proj adapter shares one");
      rows.push_back(b->detach());
    }
    named.emplace_back(f.peft_a, a0->detach());
    named.emplace_back(f.peft_b, torch::cat(rows, 0));
  }
  save_named_tensors(named, path, DType::F32, {{"format", "pt"}}, kPeftPrefix);
}
}  // namespace

void save_lora_adapter(Qwen2ForCausalLM& model, const LoraConfig& cfg, const std::string& dir) {
  fs::create_directories(dir);
  Json j = {{"peft_type", "LORA"},
            {"task_type", "CAUSAL_LM"},
            {"r", cfg.settings.r},
            {"lora_alpha", cfg.settings.alpha},
            {"lora_dropout", cfg.settings.dropout},
            {"target_modules", cfg.target_modules},
            {"bias", "none"},
            {"fan_in_fan_out", false},
            {"inference_mode", true},
            {"base_model_name_or_path", cfg.base_model_name_or_path}};
  if (cfg.save_embeddings) j["modules_to_save"] = std::vector<std::string>{"embed_tokens", "lm_head"};
  else j["modules_to_save"] = nullptr;
  const bool emb = cfg.save_embeddings;
  const std::string weights = (fs::path(dir) / "adapter_model.safetensors").string();
  if (!fuses_qkv(model)) {
    save_parameters(*model, weights, DType::F32, {{"format", "pt"}},
                    [emb](const std::string& n) { return is_lora_name(n) || (emb && is_embedding_name(n)); }, kPeftPrefix);
  } else {
    save_fused_lora(model, weights, emb);
  }
  write_file_atomic((fs::path(dir) / "adapter_config.json").string(), j.dump(2) + "\n");
}

namespace {
// Phi-3: each layer's qkv_proj.lora_A copied into the q/k/v adapters and its lora_B split by rows;
// every shape is checked before the first copy.
void load_fused_lora(Qwen2ForCausalLM& model, const std::string& path) {
  const SafetensorsFile file = SafetensorsFile::open(path);
  auto params = model->named_parameters(true);
  struct Copy {
    const TensorInfo* a;
    const TensorInfo* b;
    const FusedLora* names;
  };
  const auto fused = fused_lora_tensors(model);
  std::vector<Copy> copies;
  for (const auto& f : fused) {
    torch::Tensor* a = params.find(f.a[0]);
    if (!a) continue;  // qkv_proj not targeted
    const std::string ka = kPeftPrefix + f.peft_a, kb = kPeftPrefix + f.peft_b;
    const TensorInfo* ta = file.find(ka);
    const TensorInfo* tb = file.find(kb);
    if (!ta) throw Error(path + ": " + ka + ": missing");
    if (!tb) throw Error(path + ": " + kb + ": missing");
    int64_t rows = 0;
    for (const auto& n : f.b) rows += params.find(n)->size(0);
    const std::vector<int64_t> want_a = a->sizes().vec(), want_b = {rows, a->size(0)};
    for (const auto& [key, info, want] : {std::tuple{ka, ta, want_a}, std::tuple{kb, tb, want_b}}) {
      if (info->dtype != DType::F32 && info->dtype != DType::BF16 && info->dtype != DType::F16)
        throw Error(path + ": " + key + ": dtype " + dtype_name(info->dtype) + " not accepted (expected F32, BF16 or F16)");
      if (info->shape != want)
        throw Error(path + ": " + key + ": shape " + shape_string(info->shape) + " does not match the model's " +
                    shape_string(want));
    }
    copies.push_back({ta, tb, &f});
  }
  torch::NoGradGuard ng;
  for (const auto& c : copies) {
    const torch::Tensor A = read_tensor(file, *c.a), B = read_tensor(file, *c.b);
    int64_t row = 0;
    for (size_t i = 0; i < 3; ++i) {
      torch::Tensor* a = params.find(c.names->a[i]);
      torch::Tensor* b = params.find(c.names->b[i]);
      a->copy_(A.to(a->scalar_type()));
      b->copy_(B.narrow(0, row, b->size(0)).to(b->scalar_type()));
      row += b->size(0);
    }
  }
}
}  // namespace

LoraConfig load_lora_adapter(Qwen2ForCausalLM& model, const std::string& dir) {
  const std::string cfg_path = (fs::path(dir) / "adapter_config.json").string();
  const Json j = read_json_file(cfg_path);
  require_object(j, cfg_path, "");
  const std::string peft_type = json_string(require_member(j, "peft_type", cfg_path), cfg_path, "peft_type");
  if (peft_type != "LORA") throw Error(cfg_path + ": field 'peft_type': expected \"LORA\", got \"" + peft_type + "\"");
  LoraConfig cfg;
  const int64_t r = json_int(require_member(j, "r", cfg_path), cfg_path, "r");
  if (r <= 0 || r > 65536) throw Error(cfg_path + ": field 'r': must be in 1..65536, got " + std::to_string(r));
  cfg.settings.r = static_cast<int>(r);
  cfg.settings.alpha = json_number(require_member(j, "lora_alpha", cfg_path), cfg_path, "lora_alpha");
  if (j.contains("lora_dropout"))
    cfg.settings.dropout = json_number(j["lora_dropout"], cfg_path, "lora_dropout");
  const Json& tm = require_member(j, "target_modules", cfg_path);
  if (!tm.is_array()) throw Error(cfg_path + ": field 'target_modules': expected an array, got " + json_type_name(tm));
  cfg.target_modules.clear();
  for (size_t i = 0; i < tm.size(); ++i)
    cfg.target_modules.push_back(json_string(tm[i], cfg_path, "target_modules[" + std::to_string(i) + "]"));
  if (j.contains("bias") && j["bias"].is_string() && j["bias"] != "none")
    throw Error(cfg_path + ": field 'bias': only \"none\" is supported");
  if (j.contains("base_model_name_or_path") && j["base_model_name_or_path"].is_string())
    cfg.base_model_name_or_path = j["base_model_name_or_path"];
  try {
    attach_lora(model, cfg);
  } catch (const Error& e) {
    throw Error(cfg_path + ": " + e.what());
  }
  const std::string weights = (fs::path(dir) / "adapter_model.safetensors").string();
  LoadOptions lora;
  lora.key_prefix = kPeftPrefix;
  lora.select = [&model](const std::string& n) { return is_lora_name(n) && !is_fused_lora_part(model, n); };
  if (fuses_qkv(model)) load_fused_lora(model, weights);
  load_parameters(*model, {weights}, lora);
  LoadOptions emb;
  emb.key_prefix = kPeftPrefix;
  emb.select = is_embedding_name;
  emb.may_be_missing = [](const std::string&) { return true; };
  cfg.save_embeddings = load_parameters(*model, {weights}, emb) > 0;
  return cfg;
}

}  // namespace nova::model
