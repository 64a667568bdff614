#include "nova/train/train_config.hpp"

#include "nova/core/error.hpp"

namespace nova::train {

namespace {

const std::vector<std::string> kOptimKeys = {"lr_lm",  "lr_head",      "weight_decay", "warmup",
                                             "clip",   "batch",        "accumulation", "epochs",
                                             "max_samples_per_epoch", "quality_weight"};

void parse_optim(const YAML::Node& n, const std::string& path, const std::string& section, OptimConfig& o,
                 const std::vector<std::string>& extra_keys) {
  if (!n) return;
  std::vector<std::string> keys = kOptimKeys;
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  check_known_keys(n, path, section, keys);
  read_optional(n, "lr_lm", o.lr_lm, path, section);
  read_optional(n, "lr_head", o.lr_head, path, section);
  read_optional(n, "weight_decay", o.weight_decay, path, section);
  read_optional(n, "warmup", o.warmup, path, section);
  read_optional(n, "clip", o.clip, path, section);
  read_optional(n, "batch", o.batch, path, section);
  read_optional(n, "accumulation", o.accumulation, path, section);
  read_optional(n, "epochs", o.epochs, path, section);
  int max_samples = static_cast<int>(o.max_samples_per_epoch);
  read_optional(n, "max_samples_per_epoch", max_samples, path, section);
  o.max_samples_per_epoch = max_samples;
  read_optional(n, "quality_weight", o.quality_weight, path, section);
  auto bad = [&](const std::string& key, const std::string& why) {
    return Error(path + ": " + section + "." + key + ": " + why);
  };
  if (!(o.lr_lm >= 0) || !(o.lr_head >= 0)) throw bad("lr_lm", "learning rates must be >= 0");
  if (!(o.weight_decay >= 0)) throw bad("weight_decay", "must be >= 0");
  if (!(o.warmup >= 0 && o.warmup <= 1)) throw bad("warmup", "must be in [0, 1]");
  if (o.batch < 1) throw bad("batch", "must be >= 1");
  if (o.accumulation < 1) throw bad("accumulation", "must be >= 1");
  if (o.epochs < 1) throw bad("epochs", "must be >= 1");
  if (o.max_samples_per_epoch < 0) throw bad("max_samples_per_epoch", "must be >= 0");
  if (!(o.quality_weight >= 0)) throw bad("quality_weight", "must be >= 0");
}

nlohmann::json optim_json(const OptimConfig& o) {
  return {{"lr_lm", o.lr_lm},       {"lr_head", o.lr_head},   {"weight_decay", o.weight_decay},
          {"warmup", o.warmup},     {"clip", o.clip},         {"batch", o.batch},
          {"accumulation", o.accumulation}, {"epochs", o.epochs},
          {"max_samples_per_epoch", o.max_samples_per_epoch}, {"quality_weight", o.quality_weight}};
}

}  // namespace

TrainConfig parse_train_config(const DatasetPreset& preset) {
  TrainConfig c;
  const YAML::Node n = preset.section("train");
  if (!n) return c;
  const std::string& path = preset.path;
  const std::string sec = "train";
  check_known_keys(n, path, sec,
                   {"seed", "source", "detector", "match", "history_length", "max_history_gap", "ratios", "hard_k",
                    "local_radius", "jitter", "hybrid_prompting", "geometry_frame", "gt_score", "train_sequences", "val_sequences",
                    "val_samples", "lora", "scratch"});
  MiningConfig& m = c.mining;
  int seed = 0;
  read_optional(n, "seed", seed, path, sec);
  if (seed < 0) throw Error(path + ": train.seed: must be >= 0");
  m.seed = static_cast<uint64_t>(seed);
  std::string source = "detections";
  read_optional(n, "source", source, path, sec);
  if (source == "detections")
    m.source = BoxSource::Detections;
  else if (source == "gt")
    m.source = BoxSource::GroundTruth;
  else
    throw Error(path + ": train.source: '" + source + "' is not one of detections, gt");
  read_optional(n, "detector", c.detector, path, sec);
  if (const YAML::Node mt = n["match"]) {
    check_known_keys(mt, path, "train.match", {"metric", "iou", "distance", "same_class"});
    std::string metric = "iou_3d";
    read_optional(mt, "metric", metric, path, "train.match");
    if (metric == "iou_3d")
      m.match_metric = MatchMetric::Iou3d;
    else if (metric == "centre_distance")
      m.match_metric = MatchMetric::CentreDistance;
    else
      throw Error(path + ": train.match.metric: '" + metric + "' is not one of iou_3d, centre_distance");
    read_optional(mt, "iou", m.match_iou, path, "train.match");
    read_optional(mt, "distance", m.match_distance, path, "train.match");
    read_optional(mt, "same_class", m.match_same_class, path, "train.match");
  }
  read_optional(n, "history_length", m.history_length, path, sec);
  read_optional(n, "max_history_gap", m.max_history_gap, path, sec);
  if (m.history_length < 1) throw Error(path + ": train.history_length: must be >= 1");
  if (m.max_history_gap < 1) throw Error(path + ": train.max_history_gap: must be >= 1");
  if (const YAML::Node r = n["ratios"]) {
    check_known_keys(r, path, "train.ratios", {"positive", "hard", "local", "random", "on_policy"});
    read_optional(r, "positive", m.ratio_positive, path, "train.ratios");
    read_optional(r, "hard", m.ratio_hard, path, "train.ratios");
    read_optional(r, "local", m.ratio_local, path, "train.ratios");
    read_optional(r, "random", m.ratio_random, path, "train.ratios");
    read_optional(r, "on_policy", m.ratio_on_policy, path, "train.ratios");
    if (!(m.ratio_on_policy >= 0 && m.ratio_on_policy <= 1000)) throw Error(path + ": train.ratios.on_policy: must be in [0, 1000]");
    for (double v : {m.ratio_positive, m.ratio_hard, m.ratio_local, m.ratio_random})
      if (!(v >= 0)) throw Error(path + ": train.ratios: every ratio must be >= 0");
  }
  read_optional(n, "hard_k", m.hard_k, path, sec);
  if (m.hard_k < 1) throw Error(path + ": train.hard_k: must be >= 1");
  read_optional(n, "local_radius", m.local_radius, path, sec);
  if (const YAML::Node j = n["jitter"]) {
    check_known_keys(j, path, "train.jitter", {"centre", "size", "yaw"});
    read_optional(j, "centre", m.jitter_centre, path, "train.jitter");
    read_optional(j, "size", m.jitter_size, path, "train.jitter");
    read_optional(j, "yaw", m.jitter_yaw, path, "train.jitter");
    for (double v : {m.jitter_centre, m.jitter_size, m.jitter_yaw})
      if (!(v >= 0)) throw Error(path + ": train.jitter: σ must be >= 0");
  }
  read_optional(n, "hybrid_prompting", m.hybrid_prompting, path, sec);
  if (n["geometry_frame"]) {
    std::string f;
    read_optional(n, "geometry_frame", f, path, sec);
    m.geometry_frame = model::parse_geometry_frame(f, path + ": train.geometry_frame");
  }
  read_optional(n, "gt_score", m.gt_score, path, sec);
  read_optional(n, "train_sequences", c.train_sequences, path, sec);
  read_optional(n, "val_sequences", c.val_sequences, path, sec);
  int val_samples = static_cast<int>(c.val_samples);
  read_optional(n, "val_samples", val_samples, path, sec);
  if (val_samples < 0) throw Error(path + ": train.val_samples: must be >= 0");
  c.val_samples = val_samples;
  if (const YAML::Node l = n["lora"]) {
    parse_optim(l, path, "train.lora", c.lora_optim, {"r", "alpha", "dropout"});
    read_optional(l, "r", c.lora_r, path, "train.lora");
    read_optional(l, "alpha", c.lora_alpha, path, "train.lora");
    read_optional(l, "dropout", c.lora_dropout, path, "train.lora");
    if (c.lora_r < 1) throw Error(path + ": train.lora.r: must be >= 1");
    if (!(c.lora_dropout >= 0 && c.lora_dropout < 1)) throw Error(path + ": train.lora.dropout: must be in [0, 1)");
  }
  if (const YAML::Node sc = n["scratch"]) {
    const std::string ss = "train.scratch";
    parse_optim(sc, path, ss, c.scratch_optim,
                {"hidden_size", "num_layers", "num_heads", "num_kv_heads", "intermediate_size", "vocab_size"});
    ScratchArch& a = c.scratch_arch;
    read_optional(sc, "hidden_size", a.hidden_size, path, ss);
    read_optional(sc, "num_layers", a.num_layers, path, ss);
    read_optional(sc, "num_heads", a.num_heads, path, ss);
    read_optional(sc, "num_kv_heads", a.num_kv_heads, path, ss);
    read_optional(sc, "intermediate_size", a.intermediate_size, path, ss);
    read_optional(sc, "vocab_size", a.vocab_size, path, ss);
    for (int v : {a.hidden_size, a.num_layers, a.num_heads, a.num_kv_heads, a.intermediate_size})
      if (v < 1) throw Error(path + ": train.scratch: model sizes must be >= 1");
    if (a.hidden_size % a.num_heads != 0 || a.num_heads % a.num_kv_heads != 0)
      throw Error(path + ": train.scratch: num_heads must divide hidden_size and num_kv_heads num_heads");
    if (a.vocab_size < 300) throw Error(path + ": train.scratch.vocab_size: must be >= 300");
  }
  return c;
}

nlohmann::json train_config_json(const TrainConfig& c, TrainMethod method) {
  const MiningConfig& m = c.mining;
  nlohmann::json j;
  j["method"] = method == TrainMethod::Lora ? "lora" : "full";
  j["seed"] = m.seed;
  j["source"] = m.source == BoxSource::Detections ? "detections" : "gt";
  j["detector"] = c.detector;
  j["match"] = {{"metric", m.match_metric == MatchMetric::Iou3d ? "iou_3d" : "centre_distance"},
                {"iou", m.match_iou},
                {"distance", m.match_distance},
                {"same_class", m.match_same_class}};
  j["history_length"] = m.history_length;
  j["max_history_gap"] = m.max_history_gap;
  j["ratios"] = {{"positive", m.ratio_positive}, {"hard", m.ratio_hard}, {"local", m.ratio_local},
                 {"random", m.ratio_random}, {"on_policy", m.ratio_on_policy}};
  j["hard_k"] = m.hard_k;
  j["local_radius"] = m.local_radius;
  j["jitter"] = {{"centre", m.jitter_centre}, {"size", m.jitter_size}, {"yaw", m.jitter_yaw}};
  j["hybrid_prompting"] = m.hybrid_prompting;
  j["geometry_frame"] = model::to_string(m.geometry_frame);
  j["gt_score"] = m.gt_score;
  j["train_sequences"] = c.train_sequences;
  j["val_sequences"] = c.val_sequences;
  j["val_samples"] = c.val_samples;
  if (method == TrainMethod::Lora) {
    j["lora"] = optim_json(c.lora_optim);
    j["lora"]["r"] = c.lora_r;
    j["lora"]["alpha"] = c.lora_alpha;
    j["lora"]["dropout"] = c.lora_dropout;
  } else {
    j["scratch"] = optim_json(c.scratch_optim);
    const ScratchArch& a = c.scratch_arch;
    j["scratch"]["arch"] = {{"hidden_size", a.hidden_size}, {"num_layers", a.num_layers}, {"num_heads", a.num_heads},
                            {"num_kv_heads", a.num_kv_heads}, {"intermediate_size", a.intermediate_size},
                            {"vocab_size", a.vocab_size}};
  }
  return j;
}

}  // namespace nova::train
