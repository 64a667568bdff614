#include "nova/train/train_config.hpp"

#include "nova/core/error.hpp"
#include "nova/data/config_keys.hpp"

namespace nova::train {

namespace {

using T = TrainConfig;
using M = MiningConfig;
using O = OptimConfig;
using A = ScratchArch;

// train.match: how a detection is tied to ground truth (its training label).
const ConfigKeys<M>& match_keys() {
  static const ConfigKeys<M> keys = {
      enum_key<M, MatchMetric>("metric", [](M& m) -> MatchMetric& { return m.match_metric; },
                               {{"iou_3d", MatchMetric::Iou3d}, {"centre_distance", MatchMetric::CentreDistance}},
                               "3D IoU >= iou, or bird's-eye-view centre distance <= distance"),
      number_key<M>("iou", [](M& m) -> double& { return m.match_iou; }, -kNoMax, kNoMax, "[IoU] for iou_3d"),
      number_key<M>("distance", [](M& m) -> double& { return m.match_distance; }, -kNoMax, kNoMax,
                    "[m] for centre_distance"),
      bool_key<M>("same_class", [](M& m) -> bool& { return m.match_same_class; },
                  "tie a detection only to ground truth of its own label; false: a car called \"truck\" is still the car"),
  };
  return keys;
}

// train.ratios: how often each kind of pair is drawn (normalised; need not sum to 1).
const ConfigKeys<M>& ratio_keys() {
  static const ConfigKeys<M> keys = {
      number_key<M>("positive", [](M& m) -> double& { return m.ratio_positive; }, 0, kNoMax,
                    "the track's own next box, jittered"),
      number_key<M>("hard", [](M& m) -> double& { return m.ratio_hard; }, 0, kNoMax,
                    "one of the hard_k nearest other identities"),
      number_key<M>("local", [](M& m) -> double& { return m.ratio_local; }, 0, kNoMax,
                    "any other identity within local_radius"),
      number_key<M>("random", [](M& m) -> double& { return m.ratio_random; }, 0, kNoMax, "any other identity"),
      number_key<M>("on_policy", [](M& m) -> double& { return m.ratio_on_policy; }, 0, 1000,
                    "pairs the kinematic tracker itself asks about on the training sequences, labelled by GT (ours)"),
  };
  return keys;
}

// train.jitter: σ of the noise on positives' boxes.
const ConfigKeys<M>& jitter_keys() {
  static const ConfigKeys<M> keys = {
      number_key<M>("centre", [](M& m) -> double& { return m.jitter_centre; }, 0, kNoMax, "on each centre axis [m]"),
      number_key<M>("size", [](M& m) -> double& { return m.jitter_size; }, 0, kNoMax, "on l, w, h [m]"),
      number_key<M>("yaw", [](M& m) -> double& { return m.jitter_yaw; }, 0, kNoMax, "[rad]"),
  };
  return keys;
}

// `train:` (besides lora and scratch). Table order is the order the keys are read in.
const ConfigKeys<T>& train_keys() {
  static const ConfigKeys<T> keys = {
      int_key<T>("seed", [](T& c) -> uint64_t& { return c.mining.seed; }, 0, "seed of the sample miner and the model"),
      enum_key<T, BoxSource>("source", [](T& c) -> BoxSource& { return c.mining.source; },
                             {{"detections", BoxSource::Detections}, {"gt", BoxSource::GroundTruth}},
                             "boxes of the pairs: detections tied to ground truth, or jittered ground-truth boxes"),
      string_key<T>("detector", [](T& c) -> std::string& { return c.detector; }, "folder name", "",
                    "the detection folder the pairs come from"),
      block_key<T>("match", [](T& c) -> M& { return c.mining; }, match_keys(),
                   "how a detection is tied to ground truth (its training label)"),
      int_key<T>("history_length", [](T& c) -> int& { return c.mining.history_length; }, 1,
                 "L, observations shown before the candidate"),
      int_key<T>("max_history_gap", [](T& c) -> int& { return c.mining.max_history_gap; }, 1,
                 "a history older than this before the candidate is a dead track [frames]"),
      block_key<T>("ratios", [](T& c) -> M& { return c.mining; }, ratio_keys(),
                   "how often each kind of pair is drawn (normalised)"),
      enum_key<T, M::OnPolicyCells>("on_policy_cells", [](T& c) -> M::OnPolicyCells& { return c.mining.on_policy_cells; },
                                    {{"accepted", M::OnPolicyCells::Accepted}, {"gated", M::OnPolicyCells::Gated}},
                                    "on-policy pairs: the cells the kinematic scorer accepts, or every cell inside the "
                                    "tracker's gate (for lm.kinematic_prior.rescue; ours)"),
      int_key<T>("hard_k", [](T& c) -> int& { return c.mining.hard_k; }, 1,
                 "a hard negative is drawn among this many nearest other identities"),
      number_key<T>("local_radius", [](T& c) -> double& { return c.mining.local_radius; }, -kNoMax, kNoMax,
                    "a local negative lies within this centre distance [m]"),
      block_key<T>("jitter", [](T& c) -> M& { return c.mining; }, jitter_keys(), "σ of the noise on positives' boxes"),
      bool_key<T>("hybrid_prompting", [](T& c) -> bool& { return c.mining.hybrid_prompting; },
                  "Novel and unlisted labels shown as Unknown"),
      bool_key<T>("discard_novel", [](T& c) -> bool& { return c.mining.discard_novel; },
                  "Novel objects left out of training altogether (the paper's Table V alternative to hybrid prompting)"),
      enum_key<T, model::GeometryMode>("geometry", [](T& c) -> model::GeometryMode& { return c.mining.geometry; },
                                       {{"box", model::GeometryMode::BoxToken}, {"text", model::GeometryMode::Text}},
                                       "boxes as <box> embeddings (the method) or numbers in the text; lm.geometry must match"),
      enum_key<T, model::GeometryFrame>(
          "geometry_frame", [](T& c) -> model::GeometryFrame& { return c.mining.geometry_frame; },
          enum_words({model::GeometryFrame::Absolute, model::GeometryFrame::TrackRelative,
                      model::GeometryFrame::TrackExtrapolated}),
          "frame of the Geometry Encoder's features: absolute (the release), relative to the track's last box, or "
          "the candidate relative to the track's constant-velocity extrapolation (both ours)"),
      number_key<T>("gt_score", [](T& c) -> double& { return c.mining.gt_score; }, -kNoMax, kNoMax,
                    "detector score given to ground-truth boxes (source: gt)"),
      string_list_key<T>("train_sequences", [](T& c) -> std::vector<std::string>& { return c.train_sequences; },
                         "sequences trained on; empty = every sequence not in val_sequences"),
      string_list_key<T>("val_sequences", [](T& c) -> std::vector<std::string>& { return c.val_sequences; },
                         "sequences validated on"),
      int_key<T>("val_samples", [](T& c) -> long& { return c.val_samples; }, 0, "pairs drawn for each validation"),
  };
  return keys;
}

// The optimiser keys of train.lora and train.scratch (each with its own defaults).
const ConfigKeys<O>& optim_keys() {
  static const ConfigKeys<O> keys = {
      number_key<O>("lr_lm", [](O& o) -> double& { return o.lr_lm; }, 0, kNoMax,
                    "learning rate of the decoder's trained parameters"),
      number_key<O>("lr_head", [](O& o) -> double& { return o.lr_head; }, 0, kNoMax,
                    "learning rate of the Geometry Encoder and the quality head"),
      number_key<O>("weight_decay", [](O& o) -> double& { return o.weight_decay; }, 0, kNoMax, "AdamW decoupled decay"),
      number_key<O>("warmup", [](O& o) -> double& { return o.warmup; }, 0, 1,
                    "share of the optimiser steps with linear warm-up (then cosine to 0)"),
      number_key<O>("clip", [](O& o) -> double& { return o.clip; }, -kNoMax, kNoMax,
                    "global gradient-norm clip; <= 0 = off"),
      int_key<O>("batch", [](O& o) -> int& { return o.batch; }, 1, "samples per forward (micro-batch)"),
      int_key<O>("accumulation", [](O& o) -> int& { return o.accumulation; }, 1, "micro-batches per optimiser step"),
      int_key<O>("epochs", [](O& o) -> int& { return o.epochs; }, 1, "passes over the anchors"),
      int_key<O>("max_samples_per_epoch", [](O& o) -> long& { return o.max_samples_per_epoch; }, 0,
                 "0 = every anchor once per epoch"),
      number_key<O>("quality_weight", [](O& o) -> double& { return o.quality_weight; }, 0, kNoMax,
                    "loss = cross-entropy + quality_weight · MSE of the quality head"),
  };
  return keys;
}

// train.lora's own keys (with the optimiser keys).
const ConfigKeys<T>& lora_keys() {
  static const ConfigKeys<T> keys = {
      int_key<T>("r", [](T& c) -> int& { return c.lora_r; }, 1, "LoRA rank (on q, k, v, o; the base is frozen)"),
      number_key<T>("alpha", [](T& c) -> double& { return c.lora_alpha; }, -kNoMax, kNoMax, "LoRA scale α"),
      number_key<T>("dropout", [](T& c) -> double& { return c.lora_dropout; },
                    NumberRange{.min = 0, .max = 1, .open_max = true}, "LoRA dropout"),
  };
  return keys;
}

// train.scratch's model shape (with the optimiser keys).
const ConfigKeys<A>& arch_keys() {
  static const ConfigKeys<A> keys = {
      int_key<A>("hidden_size", [](A& a) -> int& { return a.hidden_size; }, 1, "decoder width"),
      int_key<A>("num_layers", [](A& a) -> int& { return a.num_layers; }, 1, "decoder layers"),
      int_key<A>("num_heads", [](A& a) -> int& { return a.num_heads; }, 1, "attention heads (divide hidden_size)"),
      int_key<A>("num_kv_heads", [](A& a) -> int& { return a.num_kv_heads; }, 1, "key/value heads (divide num_heads)"),
      int_key<A>("intermediate_size", [](A& a) -> int& { return a.intermediate_size; }, 1, "MLP width"),
      int_key<A>("vocab_size", [](A& a) -> int& { return a.vocab_size; }, 300,
                 "byte-level BPE vocabulary: 256 bytes + merges + `<box>`"),
  };
  return keys;
}

nlohmann::json to_json(const ConfigValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, ConfigFields>) {
          nlohmann::json j = nlohmann::json::object();
          for (const auto& [name, x] : v) j[name] = to_json(x);
          return j;
        } else {
          return v;
        }
      },
      value.v);
}

