#include "nova/train/training_checkpoint.hpp"

#include <cmath>

#include <ATen/CPUGeneratorImpl.h>

#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/safetensors.hpp"
#include "nova/model/torch_util.hpp"

namespace fs = std::filesystem;

namespace nova::train {

namespace {

constexpr const char* kFormat = "nova-train-checkpoint-1";

fs::path checkpoint_path(const std::string& out_dir) { return fs::path(out_dir) / kCheckpointDir; }
fs::path old_path(const std::string& out_dir) { return fs::path(out_dir) / ".checkpoint.old"; }
fs::path tmp_path(const std::string& out_dir) { return fs::path(out_dir) / ".checkpoint.tmp"; }

// The directory to read: checkpoint/, or the previous one when a swap was interrupted between
// its two renames.
fs::path readable_checkpoint(const std::string& out_dir) {
  if (fs::exists(checkpoint_path(out_dir) / "trainer_state.json")) return checkpoint_path(out_dir);
  if (fs::exists(old_path(out_dir) / "trainer_state.json")) return old_path(out_dir);
  return {};
}

// First key (dotted path) where two JSON values differ; empty when equal.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& prefix) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
      if (!b.contains(it.key())) return key;
      const std::string d = first_difference(it.value(), b.at(it.key()), key);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) return prefix.empty() ? it.key() : prefix + "." + it.key();
    return "";
  }
  return a == b ? "" : (prefix.empty() ? "(root)" : prefix);
}

}  // namespace

bool has_checkpoint(const std::string& out_dir) { return !readable_checkpoint(out_dir).empty(); }

void save_checkpoint(const std::string& out_dir, const CheckpointState& state, model::NovaLm& m, const AdamW& opt) {
  const fs::path tmp = tmp_path(out_dir), dst = checkpoint_path(out_dir), old = old_path(out_dir);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw Error(tmp.string() + ": cannot create checkpoint folder: " + ec.message());

  // Weights: decoder and head in one file.
  std::vector<torch::Tensor> keep;  // contiguous f32 copies alive until written
  std::vector<std::string> names;
  auto add = [&](const std::string& name, const torch::Tensor& t) {
    keep.push_back(t.detach().to(torch::kFloat32).contiguous());
    names.push_back(name);
  };
  for (const auto& p : m.lm->named_parameters()) add("lm." + p.key(), p.value());
  for (const auto& p : m.geo->named_parameters()) add("head." + p.key(), p.value());
  auto to_write = [&](size_t first) {
    std::vector<TensorToWrite> out;
    for (size_t i = first; i < keep.size(); ++i)
      out.push_back(TensorToWrite{names[i], DType::F32,
                                  std::vector<int64_t>(keep[i].sizes().begin(), keep[i].sizes().end()),
                                  keep[i].data_ptr(), static_cast<size_t>(keep[i].nbytes())});
    return out;
  };
  write_safetensors((tmp / "weights.safetensors").string(), to_write(0));
  const size_t opt_first = keep.size();
  for (const auto& [name, t] : opt.state_tensors()) add(name, t);
  auto opt_tensors = to_write(opt_first);
  // torch's generator (LoRA dropout, if any, draws from it).
  auto* gen = at::detail::getDefaultCPUGenerator().get<at::CPUGeneratorImpl>();
  torch::Tensor rng_state;
  {
    std::lock_guard<std::mutex> lock(gen->mutex_);
    rng_state = at::Tensor(gen->get_state()).contiguous();
  }
  opt_tensors.push_back(TensorToWrite{"rng.torch_cpu", DType::U8, {rng_state.numel()}, rng_state.data_ptr(),
                                      static_cast<size_t>(rng_state.nbytes())});
  write_safetensors((tmp / "optimizer.safetensors").string(), opt_tensors);

  nlohmann::json js;
  js["format"] = kFormat;
  js["epoch"] = state.position.epoch;
  js["step_in_epoch"] = state.position.step_in_epoch;
  js["global_step"] = state.position.global_step;
  js["epoch_sums"] = {{"loss", state.epoch_sums.loss}, {"ce", state.epoch_sums.ce}, {"mse", state.epoch_sums.mse},
                      {"pairs", state.epoch_sums.pairs}};
  js["optimizer_steps"] = opt.steps();
  js["config"] = state.config;
  js["history"] = state.history;
  write_file_atomic((tmp / "trainer_state.json").string(), js.dump(2) + "\n");

  // Swap: checkpoint → .checkpoint.old, .checkpoint.tmp → checkpoint, drop old.
  fs::remove_all(old, ec);
  if (fs::exists(dst)) {
    fs::rename(dst, old, ec);
    if (ec) throw Error(dst.string() + ": cannot move the previous checkpoint aside: " + ec.message());
  }
  fs::rename(tmp, dst, ec);
  if (ec) throw Error(dst.string() + ": cannot install the new checkpoint: " + ec.message());
  fs::remove_all(old, ec);
}

