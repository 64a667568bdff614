#include "nova/model/fused_projections.hpp"

#include <map>
#include <set>

#include "nova/core/error.hpp"
#include "nova/model/torch_util.hpp"

namespace nova::model {

int64_t FusedProjection::rows() const {
  int64_t n = 0;
  for (const auto& [path, r] : parts) n += r;
  return n;
}

bool stores_fused_projections(const Qwen2Config& c) { return c.model_type == "phi3"; }

std::vector<FusedProjection> fused_projections(const Qwen2Config& c) {
  std::vector<FusedProjection> out;
  if (!stores_fused_projections(c)) return out;
  const int64_t q = int64_t(c.num_attention_heads) * c.head_dim, kv = int64_t(c.num_key_value_heads) * c.head_dim;
  for (int l = 0; l < c.num_hidden_layers; ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".";
    out.push_back({p + "self_attn.qkv_proj",
                   {{p + "self_attn.q_proj", q}, {p + "self_attn.k_proj", kv}, {p + "self_attn.v_proj", kv}}});
    out.push_back({p + "mlp.gate_up_proj",
                   {{p + "mlp.gate_proj", c.intermediate_size}, {p + "mlp.up_proj", c.intermediate_size}}});
  }
  return out;
}

bool is_fused_part(const Qwen2Config& c, const std::string& parameter) {
  if (!stores_fused_projections(c) || parameter.rfind("model.layers.", 0) != 0) return false;
  for (const char* leaf : {".self_attn.q_proj.weight", ".self_attn.k_proj.weight", ".self_attn.v_proj.weight",
                           ".mlp.gate_proj.weight", ".mlp.up_proj.weight"}) {
    const std::string s = leaf;
    if (parameter.size() > s.size() && parameter.compare(parameter.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

namespace {

struct Located {
  const SafetensorsFile* file = nullptr;
  const TensorInfo* info = nullptr;
};

Located locate(const std::vector<SafetensorsFile>& files, const std::string& key) {
  for (const auto& f : files)
    if (const TensorInfo* t = f.find(key)) return {&f, t};
  return {};
}

std::string checkpoint_name(const std::vector<SafetensorsFile>& files) {
  return files.size() == 1 ? files[0].path() : "checkpoint (" + std::to_string(files.size()) + " files)";
}

}  // namespace

void check_fused_weights(const Qwen2Config& c, const std::vector<SafetensorsFile>& files) {
  for (const auto& fp : fused_projections(c)) {
    const std::string key = fp.stored + ".weight";
    const Located at = locate(files, key);
    if (!at.info) throw Error(checkpoint_name(files) + ": " + key + ": missing (phi3 stores this projection fused)");
    if (at.info->dtype != DType::F32 && at.info->dtype != DType::BF16 && at.info->dtype != DType::F16)
      throw Error(at.file->path() + ": " + key + ": dtype " + dtype_name(at.info->dtype) +
                  " not accepted for a weight (expected F32, BF16 or F16)");
    const std::vector<int64_t> want = {fp.rows(), c.hidden_size};
    if (at.info->shape != want)
      throw Error(at.file->path() + ": " + key + ": shape " + shape_string(at.info->shape) + " does not match the config's " +
                  shape_string(want) + (fp.parts.size() == 3 ? " ((heads + 2 kv_heads) * head_dim, hidden_size)"
                                                             : " (2 * intermediate_size, hidden_size)"));
  }
}

size_t load_fused_weights(torch::nn::Module& model, const Qwen2Config& c, const std::vector<SafetensorsFile>& files) {
  auto params = model.named_parameters(true);
  torch::NoGradGuard ng;
  size_t filled = 0;
  for (const auto& fp : fused_projections(c)) {
    const Located at = locate(files, fp.stored + ".weight");
    NOVA_ASSERT(at.info != nullptr);  // check_fused_weights ran first
    const torch::Tensor whole = read_tensor(*at.file, *at.info);
    int64_t row = 0;
    for (const auto& [path, rows] : fp.parts) {
      torch::Tensor* p = params.find(path + ".weight");
      NOVA_ASSERT(p != nullptr && p->size(0) == rows);
      p->copy_(whole.narrow(0, row, rows).to(p->scalar_type()));
      row += rows;
      ++filled;
    }
  }
  return filled;
}

std::vector<std::pair<std::string, torch::Tensor>> stored_weights(torch::nn::Module& model, const Qwen2Config& c,
                                                                  const std::function<bool(const std::string&)>& select) {
  const auto params = model.named_parameters(true);
  // Where a fused tensor goes: at the position of its first part, so the file keeps layer order.
  std::map<std::string, const FusedProjection*> first_part;
  const auto fused = fused_projections(c);
  for (const auto& fp : fused) first_part[fp.parts.front().first + ".weight"] = &fp;
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& item : params) {
    const std::string& name = item.key();
    if (select && !select(name)) continue;
    if (!is_fused_part(c, name)) {
      out.emplace_back(name, item.value().detach().contiguous());
      continue;
    }
    auto it = first_part.find(name);
    if (it == first_part.end()) continue;  // a later part: written with the first
    std::vector<torch::Tensor> rows;
    for (const auto& [path, n] : it->second->parts) {
      const torch::Tensor* p = params.find(path + ".weight");
      NOVA_ASSERT(p != nullptr);
      if (select && !select(path + ".weight"))
        throw Error(it->second->stored + ": saving part of a fused projection is not possible (" + path + " not selected)");
      rows.push_back(p->detach());
    }
    out.emplace_back(it->second->stored + ".weight", torch::cat(rows, 0).contiguous());
  }
  return out;
}

}  // namespace nova::model
