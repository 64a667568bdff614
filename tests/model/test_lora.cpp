// LoRA on q/k/v/o: a fresh adapter changes nothing, a trained one does; merge and unmerge give
// the same logits; PEFT-style save/load round-trips with PEFT's key names (Phi-3's fused qkv_proj too).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <unistd.h>

#include <torch/torch.h>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"
#include "nova/model/lora_adapter.hpp"
#include "nova/model/safetensors.hpp"
#include "error_of.hpp"

using namespace nova;
using namespace nova::model;
namespace fs = std::filesystem;

namespace {

Qwen2ForCausalLM random_model(uint64_t seed, const std::string& family = "qwen2") {
  Qwen2Config c;
  c.model_type = family;
  c.attention_bias = family == "qwen2";
  c.vocab_size = 50;
  c.hidden_size = 32;
  c.intermediate_size = 40;
  c.num_hidden_layers = 2;
  c.num_attention_heads = 4;
  c.num_key_value_heads = 1;
  c.head_dim = 8;
  torch::manual_seed(seed);
  Qwen2ForCausalLM m(c);
  torch::NoGradGuard ng;
  for (auto& p : m->named_parameters(true))
    if (p.key().find("norm") == std::string::npos) p.value().normal_(0.0, 0.2);
  m->eval();
  return m;
}

torch::Tensor run(Qwen2ForCausalLM& m) {
  torch::NoGradGuard ng;
  return m->forward_ids(torch::tensor({3, 1, 4, 1, 5, 9, 2, 6}, torch::kInt64).unsqueeze(0));
}

void randomise_adapters(Qwen2ForCausalLM& m) {
  torch::NoGradGuard ng;
  for (auto& p : m->named_parameters(true))
    if (p.key().find(".lora_") != std::string::npos) p.value().normal_(0.0, 0.3);
}

double max_diff(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

}  // namespace

TEST(Lora, FreshAdapterKeepsLogitsAndTrainedOneChangesThem) {
  auto m = random_model(1);
  auto base = run(m);
  LoraConfig cfg;
  cfg.settings = {4, 8, 0};
  attach_lora(m, cfg);
  EXPECT_EQ(lora_parameter_names(m).size(), 2u * 4u * 2u);  // layers × q,k,v,o × A,B
  EXPECT_LT(max_diff(run(m), base), 1e-6);
  randomise_adapters(m);
  EXPECT_GT(max_diff(run(m), base), 1e-2);
}

TEST(Lora, MergeAndUnmergeGiveTheSameLogits) {
  auto m = random_model(2);
  auto base = run(m);
  LoraConfig cfg;
  cfg.settings = {8, 16, 0};
  attach_lora(m, cfg);
  randomise_adapters(m);
  auto adapted = run(m);
  merge_lora(m);
  EXPECT_LT(max_diff(run(m), adapted), 1e-4);
  unmerge_lora(m);
  EXPECT_LT(max_diff(run(m), adapted), 1e-4);
  // Detaching restores the base model.
  for (auto& [path, lin] : m->attention_projections()) lin->detach_lora();
  EXPECT_LT(max_diff(run(m), base), 1e-4);
}

TEST(Lora, ScalingIsAlphaOverR) {
  auto m = random_model(3);
  LoraConfig cfg;
  cfg.settings = {4, 10, 0};
  cfg.target_modules = {"q_proj", "v_proj"};
  attach_lora(m, cfg);
  auto& a = m->model->layer_list[0]->self_attn;
  EXPECT_DOUBLE_EQ(a->q_proj->scaling(), 2.5);
  EXPECT_TRUE(a->v_proj->has_lora());
  EXPECT_FALSE(a->k_proj->has_lora());
  EXPECT_FALSE(a->o_proj->has_lora());
  // y = xWᵀ + b + 2.5·(x Aᵀ) Bᵀ, checked by hand on one layer.
  torch::NoGradGuard ng;
  randomise_adapters(m);
  auto x = torch::randn({3, 32});
  auto named = a->q_proj->named_parameters(true);
  auto want = torch::nn::functional::linear(x, a->q_proj->weight, a->q_proj->bias) +
              2.5 * x.matmul(named["lora_A.weight"].t()).matmul(named["lora_B.weight"].t());
  EXPECT_LT(max_diff(a->q_proj->forward(x), want), 1e-5);
}

TEST(Lora, PeftSaveLoadRoundTrip) {
  auto m = random_model(4);
  LoraConfig cfg;
  cfg.settings = {4, 32, 0.05};
  cfg.save_embeddings = true;
  cfg.base_model_name_or_path = "Qwen/Qwen2.5-0.5B-Instruct";
  attach_lora(m, cfg);
  randomise_adapters(m);
  {
    torch::NoGradGuard ng;
    m->model->embed_tokens->weight.add_(0.1);
  }
  auto adapted = run(m);
  const auto dir = fs::temp_directory_path() / ("nova_test_lora_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  save_lora_adapter(m, cfg, dir.string());
  // PEFT's layout and key names.
  auto f = SafetensorsFile::open((dir / "adapter_model.safetensors").string());
  EXPECT_NE(f.find("base_model.model.model.layers.0.self_attn.q_proj.lora_A.weight"), nullptr);
  EXPECT_NE(f.find("base_model.model.model.layers.1.self_attn.o_proj.lora_B.weight"), nullptr);
  EXPECT_NE(f.find("base_model.model.model.embed_tokens.weight"), nullptr);
  EXPECT_EQ(f.find("base_model.model.model.layers.0.self_attn.q_proj.weight"), nullptr);
  EXPECT_EQ(f.find("base_model.model.model.layers.0.self_attn.q_proj.lora_A.weight")->shape,
            (std::vector<int64_t>{4, 32}));
  auto j = read_json_file((dir / "adapter_config.json").string());
  EXPECT_EQ(j["peft_type"], "LORA");
  EXPECT_EQ(j["r"], 4);
  EXPECT_EQ(j["lora_alpha"], 32.0);
  // A fresh base model + the adapter = the adapted model.
  auto fresh = random_model(4);
  auto loaded = load_lora_adapter(fresh, dir.string());
  EXPECT_EQ(loaded.settings.r, 4);
  EXPECT_DOUBLE_EQ(loaded.settings.dropout, 0.05);
  EXPECT_TRUE(loaded.save_embeddings);
  EXPECT_LT(max_diff(run(fresh), adapted), 1e-5);
}

TEST(Lora, BadAdapterConfigIsAnError) {
  auto m = random_model(5);
  const auto dir = fs::temp_directory_path() / ("nova_test_lora_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto write = [&](const std::string& text) { write_file_atomic((dir / "adapter_config.json").string(), text); };
  write(R"({"peft_type": "LORA", "r": "sixteen", "lora_alpha": 32, "target_modules": ["q_proj"]})");
  EXPECT_THROW(load_lora_adapter(m, dir.string()), Error);
  write(R"({"peft_type": "PREFIX_TUNING", "r": 4, "lora_alpha": 32, "target_modules": ["q_proj"]})");
  EXPECT_THROW(load_lora_adapter(m, dir.string()), Error);
  write(R"({"peft_type": "LORA", "r": 4, "lora_alpha": 32, "target_modules": ["gate_proj"]})");
  EXPECT_THROW(load_lora_adapter(m, dir.string()), Error);
  write(R"({"peft_type": "LORA", "r": 4, "lora_alpha": 32, "target_modules": ["q_proj"]})");
  try {  // config fine, weights file missing
    load_lora_adapter(m, dir.string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("adapter_model.safetensors"), std::string::npos) << e.what();
  }
}

// Phi-3: PEFT names the attention projections qkv_proj and o_proj. A PEFT qkv_proj adapter
// (A [r, d], B [(H + 2 kvH) hd, r]) loads as q/k/v adapters sharing A, each with its rows of B —
// the same ΔW = (α/r)·B·A — and is written back fused, byte for byte.
TEST(Lora, Phi3QkvProjAdapterLoadsExactlyAndSavesFused) {
  auto m = random_model(6, "phi3");
  LoraConfig qwen_names;  // q_proj, k_proj, v_proj, o_proj
  EXPECT_EQ(nova::testing::error_of([&] { attach_lora(m, qwen_names); }),
            "lora: target module 'q_proj' is not one of qkv_proj, o_proj (the phi3 attention projections as PEFT names them)");
  const auto dir = fs::temp_directory_path() / ("nova_test_lora_phi3_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A PEFT adapter written here by hand: r 4, α 8 (scaling 2) on qkv_proj of both layers and o_proj.
  torch::manual_seed(7);
  std::vector<torch::Tensor> keep;
  std::vector<TensorToWrite> ts;
  auto add = [&](const std::string& name, torch::Tensor t) {
    keep.push_back(t.contiguous());
    ts.push_back({"base_model.model." + name, DType::F32, t.sizes().vec(), keep.back().data_ptr(), size_t(t.nbytes())});
  };
  const int64_t qkv_rows = (4 + 2 * 1) * 8;  // 4 heads, 1 KV head, head_dim 8
  for (int l = 0; l < 2; ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".self_attn.";
    add(p + "qkv_proj.lora_A.weight", torch::randn({4, 32}) * 0.3);
    add(p + "qkv_proj.lora_B.weight", torch::randn({qkv_rows, 4}) * 0.3);
    add(p + "o_proj.lora_A.weight", torch::randn({4, 32}) * 0.3);
    add(p + "o_proj.lora_B.weight", torch::randn({32, 4}) * 0.3);
  }
  write_safetensors((dir / "adapter_model.safetensors").string(), ts);
  write_file_atomic((dir / "adapter_config.json").string(),
                    R"({"peft_type": "LORA", "r": 4, "lora_alpha": 8, "target_modules": ["qkv_proj", "o_proj"]})");
  auto base_k = m->model->layer_list[1]->self_attn->k_proj->weight.clone();
  auto base_o = m->model->layer_list[0]->self_attn->o_proj->weight.clone();
  const LoraConfig loaded = load_lora_adapter(m, dir.string());
  EXPECT_EQ(loaded.target_modules, (std::vector<std::string>{"qkv_proj", "o_proj"}));
  merge_lora(m);
  // k_proj of layer 1 gained 2·B[32:40]·A; o_proj as any plain adapter.
  const auto A1 = keep[4], B1 = keep[5], A0o = keep[2], B0o = keep[3];
  EXPECT_LT(max_diff(m->model->layer_list[1]->self_attn->k_proj->weight, base_k + 2.0 * B1.narrow(0, 32, 8).matmul(A1)), 1e-6);
  EXPECT_LT(max_diff(m->model->layer_list[0]->self_attn->o_proj->weight, base_o + 2.0 * B0o.matmul(A0o)), 1e-6);
  // Saved again under PEFT's phi3 names, the same tensors.
  unmerge_lora(m);
  const auto out = dir / "saved";
  save_lora_adapter(m, loaded, out.string());
  auto f = SafetensorsFile::open((out / "adapter_model.safetensors").string());
  EXPECT_EQ(f.find("base_model.model.model.layers.0.self_attn.q_proj.lora_A.weight"), nullptr);
  const TensorInfo* b = f.find("base_model.model.model.layers.1.self_attn.qkv_proj.lora_B.weight");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->shape, (std::vector<int64_t>{qkv_rows, 4}));
  EXPECT_EQ(std::memcmp(f.data(*b), B1.data_ptr(), B1.nbytes()), 0);
  // A fused adapter of the wrong shape is a one-line error naming the tensor, raised before any
  // weight is copied.
  ts.clear();
  keep[1] = torch::zeros({qkv_rows - 1, 4});
  for (size_t i = 0; i < keep.size(); ++i) {
    const std::vector<std::string> names = {"qkv_proj.lora_A", "qkv_proj.lora_B", "o_proj.lora_A", "o_proj.lora_B"};
    const std::string n = "model.layers." + std::to_string(i / 4) + ".self_attn." + names[i % 4] + ".weight";
    ts.push_back({"base_model.model." + n, DType::F32, keep[i].sizes().vec(), keep[i].data_ptr(), size_t(keep[i].nbytes())});
  }
  write_safetensors((dir / "adapter_model.safetensors").string(), ts);
  auto fresh = random_model(6, "phi3");
  EXPECT_EQ(nova::testing::error_of([&] { load_lora_adapter(fresh, dir.string()); }),
            (dir / "adapter_model.safetensors").string() +
                ": base_model.model.model.layers.0.self_attn.qkv_proj.lora_B.weight: shape [47, 4] does not match the model's [48, 4]");
  // q/k/v adapters trained apart have no single qkv_proj form: saving them is refused.
  randomise_adapters(m);
  EXPECT_NE(nova::testing::error_of([&] { save_lora_adapter(m, loaded, (dir / "apart").string()); })
                .find("qkv_proj.lora_A.weight: the q, k and v adapters have different lora_A"),
            std::string::npos);
  fs::remove_all(dir);
}
