// The libtorch Qwen2 decoder: an independent NumPy forward agrees to 1e-4 (f32 and bf16
// checkpoints, tied and untied heads), the KV cache continues a sequence exactly, sharded
// checkpoints load, and bad checkpoints fail with one-line errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/qwen2_model.hpp"
#include "nova/model/safetensors.hpp"

using namespace nova;
using namespace nova::model;
namespace fs = std::filesystem;

namespace {

Qwen2Config tiny_config(bool tied) {
  Qwen2Config c;
  c.vocab_size = 61;
  c.hidden_size = 32;
  c.intermediate_size = 48;
  c.num_hidden_layers = 2;
  c.num_attention_heads = 4;
  c.num_key_value_heads = 2;
  c.head_dim = 8;
  c.rope_theta = 1e4;
  c.tie_word_embeddings = tied;
  return c;
}

Qwen2ForCausalLM random_model(const Qwen2Config& c, uint64_t seed) {
  torch::manual_seed(seed);
  Qwen2ForCausalLM m(c);
  torch::NoGradGuard ng;
  for (auto& p : m->named_parameters(true)) {
    if (p.key().find("norm") != std::string::npos) p.value().fill_(1.0).add_(torch::randn_like(p.value()) * 0.1);
    else p.value().normal_(0.0, 0.15);
  }
  m->eval();
  return m;
}

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("nova_test_qwen2_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool have_numpy() { return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0; }

// Runs tests/model/numpy_reference.py on dir with ids → the C++ logits; returns its exit code.
int numpy_check(Qwen2ForCausalLM& m, const fs::path& dir, const std::vector<std::vector<int64_t>>& seqs,
                double tolerance = 1e-4) {
  nlohmann::json j;
  torch::NoGradGuard ng;
  for (const auto& s : seqs) {
    auto ids = torch::tensor(s, torch::kInt64).unsqueeze(0);
    auto logits = m->forward_ids(ids).squeeze(0).to(torch::kFloat64).contiguous();
    std::vector<std::vector<double>> rows;
    for (int64_t t = 0; t < logits.size(0); ++t) {
      auto r = logits[t];
      rows.emplace_back(r.data_ptr<double>(), r.data_ptr<double>() + r.numel());
    }
    j["ids"].push_back(s);
    j["logits"].push_back(rows);
  }
  std::ofstream(dir / "case.json") << j.dump();
  const std::string cmd = "/usr/bin/python3 " NOVA_SOURCE_DIR "/tests/model/numpy_reference.py " + dir.string() +
                          " " + (dir / "case.json").string() + " " + std::to_string(tolerance);
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

torch::Tensor logits_of(Qwen2ForCausalLM& m, const std::vector<int64_t>& s) {
  torch::NoGradGuard ng;
  return m->forward_ids(torch::tensor(s, torch::kInt64).unsqueeze(0));
}

// Rewrites one tensor of dir/model.safetensors as zeros of `dt` and `shape`; F32 with no shape drops it.
void rewrite_tensor(const fs::path& dir, const std::string& name, DType dt, std::vector<int64_t> shape) {
  auto f = SafetensorsFile::open((dir / "model.safetensors").string());
  std::vector<TensorToWrite> ts;
  std::vector<std::vector<char>> keep;
  for (const auto& t : f.tensors()) {
    if (t.name == name) {
      if (dt == DType::F32 && shape.empty()) continue;  // drop it
      size_t n = dtype_size(dt);
      for (auto s : shape) n *= s;
      keep.emplace_back(n, 0);
      ts.push_back({t.name, dt, shape, keep.back().data(), n});
    } else {
      ts.push_back({t.name, t.dtype, t.shape, f.data(t), size_t(t.end - t.begin)});
    }
  }
  const auto path = (dir / "model.safetensors").string();
  auto bytes = serialize_safetensors(ts, {});
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The message of the nova::Error load_qwen2(dir) throws ("" when it loads).
std::string load_error(const fs::path& dir) {
  try {
    load_qwen2(dir.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Phi-3 at the reduced shape: 4 heads / 2 KV heads of 8 (so q, k and v have different row counts
// in qkv_proj), LongRoPE over an 8-token original context extended to 64 (factor 8, attention
// factor sqrt(1 + ln 8 / ln 8) = sqrt 2); per-pair factors far from 1 so either list matters.
Qwen2Config phi3_config() {
  Qwen2Config c = tiny_config(false);
  c.model_type = "phi3";
  c.attention_bias = false;
  c.rms_norm_eps = 1e-5;
  c.max_position_embeddings = 64;
  c.rope_scaling = longrope_scaling({1.0, 1.5, 2.5, 4.0}, {1.2, 3.0, 9.0, 20.0}, 8, 64);
  return c;
}

}  // namespace

// Llama family: no q/k/v bias, Llama-3 RoPE scaling. At head_dim 8 and θ 1e4 the wavelengths are
// 6.3, 63, 628 and 6283 tokens: with L = 64, low 1, high 4 one frequency is kept (< 16), one
// blended (16..64) and two slowed (> 64), so every branch of the scaling is compared.
TEST(Qwen2, LlamaFamilyMatchesNumpyReferenceWithLlama3RopeScaling) {
  if (!have_numpy()) GTEST_SKIP() << "python3-numpy not installed";
  Qwen2Config c = tiny_config(false);
  c.model_type = "llama";
  c.attention_bias = false;
  c.rope_scaling = RopeScaling{"llama3", 8.0, 1.0, 4.0, 64, {}, {}, std::nullopt};
  auto m = random_model(c, 5);
  for (const auto& p : m->named_parameters(true)) EXPECT_EQ(p.key().find("bias"), std::string::npos) << p.key();
  auto dir = temp_dir("np_llama");
  save_qwen2(m, dir.string(), DType::F32);
  EXPECT_NE(read_text_file((dir / "config.json").string()).find("\"LlamaForCausalLM\""), std::string::npos);
  auto loaded = load_qwen2(dir.string());
  ASSERT_TRUE(loaded->config.rope_scaling.has_value());
  EXPECT_EQ(numpy_check(loaded, dir, {{1, 5, 9, 60, 2, 2, 7, 11, 3, 40, 41, 42}, {0, 33, 12}}), 0);
  // The scaling is not a no-op: the same weights without it give other logits.
  Qwen2Config plain = c;
  plain.rope_scaling.reset();
  auto unscaled = random_model(plain, 5);
  const std::vector<int64_t> ids = {1, 5, 9, 60, 2, 2, 7, 11, 3, 40, 41, 42};
  EXPECT_GT((logits_of(loaded, ids) - logits_of(unscaled, ids)).abs().max().item<double>(), 1e-3);
}

// Phi-3 family: the checkpoint holds fused qkv_proj / gate_up_proj (split at load, fused again at
// save), no bias, an untied head and LongRoPE. The 12-token sequence passes the original context
// of 8 (long factors), the 3-token one does not (short factors); NumPy agrees within 1e-5.
TEST(Qwen2, Phi3FamilyMatchesNumpyReferenceWithFusedWeightsAndLongRope) {
  if (!have_numpy()) GTEST_SKIP() << "python3-numpy not installed";
  const Qwen2Config c = phi3_config();
  auto m = random_model(c, 9);
  auto dir = temp_dir("np_phi3");
  save_qwen2(m, dir.string(), DType::F32);
  EXPECT_NE(read_text_file((dir / "config.json").string()).find("\"Phi3ForCausalLM\""), std::string::npos);
  {
    auto f = SafetensorsFile::open((dir / "model.safetensors").string());
    ASSERT_NE(f.find("model.layers.1.self_attn.qkv_proj.weight"), nullptr);
    EXPECT_EQ(f.find("model.layers.1.self_attn.qkv_proj.weight")->shape, (std::vector<int64_t>{(4 + 2 * 2) * 8, 32}));
    EXPECT_EQ(f.find("model.layers.0.mlp.gate_up_proj.weight")->shape, (std::vector<int64_t>{2 * 48, 32}));
    EXPECT_EQ(f.find("model.layers.0.self_attn.q_proj.weight"), nullptr);
    EXPECT_EQ(f.find("model.layers.0.mlp.up_proj.weight"), nullptr);
    EXPECT_NE(f.find("lm_head.weight"), nullptr);
  }
  auto loaded = load_qwen2(dir.string());
  // Split back bit for bit: the k rows are k_proj's, not q's or v's.
  EXPECT_TRUE(torch::equal(loaded->model->layer_list[1]->self_attn->k_proj->weight,
                           m->model->layer_list[1]->self_attn->k_proj->weight));
  EXPECT_TRUE(torch::equal(loaded->model->layer_list[0]->mlp->up_proj->weight, m->model->layer_list[0]->mlp->up_proj->weight));
  const std::vector<int64_t> longer = {1, 5, 9, 60, 2, 2, 7, 11, 3, 40, 41, 42}, shorter = {0, 33, 12};
  EXPECT_EQ(numpy_check(loaded, dir, {longer, shorter}, 1e-5), 0);
  // The scaling is not a no-op, and the attention factor alone changes the logits.
  Qwen2Config plain = c;
  plain.rope_scaling.reset();
  auto unscaled = random_model(plain, 9);
  EXPECT_GT((logits_of(loaded, longer) - logits_of(unscaled, longer)).abs().max().item<double>(), 1e-3);
  Qwen2Config unit_attention = c;
  unit_attention.rope_scaling->attention_factor = 1.0;
  auto unit = random_model(unit_attention, 9);
  EXPECT_GT((logits_of(loaded, shorter) - logits_of(unit, shorter)).abs().max().item<double>(), 1e-3);
}

TEST(Qwen2, Phi3LongRopePicksTheFactorListByTheLargestPosition) {
  const RopeScaling s = *phi3_config().rope_scaling;
  EXPECT_NEAR(longrope_attention_factor(s), std::sqrt(2.0), 1e-12);
  auto base = rope_inverse_frequencies(8, 1e4, std::nullopt, 0);
  // Positions 0..7 fit the original 8 tokens: short factors; position 8 needs the long ones.
  auto inside = rope_inverse_frequencies(8, 1e4, s, 7), beyond = rope_inverse_frequencies(8, 1e4, s, 8);
  EXPECT_NEAR((base / inside)[2].item<double>(), 2.5, 1e-12);
  EXPECT_NEAR((base / beyond)[3].item<double>(), 20.0, 1e-12);
  auto [cos, sin] = rotary_cos_sin(torch::zeros({1, 1}, torch::kInt64), 8, 1e4, s);
  EXPECT_NEAR(cos[0][0][0][0].item<double>(), std::sqrt(2.0), 1e-6);  // cos 0 · attention factor
}

// A fused weight of the wrong shape, a missing one, and unfused keys under a phi3 config are
// one-line errors naming the tensor, raised before the decoder is built.
TEST(Qwen2, Phi3FusedWeightsOfTheWrongShapeAreOneLineErrors) {
  auto m = random_model(phi3_config(), 10);
  auto dir = temp_dir("phi3_bad");
  const std::string file = (dir / "model.safetensors").string();
  save_qwen2(m, dir.string(), DType::F32);
  rewrite_tensor(dir, "model.layers.1.self_attn.qkv_proj.weight", DType::F32, {63, 32});
  EXPECT_EQ(load_error(dir), file + ": model.layers.1.self_attn.qkv_proj.weight: shape [63, 32] does not match the "
                                    "config's [64, 32] ((heads + 2 kv_heads) * head_dim, hidden_size)");
  save_qwen2(m, dir.string(), DType::F32);
  rewrite_tensor(dir, "model.layers.0.mlp.gate_up_proj.weight", DType::F32, {48, 32});
  EXPECT_EQ(load_error(dir), file + ": model.layers.0.mlp.gate_up_proj.weight: shape [48, 32] does not match the "
                                    "config's [96, 32] (2 * intermediate_size, hidden_size)");
  save_qwen2(m, dir.string(), DType::F32);
  rewrite_tensor(dir, "model.layers.1.mlp.gate_up_proj.weight", DType::F32, {});
  EXPECT_EQ(load_error(dir), file + ": model.layers.1.mlp.gate_up_proj.weight: missing (phi3 stores this projection fused)");
  // A Llama-layout checkpoint under a phi3 config.json.
  Qwen2Config llama = phi3_config();
  llama.model_type = "llama";
  llama.rope_scaling.reset();
  auto unfused = random_model(llama, 10);
  save_qwen2(unfused, dir.string(), DType::F32);
  write_qwen2_config((dir / "config.json").string(), phi3_config());
  EXPECT_EQ(load_error(dir), file + ": model.layers.0.self_attn.qkv_proj.weight: missing (phi3 stores this projection fused)");
}

TEST(Qwen2, MatchesNumpyReferenceTiedF32) {
  if (!have_numpy()) GTEST_SKIP() << "python3-numpy not installed";
  auto m = random_model(tiny_config(true), 1);
  auto dir = temp_dir("np_tied");
  save_qwen2(m, dir.string(), DType::F32);
  auto loaded = load_qwen2(dir.string());
  EXPECT_EQ(numpy_check(loaded, dir, {{1, 5, 9, 60, 2, 2, 7}, {0, 33, 12}}), 0);
}

TEST(Qwen2, MatchesNumpyReferenceUntiedBf16Checkpoint) {
  if (!have_numpy()) GTEST_SKIP() << "python3-numpy not installed";
  auto c = tiny_config(false);
  c.rope_theta = 1e6;
  auto m = random_model(c, 2);
  auto dir = temp_dir("np_bf16");
  save_qwen2(m, dir.string(), DType::BF16);
  // C++ reads the bf16 file (widened to f32); NumPy reads the same bytes on its own.
  auto loaded = load_qwen2(dir.string());
  EXPECT_EQ(loaded->config.torch_dtype, "bfloat16");
  EXPECT_EQ(numpy_check(loaded, dir, {{3, 1, 4, 1, 5, 9, 2, 6, 5, 3}}), 0);
  // bf16 storage really rounded the weights: the original f32 model differs a little.
  EXPECT_GT((logits_of(m, {3, 1, 4}) - logits_of(loaded, {3, 1, 4})).abs().max().item<double>(), 1e-6);
}

TEST(Qwen2, NumpyReferenceRejectsAWrongModel) {
  if (!have_numpy()) GTEST_SKIP() << "python3-numpy not installed";
  auto m = random_model(tiny_config(true), 3);
  auto dir = temp_dir("np_wrong");
  save_qwen2(m, dir.string(), DType::F32);
  auto other = random_model(tiny_config(true), 4);  // logits of a different model
  EXPECT_EQ(numpy_check(other, dir, {{1, 2, 3}}), 1);
}

TEST(Qwen2, KVCacheContinuesTheSequence) {
  auto m = random_model(tiny_config(true), 5);
  torch::NoGradGuard ng;
  std::vector<int64_t> s = {4, 8, 15, 16, 23, 42, 7, 1};
  auto full = logits_of(m, s);  // [1, 8, V]
  auto ids = torch::tensor(s, torch::kInt64).unsqueeze(0);
  KVCache kv;
  auto pre = ids.narrow(1, 0, 5), post = ids.narrow(1, 5, 3);
  m->model->forward(m->embed(pre), torch::arange(5).unsqueeze(0), causal_mask(1, 5), nullptr, &kv);
  EXPECT_EQ(kv.length(), 5);
  auto h = m->model->forward(m->embed(post), torch::arange(5, 8).unsqueeze(0), causal_mask(1, 3, 5), &kv);
  auto cont = m->logits(h);
  EXPECT_LT((cont - full.narrow(1, 5, 3)).abs().max().item<double>(), 1e-5);
  // Wrong positions change the answer (RoPE is really applied).
  auto h2 = m->model->forward(m->embed(post), torch::arange(0, 3).unsqueeze(0), causal_mask(1, 3, 5), &kv);
  EXPECT_GT((m->logits(h2) - full.narrow(1, 5, 3)).abs().max().item<double>(), 1e-3);
}

TEST(Qwen2, PaddedBatchEqualsSeparateSequences) {
  auto m = random_model(tiny_config(false), 6);
  torch::NoGradGuard ng;
  std::vector<int64_t> a = {1, 2, 3, 4, 5}, b = {9, 8, 7};
  auto ids = torch::tensor({1, 2, 3, 4, 5, 9, 8, 7, 0, 0}, torch::kInt64).view({2, 5});
  auto mask = causal_mask(2, 5).clone();
  mask[1].narrow(1, 3, 2).fill_(false);  // row 1: its two padding keys are invisible
  auto pos = torch::arange(5).unsqueeze(0).expand({2, 5});
  auto out = m->logits(m->model->forward(m->embed(ids), pos, mask));
  EXPECT_LT((out[0] - logits_of(m, a)[0]).abs().max().item<double>(), 1e-5);
  EXPECT_LT((out[1].narrow(0, 0, 3) - logits_of(m, b)[0]).abs().max().item<double>(), 1e-5);
}

TEST(Qwen2, ShardedCheckpointLoads) {
  auto m = random_model(tiny_config(true), 7);
  auto dir = temp_dir("sharded");
  save_qwen2(m, dir.string(), DType::F32);
  // Re-split model.safetensors into two shards + index, as HF does for large models.
  auto whole = SafetensorsFile::open((dir / "model.safetensors").string());
  std::vector<TensorToWrite> s1, s2;
  nlohmann::json index;
  for (const auto& t : whole.tensors()) {
    bool first = t.name.find("layers.1.") == std::string::npos;
    (first ? s1 : s2).push_back({t.name, t.dtype, t.shape, whole.data(t), size_t(t.end - t.begin)});
    index["weight_map"][t.name] = first ? "model-00001-of-00002.safetensors" : "model-00002-of-00002.safetensors";
  }
  write_safetensors((dir / "model-00001-of-00002.safetensors").string(), s1);
  write_safetensors((dir / "model-00002-of-00002.safetensors").string(), s2);
  std::ofstream(dir / "model.safetensors.index.json") << index.dump();
  fs::remove(dir / "model.safetensors");
  auto loaded = load_qwen2(dir.string());
  EXPECT_LT((logits_of(loaded, {1, 2, 3}) - logits_of(m, {1, 2, 3})).abs().max().item<double>(), 1e-6);
}

TEST(Qwen2, BadCheckpointsAreOneLineErrors) {
  auto c = tiny_config(true);
  auto m = random_model(c, 8);
  auto dir = temp_dir("bad");
  save_qwen2(m, dir.string(), DType::F32);
  auto expect_error = [&](const std::string& needle) {
    try {
      load_qwen2(dir.string());
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  auto rewrite = [&](const std::string& name, DType dt, std::vector<int64_t> shape) {
    rewrite_tensor(dir, name, dt, std::move(shape));
  };
  // The shapes config.json implies for the key tensors are checked before the decoder is built.
  rewrite("model.layers.0.self_attn.q_proj.weight", DType::F32, {32, 31});
  expect_error("config.json: the config implies model.layers.0.self_attn.q_proj.weight [32, 32], but " +
               (dir / "model.safetensors").string() + " holds [32, 31]");
  // Any other tensor's shape when it is loaded.
  save_qwen2(m, dir.string(), DType::F32);
  rewrite("model.layers.1.self_attn.o_proj.weight", DType::F32, {32, 31});
  expect_error("model.layers.1.self_attn.o_proj.weight: shape [32, 31] does not match the model's [32, 32]");
  save_qwen2(m, dir.string(), DType::F32);
  rewrite("model.norm.weight", DType::I32, {32});
  expect_error("model.norm.weight: dtype I32 not accepted");
  save_qwen2(m, dir.string(), DType::F32);
  rewrite("model.layers.1.mlp.up_proj.weight", DType::F32, {});
  expect_error("model.layers.1.mlp.up_proj.weight: missing");
  // A config whose heads do not divide.
  save_qwen2(m, dir.string(), DType::F32);
  auto bad = c;
  bad.num_key_value_heads = 3;
  EXPECT_THROW(Qwen2ForCausalLM{bad}, Error);
}

TEST(Qwen2, FlopCountOfTheRealShape) {
  Qwen2Config c;
  c.vocab_size = 151936;
  c.hidden_size = 896;
  c.intermediate_size = 4864;
  c.num_hidden_layers = 24;
  c.num_attention_heads = 14;
  c.num_key_value_heads = 2;
  c.head_dim = 64;
  // 24 · (896·896·2 + 896·128·2 + 3·896·4864) = 357,826,560 weights in the decoder's linears.
  EXPECT_DOUBLE_EQ(decoder_linear_flops_per_token(c), 2.0 * 357826560.0);
}