CheckpointState load_checkpoint(const std::string& out_dir, const nlohmann::json& expected_config, model::NovaLm& m,
                                AdamW& opt) {
  const fs::path dir = readable_checkpoint(out_dir);
  if (dir.empty()) throw Error(checkpoint_path(out_dir).string() + ": no checkpoint to resume");
  const std::string state_path = (dir / "trainer_state.json").string();
  nlohmann::json js;
  try {
    js = nlohmann::json::parse(read_text_file(state_path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(state_path + ": not valid JSON: " + std::string(e.what()));
  }
  CheckpointState st;
  try {
    if (js.at("format").get<std::string>() != kFormat)
      throw Error(state_path + ": format '" + js.at("format").get<std::string>() + "' is not " + kFormat);
    st.position.epoch = js.at("epoch").get<int>();
    st.position.step_in_epoch = js.at("step_in_epoch").get<long>();
    st.position.global_step = js.at("global_step").get<long>();
    st.config = js.at("config");
    st.history = js.at("history");
    if (js.contains("epoch_sums")) {  // absent in checkpoints written before it was kept: zeros
      const nlohmann::json& s = js.at("epoch_sums");
      st.epoch_sums = EpochSums{s.at("loss").get<double>(), s.at("ce").get<double>(), s.at("mse").get<double>(),
                                s.at("pairs").get<double>()};
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(state_path + ": missing or wrong-typed field: " + std::string(e.what()));
  }
  if (st.position.epoch < 0 || st.position.step_in_epoch < 0 || st.position.global_step < 0)
    throw Error(state_path + ": negative position");
  if (!(std::isfinite(st.epoch_sums.loss) && std::isfinite(st.epoch_sums.ce) && std::isfinite(st.epoch_sums.mse) &&
        st.epoch_sums.pairs >= 0 && std::isfinite(st.epoch_sums.pairs)))
    throw Error(state_path + ": epoch_sums: expected finite sums and pairs >= 0");
  if (const std::string d = first_difference(expected_config, st.config, ""); !d.empty())
    throw Error(state_path + ": written by a run with a different training config (" + d +
                " differs); resume with the same preset and flags, or train into a new --out");

  // Weights (every parameter must be there with its shape).
  const std::string wpath = (dir / "weights.safetensors").string();
  model::LoadOptions lo;
  lo.key_prefix = "lm.";
  model::load_parameters(*m.lm, {wpath}, lo);
  lo.key_prefix = "head.";
  model::load_parameters(*m.geo, {wpath}, lo);

  const std::string opath = (dir / "optimizer.safetensors").string();
  const SafetensorsFile f = SafetensorsFile::open(opath);
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  torch::Tensor rng_state;
  for (const auto& t : f.tensors()) {
    if (t.name == "rng.torch_cpu")
      rng_state = model::read_tensor(f, t);
    else
      tensors.emplace_back(t.name, model::read_tensor(f, t).to(torch::kFloat32));
  }
  long opt_steps = 0;
  try {
    opt_steps = js.at("optimizer_steps").get<long>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(state_path + ": missing or wrong-typed field: optimizer_steps");
  }
  opt.load_state(opt_steps, tensors, opath);
  if (!rng_state.defined()) throw Error(opath + ": 'rng.torch_cpu' missing");
  auto* gen = at::detail::getDefaultCPUGenerator().get<at::CPUGeneratorImpl>();
  try {
    std::lock_guard<std::mutex> lock(gen->mutex_);
    gen->set_state(*rng_state.unsafeGetTensorImpl());
  } catch (const std::exception&) {
    throw Error(opath + ": 'rng.torch_cpu' is not a CPU generator state");
  }
  return st;
}

}  // namespace nova::train
