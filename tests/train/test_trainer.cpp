// Trainer: the training forward equals the inference scorer, the loss falls on a tiny set,
// `--resume` ends at the same weights, the 2-process gradients equal the combined batch's,
// and bad input fails cleanly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/preset.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/lm_pair_engine.hpp"
#include "nova/model/safetensors.hpp"
#include "nova/model/torch_util.hpp"
#include "nova/train/distributed.hpp"
#include "nova/train/pair_loss.hpp"
#include "nova/train/sample_miner.hpp"
#include "nova/train/trainer.hpp"
#include "nova/train/training_checkpoint.hpp"
#include "train/train_fixtures.hpp"

extern char** environ;

using namespace nova;
using namespace nova::train;
using namespace nova::train::testing;
namespace fs = std::filesystem;

namespace {

TrainConfig tiny_config() {
  TrainConfig c;
  c.mining.seed = 3;
  c.scratch_optim.lr_lm = 3e-3;
  c.scratch_optim.lr_head = 3e-3;
  c.scratch_optim.batch = 4;
  c.scratch_optim.accumulation = 2;
  c.scratch_optim.epochs = 2;
  c.val_samples = 40;
  return c;
}

TrainerOptions tiny_options(const std::string& init, const std::string& out) {
  TrainerOptions o;
  o.init_dir = init;
  o.out_dir = out;
  o.method = TrainMethod::Full;
  o.threads = 1;
  o.progress = false;
  return o;
}

// All tensors of a safetensors file as f32 torch tensors.
std::map<std::string, torch::Tensor> read_all(const std::string& path) {
  const SafetensorsFile f = SafetensorsFile::open(path);
  std::map<std::string, torch::Tensor> out;
  for (const auto& t : f.tensors()) out[t.name] = model::read_tensor(f, t).to(torch::kFloat32);
  return out;
}

// A tiny seeded model folder shared by the tests of this file (built once).
const std::string& tiny_model_dir() {
  static TempDir dir("model");
  static bool built = false;
  if (!built) {
    write_scratch_model(dir.str(), tiny_arch(), kitti_split(), 17);
    built = true;
  }
  static const std::string s = dir.str();
  return s;
}

std::vector<PairSample> first_samples(const SampleMiner& m, size_t n, int epoch = 0) {
  const auto order = m.epoch_order(epoch);
  std::vector<PairSample> out;
  for (size_t i = 0; i < n && i < order.size(); ++i) out.push_back(m.sample(order, epoch, i));
  return out;
}

// Gradient of the mean loss over `batch` for every parameter (lm.* / head.* names), f32 copies.
std::map<std::string, torch::Tensor> gradients(model::NovaLm& m, const std::vector<PairSample>& batch,
                                               DataParallel* dp) {
  for (auto& p : m.lm->parameters()) p.mutable_grad() = torch::Tensor();
  for (auto& p : m.geo->parameters()) p.mutable_grad() = torch::Tensor();
  const PairLoss out = pair_loss(m, make_prompt_batch(m, batch, kitti_split(), model::PromptOptions{}), 1.0, false);
  out.loss.backward();
  std::vector<torch::Tensor> params;
  std::vector<std::string> names;
  for (auto& p : m.lm->named_parameters()) {
    names.push_back("lm." + p.key());
    params.push_back(p.value());
  }
  for (auto& p : m.geo->named_parameters()) {
    names.push_back("head." + p.key());
    params.push_back(p.value());
  }
  if (dp) dp->average_gradients(params);
  std::map<std::string, torch::Tensor> g;
  for (size_t i = 0; i < params.size(); ++i)
    g[names[i]] = params[i].grad().defined() ? params[i].grad().clone() : torch::zeros_like(params[i]);
  return g;
}

}  // namespace

TEST(PairLoss, TrainingForwardEqualsTheInferenceScorer) {
  torch::set_num_threads(1);
  auto m = model::NovaLm::load(tiny_model_dir());
  SampleMiner miner({scene(3, 8)}, kitti_split(), MiningConfig{});
  const auto batch = first_samples(miner, 6);
  torch::NoGradGuard ng;
  const PairLoss out = pair_loss(*m, make_prompt_batch(*m, batch, kitti_split(), model::PromptOptions{}), 1.0, false);
  model::LmPairEngine scorer(m, kitti_split(), model::ScorerOptions{});
  for (size_t i = 0; i < batch.size(); ++i)
    EXPECT_NEAR(out.p_yes[static_cast<int64_t>(i)].item<float>(), scorer.score_one(batch[i].history, batch[i].candidate),
                1e-5)
        << "pair " << i;
  // CE by hand: mean of −log p(target) over the full vocabulary is >= −log of the 2-way softmax.
  EXPECT_GT(out.ce.item<double>(), 0.0);
  EXPECT_GE(out.mse.item<double>(), 0.0);
}

