#pragma once
// The resumable state of a training run, kept in OUT/checkpoint/ and replaced atomically (built
// in OUT/.checkpoint.tmp, then renamed over) so a kill at any moment leaves either the previous
// checkpoint or the new one, never a mix:
//   trainer_state.json     position (epoch, step in epoch, global step), the loss sums of the
//                          epoch in progress, the effective config, per-epoch history
//   weights.safetensors    every parameter of the decoder ("lm.<name>") and head ("head.<name>"), f32
//   optimizer.safetensors  AdamW moments ("exp_avg.<name>", "exp_avg_sq.<name>") and torch's CPU
//                          generator state ("rng.torch_cpu", U8)
// The model a run produces is exported separately, as a Hugging Face directory, into OUT/.
#include <string>

#include <nlohmann/json.hpp>

#include "nova/model/nova_lm.hpp"
#include "nova/train/adamw.hpp"

namespace nova::train {

struct TrainPosition {
  int epoch = 0;          // epoch in progress (== epochs when the run is complete)
  long step_in_epoch = 0; // optimiser steps already done in that epoch
  long global_step = 0;
};

// Sums over the steps done so far of the epoch in progress, so an epoch resumed mid-way reports
// its loss over all its steps, not only the resumed ones (weights: pairs).
struct EpochSums {
  double loss = 0, ce = 0, mse = 0, pairs = 0;
};

struct CheckpointState {
  TrainPosition position;
  EpochSums epoch_sums;    // of position.epoch's first step_in_epoch steps
  nlohmann::json config;   // train_config_json of the run that wrote it
  nlohmann::json history = nlohmann::json::array();  // one object per finished epoch
};

inline constexpr const char* kCheckpointDir = "checkpoint";

// Writes OUT/checkpoint atomically.
void save_checkpoint(const std::string& out_dir, const CheckpointState& state, model::NovaLm& m, const AdamW& opt);

// True when OUT/checkpoint (or a left-over of an interrupted swap) exists.
bool has_checkpoint(const std::string& out_dir);

// Reads the state and restores weights + optimizer + torch RNG into `m` / `opt`. Refuses (nova::Error
// naming the file) unreadable files, a different config (naming the first differing key), missing
// or mis-shaped tensors.
CheckpointState load_checkpoint(const std::string& out_dir, const nlohmann::json& expected_config, model::NovaLm& m,
                                AdamW& opt);

}  // namespace nova::train
