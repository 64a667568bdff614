#pragma once
// The NOVA trainer (docs/design.md §1.4): mines pairs from labelled sequences, optimises
// CE(" Yes"/" No") + w·MSE(quality) with AdamW (parameter groups, warm-up + cosine, gradient
// accumulation, clipping), validates each epoch (pair accuracy, ROC-AUC), checkpoints
// atomically (every epoch, optionally every N steps) and exports a Hugging Face model directory.
//  * Full (small model from scratch): every weight trains.
//  * LoRA (pretrained --init): base frozen, LoRA on q/k/v/o + embeddings + LM head + encoder + head.
// Data parallel: with WORLD_SIZE > 1 each rank computes its slice of every optimiser step's
// samples and gradients are averaged (distributed.hpp) — the same update as one process.
#include <optional>
#include <string>
#include <vector>

#include "nova/train/pair_sample.hpp"

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/train/distributed.hpp"
#include "nova/train/train_config.hpp"

namespace nova::train {

struct TrainerOptions {
  std::string init_dir;         // HF directory to start from (config.json, model.safetensors, tokenizer.json)
  std::string init_label;       // what the run started from, recorded in the config ("scratch", a path)
  std::string out_dir;          // model directory written (checkpoint/ inside)
  TrainMethod method = TrainMethod::Full;
  bool resume = false;
  int threads = 2;              // torch intra-op threads
  bool bf16 = false;            // bf16 autocast for forward/backward (f32 master weights)
  long checkpoint_every = 0;    // also checkpoint every N optimiser steps (0: per epoch only)
  long max_steps = 0;           // stop after this many optimiser steps of the whole run (0: no limit);
                                // a checkpoint is written there, so `--resume` continues
  bool progress = true;         // progress bar on stderr (rank 0)
  bool export_model = true;     // write the HF model directory into out_dir after each epoch
  DistributedEnv distributed;   // single process by default
  // On-policy pairs (train/on_policy_pairs.hpp) mixed in at mining.ratio_on_policy; empty: none.
  std::vector<PairSample> on_policy;
};

struct EpochReport {
  int epoch = 0;
  double train_loss = 0, train_ce = 0, train_mse = 0;  // means over the epoch's samples
  double val_accuracy = -1, val_auc = -1;              // −1: no validation data
  long val_pairs = 0;
  double seconds = 0;
};

struct TrainResult {
  std::vector<EpochReport> epochs;  // epochs finished in this invocation
  long global_step = 0;
  bool finished = false;            // all epochs done (false when stopped by max_steps)
  std::vector<double> step_losses;  // mean loss of every optimiser step run in this invocation
};

// Runs (or resumes) training. Throws nova::Error on bad data or files; the out_dir is never left
// with a half-written checkpoint or model.
TrainResult train_model(const TrainConfig& config, const ClassSplit& split, std::vector<Sequence> train_sequences,
                        std::vector<Sequence> val_sequences, const TrainerOptions& options);

// The optimiser settings a method uses (LoRA: the release's, Full: the small model's own).
const OptimConfig& optim_for(const TrainConfig& c, TrainMethod m);

}  // namespace nova::train