TEST(Trainer, LossFallsWhenOverfittingATinySet) {
  TempDir out("overfit");
  TrainConfig c = tiny_config();
  c.scratch_optim.epochs = 40;
  c.scratch_optim.warmup = 0.05;
  c.scratch_optim.lr_lm = c.scratch_optim.lr_head = 5e-3;
  const TrainResult r =
      train_model(c, kitti_split(), {scene(3, 8)}, {scene(3, 8, "v")}, tiny_options(tiny_model_dir(), out.str()));
  ASSERT_TRUE(r.finished);
  ASSERT_EQ(r.epochs.size(), 40u);
  // 21 anchors → 2 steps of 8 per epoch.
  EXPECT_EQ(r.global_step, 80);
  const double first = r.epochs.front().train_loss, last = r.epochs.back().train_loss;
  // CE starts near ln(vocab) ≈ 5.8 and falls to the Yes/No decision (measured: 5.72 → 0.88 in 80
  // steps; this 1-layer, 32-wide model reaches about the ln 2 prior level, not a separation).
  EXPECT_LT(last, 1.2) << "first epoch " << first << ", last " << last;
  EXPECT_LT(last, 0.25 * first);
  EXPECT_GE(r.epochs.back().val_accuracy, 0.0);
  // The exported folder is a loadable model.
  EXPECT_TRUE(fs::exists(out.str("config.json")));
  EXPECT_TRUE(fs::exists(out.str("geo_components.safetensors")));
  auto reloaded = model::NovaLm::load(out.str());
  EXPECT_EQ(reloaded->lm->config.hidden_size, 32);
  EXPECT_FALSE(fs::exists(out.str(".checkpoint.tmp")));
  EXPECT_FALSE(fs::exists(out.str(".export.tmp")));
}

TEST(Trainer, Bf16TrainingRunsAndFollowsTheFp32Loss) {
  // bf16 autocast for the decoder's matmuls, fp32 master weights, the Geometry Encoder and quality
  // head in fp32 (under autocast their LayerNorm once failed: "expected scalar type BFloat16").
  TrainConfig c = tiny_config();
  c.scratch_optim.epochs = 12;
  c.scratch_optim.warmup = 0.05;
  c.scratch_optim.lr_lm = c.scratch_optim.lr_head = 5e-3;
  std::vector<double> loss[2];
  for (int bf16 = 0; bf16 < 2; ++bf16) {
    TempDir out(bf16 ? "bf16" : "fp32");
    TrainerOptions o = tiny_options(tiny_model_dir(), out.str());
    o.bf16 = bf16 == 1;
    const TrainResult r = train_model(c, kitti_split(), {scene(3, 8)}, {scene(3, 8, "v")}, o);
    ASSERT_TRUE(r.finished);
    for (const auto& e : r.epochs) loss[bf16].push_back(e.train_loss);
  }
  ASSERT_EQ(loss[0].size(), loss[1].size());
  for (size_t e = 0; e < loss[0].size(); ++e)
    EXPECT_NEAR(loss[1][e], loss[0][e], 0.1) << "epoch " << e + 1;
  EXPECT_NE(loss[0].back(), loss[1].back()) << "bf16 gave the fp32 losses exactly: autocast not active?";
  EXPECT_LT(loss[1].back(), 0.5 * loss[1].front()) << "bf16 training did not learn";
}

