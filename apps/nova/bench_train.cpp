// `nova bench train`: training throughput of the bundled model's shape (the preset's train.scratch
// architecture and batch) on a labelled dataset. Runs the trainer for a fixed number of optimiser
// steps, --repeats times, from the same seeded scratch model, and prints pairs/s (min / median /
// max), the FLOPs of one training pair (forward + backward ≈ 3 × forward, counted from the shapes
// and the mean prompt length), the GFLOP/s reached, and its share of the matmul peak measured in
// the same run at the same GEMM shapes (F::linear of [rows, in] × [out, in]ᵀ for every linear layer
// of the step, weighted by its FLOPs: gemm_peak.hpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "cli.hpp"
#include "gemm_peak.hpp"
#include "scoped_temp_dir.hpp"
#include "nova/core/error.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/preset.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/prompt.hpp"
#include "nova/model/tokenizer.hpp"
#include "nova/train/sample_miner.hpp"
#include "nova/train/scratch_model.hpp"
#include "nova/train/train_config.hpp"
#include "nova/train/trainer.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int run_bench_train(int argc, char** argv) {
  nova::cli::Args args("bench train",
                       "Training throughput of the preset's scratch model shape: pairs/s over --repeats runs of\n"
                       "--steps optimiser steps each, GFLOP/s, and the share of the matmul peak measured in this\n"
                       "run at the step's GEMM shapes.");
  args.option("config", "YAML", "preset with a train: section", "configs/kitti.yaml")
      .option("data", "DIR", "labelled dataset folder", std::nullopt, true)
      .option("detector", "NAME", "detector (default: train.detector)")
      .option("steps", "N", "optimiser steps per run", "40")
      .option("repeats", "N", "runs (min / median / max reported)", "3")
      .option("threads", "N", "torch threads", "1")
      .flag("bf16", "train under bf16 autocast (the peak is then measured in bf16)");
  if (!args.parse(argc, argv)) return 0;
  const int steps = args.get_int("steps"), repeats = args.get_int("repeats"), threads = args.get_int("threads");
  if (steps < 1 || steps > 100000) throw nova::Error("--steps must be in [1, 100000]");
  if (repeats < 1 || repeats > 100) throw nova::Error("--repeats must be in [1, 100]");
  if (threads < 1 || threads > 256) throw nova::Error("--threads must be in [1, 256]");

  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  nova::train::TrainConfig config = nova::train::parse_train_config(preset);
  if (args.has("detector")) config.detector = args.get("detector");
  config.val_sequences.clear();
  config.mining.ratio_on_policy = 0;  // the mined pairs only: the step is the same either way
  auto format = nova::make_dataset_format(preset.dataset);
  nova::DatasetReadOptions ro;
  ro.detector = config.detector;
  ro.load_labels = ro.require_labels = true;
  std::vector<nova::Sequence> sequences = format->read(args.get("data"), preset, ro);
  torch::set_num_threads(threads);

  const nova::cli::ScopedTempDir scratch("nova-bench-train-");
  const fs::path& work = scratch.path();
  fs::create_directories(work);
  const std::string init = (work / "init").string();
  nova::train::write_scratch_model(init, config.scratch_arch, preset.split, config.mining.seed);

  // Mean prompt length of the mined pairs (tokens), for the FLOP count.
  const auto lm = nova::model::NovaLm::load(init);
  const nova::train::SampleMiner miner(sequences, preset.split, config.mining);
  nova::model::PromptOptions popt;
  popt.history_length = config.mining.history_length;
  popt.hybrid = config.mining.hybrid_prompting;
  double tokens = 0, boxes = 0;
  int sampled = 0;
  {
    auto stream = miner.stream(0);
    nova::train::PairSample s;
    while (sampled < 200 && stream.next(s)) {
      const std::string text = nova::model::serialize_prompt(s.history, s.candidate, preset.split, popt);
      tokens += static_cast<double>(lm->tokenizer->encode(text).size()) + 1;  // + the decision token
      boxes += static_cast<double>(nova::model::shown_history(s.history, popt).size()) + 1;
      ++sampled;
    }
  }
  if (sampled == 0) throw nova::Error(args.get("data") + ": no training pair could be mined");
  tokens /= sampled;
  boxes /= sampled;

  const auto& a = config.scratch_arch;
  const int64_t d = a.hidden_size, head_dim = a.hidden_size / a.num_heads, kv = head_dim * a.num_kv_heads;
  const int64_t batch = config.scratch_optim.batch;
  const int64_t rows = static_cast<int64_t>(batch * tokens), box_rows = static_cast<int64_t>(batch * boxes);
  const double L = a.num_layers;
  // count: products per pair, each over one row (FLOPs per pair = count · 2 · in · out).
  auto per_row = [](const char* what, int64_t r, int64_t in, int64_t out, double count) {
    return nova::cli::GemmShape{what, r, in, out, count / static_cast<double>(r)};
  };
  const std::vector<nova::cli::GemmShape> gemms = {
      per_row("q/o proj", rows, d, d, 2 * L * tokens),
      per_row("k/v proj", rows, d, kv, 2 * L * tokens),
      per_row("mlp gate/up", rows, d, a.intermediate_size, 2 * L * tokens),
      per_row("mlp down", rows, a.intermediate_size, d, L * tokens),
      per_row("encoder 9→1024", box_rows, 9, 1024, boxes),
      per_row("encoder 1024→1024", box_rows, 1024, 1024, boxes),
      per_row("encoder 1024→d", box_rows, 1024, d, boxes),
      per_row("lm head (1 position)", batch, d, lm->lm->config.vocab_size, 1),
  };
  const double attention_flops = 4.0 * L * tokens * tokens * d;  // scores and values (causal: an upper bound)
  std::printf("bench train: preset %s, %zu sequences, %d thread(s); model hidden %lld, %d layers, vocab %lld; "
              "batch %lld; %.1f tokens and %.1f boxes per pair\n",
              preset.path.c_str(), sequences.size(), threads, static_cast<long long>(d), a.num_layers,
              static_cast<long long>(lm->lm->config.vocab_size),
              static_cast<long long>(batch), tokens, boxes);
  double forward_flops = attention_flops;
  for (const auto& g : gemms) forward_flops += g.flops();
  const bool bf16 = args.get_flag("bf16");
  const double shape_peak = nova::cli::shape_peak_gflops(
      gemms, bf16 ? torch::kBFloat16 : torch::kFloat32,
      std::string("GEMM shapes of the step (F::linear ") + (bf16 ? "bf16" : "fp32") + ", this run):");
  const double pair_flops = 3.0 * forward_flops;  // forward + backward
  std::printf("one training pair: %.3f GFLOP (forward + backward); matmul peak at these shapes: %.1f GFLOP/s\n",
              pair_flops / 1e9, shape_peak);

  std::vector<double> rates;
  for (int r = -1; r < repeats; ++r) {  // run −1: warm-up (allocator, thread pool), not counted
    nova::train::TrainerOptions opt;
    opt.init_dir = init;
    opt.init_label = "scratch";
    opt.out_dir = (work / ("run" + std::to_string(r + 1))).string();
    opt.method = nova::train::TrainMethod::Full;
    opt.threads = threads;
    opt.bf16 = bf16;
    opt.progress = false;
    opt.max_steps = r < 0 ? std::min(steps, 5) : steps;
    opt.export_model = false;
    const auto t0 = Clock::now();
    nova::train::train_model(config, preset.split, sequences, {}, opt);
    const double s = seconds_since(t0);
    if (r < 0) continue;
    const double pairs = static_cast<double>(steps) * batch * config.scratch_optim.accumulation;
    rates.push_back(pairs / s);
    std::printf("  run %d: %d steps, %.0f pairs in %.2f s: %.1f pairs/s\n", r + 1, steps, pairs, s, pairs / s);
  }
  std::sort(rates.begin(), rates.end());
  const double median = rates[rates.size() / 2];
  std::printf("pairs/s min %.1f / median %.1f / max %.1f; median %.1f GFLOP/s = %s\n", rates.front(), median,
              rates.back(), median * pair_flops / 1e9,
              nova::cli::share_of_peak(median * pair_flops / 1e9, shape_peak).c_str());
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("bench", "train", "training pairs/s on the scratch model's shape, vs the matmul peak at its GEMM shapes",
                run_bench_train);