nlohmann::json to_json(const ConfigFields& fields) { return to_json(ConfigValue{fields}); }

}  // namespace

TrainConfig parse_train_config(const DatasetPreset& preset) {
  TrainConfig c;
  const YAML::Node n = preset.section("train");
  if (!n) return c;
  const std::string& path = preset.path;
  check_known_keys(n, path, "train", joined_names({train_keys().names(), {"lora", "scratch"}}));
  train_keys().apply(n, path, "train", c);
  if (const YAML::Node l = n["lora"]) {
    check_known_keys(l, path, "train.lora", joined_names({optim_keys().names(), lora_keys().names()}));
    optim_keys().apply(l, path, "train.lora", c.lora_optim);
    lora_keys().apply(l, path, "train.lora", c);
  }
  if (const YAML::Node sc = n["scratch"]) {
    check_known_keys(sc, path, "train.scratch", joined_names({optim_keys().names(), arch_keys().names()}));
    optim_keys().apply(sc, path, "train.scratch", c.scratch_optim);
    arch_keys().apply(sc, path, "train.scratch", c.scratch_arch);
    const ScratchArch& a = c.scratch_arch;
    if (a.hidden_size % a.num_heads != 0 || a.num_heads % a.num_kv_heads != 0)
      throw Error(path + ": train.scratch: num_heads must divide hidden_size and num_kv_heads num_heads");
  }
  return c;
}