TEST(Trainer, LoraOnAPretrainedModelFreezesTheBaseAndExportsAPeftAdapter) {
  // docs/design.md §1.4: base frozen, LoRA on q/k/v/o; embeddings, LM head, encoder and head train.
  TrainConfig c = tiny_config();
  c.lora_r = 4;
  c.lora_alpha = 8;
  c.lora_optim.lr_lm = c.lora_optim.lr_head = 5e-3;
  c.lora_optim.batch = 4;
  c.lora_optim.accumulation = 2;
  c.lora_optim.epochs = 2;
  TempDir out("lora");
  TrainerOptions o = tiny_options(tiny_model_dir(), out.str());
  o.method = TrainMethod::Lora;
  const TrainResult r = train_model(c, kitti_split(), {scene(4, 9)}, {}, o);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.global_step, 8);  // 32 anchors → 4 steps of 8 per epoch
  const auto before = read_all(tiny_model_dir() + "/model.safetensors"), after = read_all(out.str("model.safetensors"));
  int frozen = 0, trained = 0;
  for (const auto& [name, t] : before) {
    ASSERT_TRUE(after.count(name)) << name;
    if (name == "model.embed_tokens.weight" || name == "lm_head.weight") {
      EXPECT_FALSE(torch::equal(t, after.at(name))) << name << " should train";
      ++trained;
    } else {
      EXPECT_TRUE(torch::equal(t, after.at(name))) << name << " should stay frozen";
      ++frozen;
    }
  }
  EXPECT_GE(trained, 1);
  EXPECT_GT(frozen, 5);
  // A PEFT-layout adapter whose B matrices (initialised to zero) have moved.
  ASSERT_TRUE(fs::exists(out.str("adapter_config.json")));
  const auto adapter = read_all(out.str("adapter_model.safetensors"));
  int lora_b = 0;
  for (const auto& [name, t] : adapter) {
    if (name.find("lora_B") == std::string::npos) continue;
    ++lora_b;
    EXPECT_GT(t.abs().max().item<float>(), 0.0f) << name;
  }
  EXPECT_EQ(lora_b, 4);  // q, k, v, o of the one layer
  const auto geo_before = read_all(tiny_model_dir() + "/geo_components.safetensors");
  const auto geo_after = read_all(out.str("geo_components.safetensors"));
  EXPECT_FALSE(torch::equal(geo_before.at("geo_encoder.mlp.0.weight"), geo_after.at("geo_encoder.mlp.0.weight")));
  // The exported base + adapter scores differently from the base alone: the adapter is used.
  SampleMiner miner({scene(3, 8)}, kitti_split(), MiningConfig{});
  const auto pairs = first_samples(miner, 4);
  model::LmPairEngine with(model::NovaLm::load(out.str(), out.str()), kitti_split(), model::ScorerOptions{});
  model::LmPairEngine without(model::NovaLm::load(out.str()), kitti_split(), model::ScorerOptions{});
  double diff = 0;
  for (const auto& s : pairs)
    diff = std::max(diff, double(std::abs(with.score_one(s.history, s.candidate) - without.score_one(s.history, s.candidate))));
  EXPECT_GT(diff, 1e-5);
}

