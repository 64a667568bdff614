#pragma once
// Effective configuration of `nova train`: the preset's `train:` section (unknown keys are
// errors) with the release's values as defaults, overridden by command-line flags.
//
//   train:
//     seed: 0
//     source: detections            # detections | gt (jittered ground-truth boxes only)
//     detector: pointrcnn
//     match: {metric: iou_3d, iou: 0.25, distance: 2.0, same_class: true}   # metric: iou_3d | centre_distance
//     history_length: 3
//     max_history_gap: 4
//     ratios: {positive: 0.5, hard: 0.4, local: 0.0, random: 0.1}
//     hard_k: 3
//     local_radius: 4.0
//     jitter: {centre: 0.2, size: 0.02, yaw: 0.02}
//     hybrid_prompting: true
//     geometry_frame: absolute      # absolute (release) | track_relative | track_extrapolated (ours)
//     train_sequences: [...]        # empty: every sequence not in val_sequences
//     val_sequences: [...]
//     val_samples: 2000
//     lora:    {r: 16, alpha: 32, dropout: 0, <optimiser keys>}   # LoRA on a pretrained --init
//     scratch: {<optimiser keys>, hidden_size, num_layers, num_heads, num_kv_heads,
//               intermediate_size, vocab_size}                    # all weights train (small model)
//   optimiser keys: lr_lm, lr_head, weight_decay, warmup, clip, batch, accumulation, epochs,
//                   max_samples_per_epoch, quality_weight
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nova/data/preset.hpp"
#include "nova/train/mining_config.hpp"

namespace nova::train {

struct OptimConfig {
  double lr_lm = 5e-5;          // decoder parameters (LoRA adapters, embeddings, LM head; all when full)
  double lr_head = 2e-4;        // Geometry Encoder + quality head
  double weight_decay = 0;      // AdamW decoupled decay
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double warmup = 0.1;          // fraction of optimiser steps with linear warm-up, then cosine to 0
  double clip = 1.0;            // global gradient-norm clip (<= 0: off)
  int batch = 4;                // samples per forward (micro-batch)
  int accumulation = 8;         // micro-batches per optimiser step
  int epochs = 8;
  long max_samples_per_epoch = 0;  // 0: every anchor once per epoch
  double quality_weight = 1.0;  // loss = CE + quality_weight · MSE
  int effective_batch() const { return batch * accumulation; }
};

enum class TrainMethod { Lora, Full };

// Shape of the small model built when `nova train` has no --init (a Qwen2-family decoder with a
// compact byte-level BPE vocabulary trained on NOVA prompts).
struct ScratchArch {
  int hidden_size = 128;
  int num_layers = 2;
  int num_heads = 4;
  int num_kv_heads = 2;
  int intermediate_size = 384;
  int vocab_size = 640;      // 256 bytes + merges + `<box>`
  int corpus_max_frame = 1200;  // prompts of frames 0..max_frame train the vocabulary
};

struct TrainConfig {
  MiningConfig mining;
  std::string detector = "pointrcnn";
  std::vector<std::string> train_sequences, val_sequences;
  long val_samples = 2000;
  // LoRA (release): r 16, α 32, dropout 0 on q/k/v/o; base frozen.
  int lora_r = 16;
  double lora_alpha = 32, lora_dropout = 0;
  OptimConfig lora_optim;
  // Small model from scratch: all weights train, its own named defaults.
  OptimConfig scratch_optim = [] {
    OptimConfig o;
    o.lr_lm = 1e-3;
    o.lr_head = 1e-3;
    o.accumulation = 4;
    return o;
  }();
  ScratchArch scratch_arch;
};

// Parses preset.section("train") (absent = all defaults). Errors name "path: train.key".
TrainConfig parse_train_config(const DatasetPreset& preset);

// The configuration as JSON (printed at the start of a run, stored in checkpoints to refuse a
// resume under a different configuration).
nlohmann::json train_config_json(const TrainConfig& c, TrainMethod method);
// The configuration as a `train:` section (it parses back to the same settings).
std::string format_train_config(const TrainConfig& c);
// The keys' reference table (Markdown), for `nova config keys`.
std::string train_config_reference();

}  // namespace nova::train