nlohmann::json train_config_json(const TrainConfig& c, TrainMethod method) {
  nlohmann::json j = to_json(train_keys().values(c));
  // Recorded only when not the default, so that checkpoints and models written before the key
  // existed keep their record (a resume compares it).
  if (c.mining.geometry == model::GeometryMode::BoxToken) j.erase("geometry");
  if (!c.mining.discard_novel) j.erase("discard_novel");
  if (c.mining.on_policy_cells == MiningConfig::OnPolicyCells::Accepted) j.erase("on_policy_cells");
  j["method"] = method == TrainMethod::Lora ? "lora" : "full";
  if (method == TrainMethod::Lora) {
    j["lora"] = to_json(optim_keys().values(c.lora_optim));
    j["lora"].update(to_json(lora_keys().values(c)));
  } else {
    j["scratch"] = to_json(optim_keys().values(c.scratch_optim));
    j["scratch"]["arch"] = to_json(arch_keys().values(c.scratch_arch));
  }
  return j;
}

std::string format_train_config(const TrainConfig& c) {
  return "train:\n" + train_keys().write(c, "  ") + "  lora: {" + optim_keys().write_inline(c.lora_optim) + ", " +
         lora_keys().write_inline(c) + "}\n  scratch: {" + optim_keys().write_inline(c.scratch_optim) + ", " +
         arch_keys().write_inline(c.scratch_arch) + "}\n";
}

std::string train_config_reference() {
  const TrainConfig defaults;
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + train_keys().reference_rows() +
         block_reference_row("lora", "LoRA on a pretrained `--init` (the release): the adapter, and the optimiser") +
         lora_keys().reference_rows("lora.") + optim_keys().reference_rows("lora.", defaults.lora_optim) +
         block_reference_row("scratch", "a small model from scratch (no `--init`): every weight trains") +
         optim_keys().reference_rows("scratch.", defaults.scratch_optim) + arch_keys().reference_rows("scratch.");
}

}  // namespace nova::train