TEST(Trainer, ResumeEndsAtTheSameWeightsAsAnUninterruptedRun) {
  const TrainConfig c = tiny_config();
  const std::vector<Sequence> data{scene(4, 9)};  // 32 anchors → 4 steps per epoch, 8 in all
  TempDir a("full"), b("resumed");
  train_model(c, kitti_split(), data, {}, tiny_options(tiny_model_dir(), a.str()));
  // Killed after 3 steps (mid-epoch 1), then resumed twice: once into epoch 2, once to the end.
  TrainerOptions ob = tiny_options(tiny_model_dir(), b.str());
  ob.max_steps = 3;
  const TrainResult r1 = train_model(c, kitti_split(), data, {}, ob);
  EXPECT_FALSE(r1.finished);
  EXPECT_EQ(r1.global_step, 3);
  ob.resume = true;
  ob.max_steps = 6;
  EXPECT_EQ(train_model(c, kitti_split(), data, {}, ob).global_step, 6);
  ob.max_steps = 0;
  const TrainResult r3 = train_model(c, kitti_split(), data, {}, ob);
  EXPECT_TRUE(r3.finished);
  EXPECT_EQ(r3.global_step, 8);
  const auto wa = read_all(a.str("checkpoint/weights.safetensors")), wb = read_all(b.str("checkpoint/weights.safetensors"));
  ASSERT_EQ(wa.size(), wb.size());
  for (const auto& [name, t] : wa) {
    ASSERT_TRUE(wb.count(name)) << name;
    EXPECT_TRUE(torch::equal(t, wb.at(name))) << name << " max diff " << (t - wb.at(name)).abs().max().item<float>();
  }
  const auto oa = read_all(a.str("checkpoint/optimizer.safetensors")), ob2 = read_all(b.str("checkpoint/optimizer.safetensors"));
  for (const auto& [name, t] : oa)
    if (name.rfind("exp_avg", 0) == 0) EXPECT_TRUE(torch::equal(t, ob2.at(name))) << name;
  // Weights did change from the initial model (the comparison is not trivially equal).
  auto init = model::NovaLm::load(tiny_model_dir());
  EXPECT_FALSE(torch::equal(init->geo->named_parameters()["geo_encoder.mlp.0.weight"],
                            wa.at("head.geo_encoder.mlp.0.weight")));
  // Issue 14 finding 8: the exported training.json's per-epoch losses cover every step of an epoch
  // resumed mid-way (it held only the resumed steps' mean), so its history is the uninterrupted run's.
  auto history = [](const TempDir& d) {
    return nlohmann::json::parse(read_text_file(d.str("training.json"))).at("history");
  };
  ASSERT_EQ(history(a).size(), 2u);
  EXPECT_EQ(history(b), history(a)) << history(b).dump() << "\n" << history(a).dump();
  // A finished checkpoint whose exported model was removed exports it again on --resume (it
  // resumed to "done" and left OUT without a model).
  const std::string model_bytes = read_text_file(a.str("model.safetensors"));
  for (const char* f : {"config.json", "model.safetensors", "tokenizer.json", "training.json"})
    std::filesystem::remove(b.str(f));
  const TrainResult r4 = train_model(c, kitti_split(), data, {}, ob);
  EXPECT_TRUE(r4.finished);
  EXPECT_EQ(r4.global_step, 8);
  ASSERT_TRUE(std::filesystem::exists(b.str("config.json")));
  EXPECT_EQ(read_text_file(b.str("model.safetensors")), model_bytes);
  EXPECT_EQ(history(b), history(a));
}

// Worker half of the 2-process test: runs only when launched by it (NOVA_DDP_TEST_OUT set).
TEST(DistributedWorker, AverageGradientsOfOneRank) {
  const char* out = std::getenv("NOVA_DDP_TEST_OUT");
  const char* model_dir = std::getenv("NOVA_DDP_TEST_MODEL");
  if (!out || !model_dir) GTEST_SKIP() << "launched by TwoProcessGradientsEqualTheCombinedBatch only";
  torch::set_num_threads(1);
  const DistributedEnv env = distributed_env_from_environment();
  ASSERT_EQ(env.world_size, 2);
  DataParallel dp(env);
  auto m = model::NovaLm::load(model_dir);
  SampleMiner miner({scene(3, 8)}, kitti_split(), MiningConfig{});
  const auto all = first_samples(miner, 8);
  const std::vector<PairSample> mine(all.begin() + 4 * env.rank, all.begin() + 4 * env.rank + 4);
  const auto g = gradients(*m, mine, &dp);
  std::vector<TensorToWrite> tw;
  for (const auto& [name, t] : g)
    tw.push_back(TensorToWrite{name, DType::F32, std::vector<int64_t>(t.sizes().begin(), t.sizes().end()),
                               t.data_ptr(), static_cast<size_t>(t.nbytes())});
  write_safetensors(out, tw);
}

TEST(Distributed, TwoProcessGradientsEqualTheCombinedBatch) {
  if (std::getenv("NOVA_DDP_TEST_OUT")) GTEST_SKIP() << "inside a worker";
  torch::set_num_threads(1);
  TempDir tmp("ddp");
  const std::string model_dir = tiny_model_dir();
  // Single process, the combined batch of 8.
  auto m = model::NovaLm::load(model_dir);
  SampleMiner miner({scene(3, 8)}, kitti_split(), MiningConfig{});
  const auto reference = gradients(*m, first_samples(miner, 8), nullptr);

  // Two ranks of this test binary on loopback, 4 pairs each.
  const std::string port = std::to_string(20000 + (::getpid() % 20000));
  std::vector<pid_t> pids;
  for (int rank = 0; rank < 2; ++rank) {
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e) env_s.emplace_back(*e);
    env_s.push_back("RANK=" + std::to_string(rank));
    env_s.push_back("WORLD_SIZE=2");
    env_s.push_back("MASTER_ADDR=127.0.0.1");
    env_s.push_back("MASTER_PORT=" + port);
    env_s.push_back("NOVA_DDP_TEST_OUT=" + tmp.str("rank" + std::to_string(rank) + ".safetensors"));
    env_s.push_back("NOVA_DDP_TEST_MODEL=" + model_dir);
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::string exe = fs::read_symlink("/proc/self/exe").string(), filter = "--gtest_filter=DistributedWorker.*";
    std::vector<char*> argv{exe.data(), filter.data(), nullptr};
    pid_t pid;
    ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), envp.data()), 0);
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "worker failed, status " << status;
  }
  for (int rank = 0; rank < 2; ++rank) {
    const auto g = read_all(tmp.str("rank" + std::to_string(rank) + ".safetensors"));
    ASSERT_EQ(g.size(), reference.size());
    double max_diff = 0, max_abs = 0;
    for (const auto& [name, t] : reference) {
      ASSERT_TRUE(g.count(name)) << name;
      max_diff = std::max(max_diff, (t - g.at(name)).abs().max().item<double>());
      max_abs = std::max(max_abs, t.abs().max().item<double>());
    }
    EXPECT_LT(max_diff, 1e-6) << "rank " << rank;
    EXPECT_GT(max_abs, 1e-4);  // the gradients are not trivially zero
  }
}

TEST(DistributedEnv, ReadsAndValidatesTheLaunchEnvironment) {
  if (std::getenv("NOVA_DDP_TEST_OUT")) GTEST_SKIP() << "inside a worker";
  ::unsetenv("RANK");
  ::unsetenv("WORLD_SIZE");
  EXPECT_EQ(distributed_env_from_environment().world_size, 1);
  ::setenv("RANK", "2", 1);
  ::setenv("WORLD_SIZE", "2", 1);
  try {
    distributed_env_from_environment();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("environment RANK"), std::string::npos);
  }
  ::setenv("RANK", "x", 1);
  EXPECT_THROW(distributed_env_from_environment(), Error);
  ::unsetenv("RANK");
  ::unsetenv("WORLD_SIZE");
}

TEST(TrainerBadInput, DataWithoutGroundTruthFailsBeforeWritingAnything) {
  TempDir out("nogt");
  Sequence s = scene(2, 5, "0013");
  s.has_gt = false;
  try {
    train_model(tiny_config(), kitti_split(), {s}, {}, tiny_options(tiny_model_dir(), out.str("m")));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sequence 0013: no ground truth"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out.str("m")));
}

TEST(TrainerBadInput, UnreadableAndMismatchedCheckpointsAreRefused) {
  TempDir out("badckpt");
  TrainConfig c = tiny_config();
  c.scratch_optim.epochs = 1;
  TrainerOptions o = tiny_options(tiny_model_dir(), out.str());
  train_model(c, kitti_split(), {scene(3, 8)}, {}, o);
  // Without --resume an existing checkpoint is never overwritten.
  EXPECT_THROW(train_model(c, kitti_split(), {scene(3, 8)}, {}, o), Error);
  o.resume = true;
  // Another config.
  TrainConfig other = c;
  other.scratch_optim.lr_lm = 1e-2;
  try {
    train_model(other, kitti_split(), {scene(3, 8)}, {}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scratch.lr_lm differs"), std::string::npos) << e.what();
  }
  // Another model shape.
  TempDir wide("wide");
  ScratchArch a = tiny_arch();
  a.intermediate_size = 48;
  write_scratch_model(wide.str(), a, kitti_split(), 1);
  TrainerOptions ow = o;
  ow.init_dir = wide.str();
  ow.init_label = tiny_model_dir();  // same recorded config, different shapes
  try {
    train_model(c, kitti_split(), {scene(3, 8)}, {}, ow);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weights.safetensors"), std::string::npos) << e.what();
  }
  // A truncated weights file.
  const std::string w = out.str("checkpoint/weights.safetensors");
  const std::string bytes = read_text_file(w);
  {
    std::ofstream f(w, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  try {
    train_model(c, kitti_split(), {scene(3, 8)}, {}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weights.safetensors"), std::string::npos) << e.what();
  }
  // Garbage state file.
  write_file_atomic(out.str("checkpoint/trainer_state.json"), "{not json");
  try {
    train_model(c, kitti_split(), {scene(3, 8)}, {}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("trainer_state.json"), std::string::npos) << e.what();
  }
}

TEST(TrainerBadInput, AnInterruptedCheckpointWriteLeavesThePreviousOneUsable) {
  TempDir out("interrupted");
  TrainConfig c = tiny_config();
  const std::vector<Sequence> data{scene(3, 8)};
  TrainerOptions o = tiny_options(tiny_model_dir(), out.str());
  o.max_steps = 2;
  train_model(c, kitti_split(), data, {}, o);
  const std::string before = read_text_file(out.str("checkpoint/trainer_state.json"));
  // A kill while the next checkpoint was being written leaves a partial .checkpoint.tmp behind…
  fs::create_directories(out.str(".checkpoint.tmp"));
  write_file_atomic(out.str(".checkpoint.tmp/weights.safetensors"), "partial");
  // …or happened between the two renames of the swap (checkpoint/ moved aside, new one not in place).
  fs::rename(out.str("checkpoint"), out.str(".checkpoint.old"));
  ASSERT_TRUE(has_checkpoint(out.str()));
  o.resume = true;
  o.max_steps = 0;
  const TrainResult r = train_model(c, kitti_split(), data, {}, o);
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.global_step, 4);
  EXPECT_FALSE(fs::exists(out.str(".checkpoint.tmp")));
  EXPECT_FALSE(fs::exists(out.str(".checkpoint.old")));
  EXPECT_NE(read_text_file(out.str("checkpoint/trainer_state.json")), before);
}

TEST(TrainConfig, ReleaseDefaultsAndPresetErrors) {
  TempDir dir("preset");
  const std::string ok = dir.str("ok.yaml");
  write_file_atomic(ok,
                    "dataset: kitti\nclasses: [car, pedestrian, cyclist]\nbase: [car, cyclist]\nnovel: [pedestrian]\n"
                    "train:\n  ratios: {positive: 0.5, hard: 0.3, local: 0.1, random: 0.1}\n"
                    "  scratch: {lr_lm: 0.002, hidden_size: 64}\n");
  const TrainConfig c = parse_train_config(load_preset(ok));
  EXPECT_DOUBLE_EQ(c.lora_optim.lr_lm, 5e-5);
  EXPECT_DOUBLE_EQ(c.lora_optim.lr_head, 2e-4);
  EXPECT_EQ(c.lora_optim.effective_batch(), 32);
  EXPECT_EQ(c.lora_optim.epochs, 8);
  EXPECT_DOUBLE_EQ(c.lora_optim.warmup, 0.1);
  EXPECT_DOUBLE_EQ(c.lora_optim.clip, 1.0);
  EXPECT_EQ(c.lora_r, 16);
  EXPECT_DOUBLE_EQ(c.lora_alpha, 32);
  EXPECT_DOUBLE_EQ(c.mining.ratio_hard, 0.3);
  EXPECT_DOUBLE_EQ(c.mining.ratio_local, 0.1);
  EXPECT_DOUBLE_EQ(c.mining.jitter_centre, 0.2);
  EXPECT_EQ(c.mining.history_length, 3);
  EXPECT_DOUBLE_EQ(c.scratch_optim.lr_lm, 0.002);
  EXPECT_EQ(c.scratch_arch.hidden_size, 64);
  auto error_of = [&](const std::string& yaml) {
    const std::string p = dir.str("bad.yaml");
    write_file_atomic(p, yaml);
    try {
      parse_train_config(load_preset(p));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "dataset: kitti\nclasses: [car, pedestrian, cyclist]\nbase: [car]\nnovel: [pedestrian]\n";
  EXPECT_NE(error_of(head + "train: {ratio: 1}\n").find("train.ratio: unknown key"), std::string::npos);
  EXPECT_NE(error_of(head + "train: {lora: {r: 0}}\n").find("train.lora.r"), std::string::npos);
  EXPECT_NE(error_of(head + "train: {source: lidar}\n").find("train.source"), std::string::npos);
  EXPECT_NE(error_of(head + "train: {jitter: {centre: -1}}\n").find("train.jitter"), std::string::npos);
  // A class split naming an unknown class is refused when the preset loads.
  const std::string unknown = error_of("dataset: kitti\nclasses: [car, pedestrian]\nbase: [car]\nnovel: [tram]\n");
  EXPECT_NE(unknown.find("tram"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("bad.yaml"), std::string::npos) << unknown;
}
