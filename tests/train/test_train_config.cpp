// The `train:` section read by its key tables: the JSON record checkpoints compare is the one
// earlier releases wrote, every key round-trips through format_train_config, and a bad value or
// an unknown key is one line naming the file and the key.
#include <gtest/gtest.h>

#include <string>

#include "preset_file.hpp"
#include "nova/train/train_config.hpp"

using namespace nova;
using namespace nova::train;

namespace {

TrainConfig parse(const std::string& body) {
  return nova::testing::with_preset("t.yaml", body, [](const DatasetPreset& p) { return parse_train_config(p); });
}

std::string error_of(const std::string& body) {
  return nova::testing::preset_error("t.yaml", body, [](const DatasetPreset& p) { parse_train_config(p); });
}

// Both JSON records: every parsed value, at full precision.
std::string json_of(const TrainConfig& c) {
  return train_config_json(c, TrainMethod::Lora).dump() + "\n" + train_config_json(c, TrainMethod::Full).dump();
}

TrainConfig from_preset(const std::string& name) {
  return parse_train_config(load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/" + name));
}

}  // namespace

// Checkpoints hold this record and refuse a resume under another: its keys, types and values are
// those of the hand-written record the tables replaced (nuscenes.yaml's on_policy_cells: gated is
// recorded because it is not the default; the default is left out, so older checkpoints resume).
TEST(TrainConfigKeys, TheJsonRecordIsTheOneCheckpointsHold) {
  EXPECT_EQ(
      train_config_json(from_preset("kitti.yaml"), TrainMethod::Lora).dump(),
      R"({"detector":"pointrcnn","geometry_frame":"track_extrapolated","gt_score":1.0,"hard_k":3,"history_length":3,)"
      R"("hybrid_prompting":true,"jitter":{"centre":0.2,"size":0.02,"yaw":0.02},"local_radius":4.0,)"
      R"("lora":{"accumulation":8,"alpha":32.0,"batch":4,"clip":1.0,"dropout":0.0,"epochs":8,"lr_head":0.0002,)"
      R"("lr_lm":5e-05,"max_samples_per_epoch":0,"quality_weight":1.0,"r":16,"warmup":0.1,"weight_decay":0.0},)"
      R"("match":{"distance":2.0,"iou":0.25,"metric":"iou_3d","same_class":true},"max_history_gap":4,"method":"lora",)"
      R"("ratios":{"hard":0.4,"local":0.0,"on_policy":0.0,"positive":0.5,"random":0.1},"seed":0,"source":"detections",)"
      R"("train_sequences":["0000","0002","0003","0004","0005","0007","0009"],"val_samples":2000,)"
      R"("val_sequences":["0011","0017","0020"]})");
  EXPECT_EQ(
      train_config_json(from_preset("nuscenes.yaml"), TrainMethod::Full).dump(),
      R"({"detector":"sim_ov","geometry_frame":"absolute","gt_score":1.0,"hard_k":3,"history_length":3,)"
      R"("hybrid_prompting":true,"jitter":{"centre":0.2,"size":0.02,"yaw":0.02},"local_radius":4.0,)"
      R"("match":{"distance":2.0,"iou":0.25,"metric":"centre_distance","same_class":false},"max_history_gap":4,)"
      R"("method":"full","on_policy_cells":"gated","ratios":{"hard":0.4,"local":0.0,"on_policy":1.0,"positive":0.5,"random":0.1},)"
      R"("scratch":{"accumulation":2,"arch":{"hidden_size":128,"intermediate_size":256,"num_heads":4,"num_kv_heads":2,)"
      R"("num_layers":2,"vocab_size":1000},"batch":16,"clip":1.0,"epochs":20,"lr_head":0.001,"lr_lm":0.001,)"
      R"("max_samples_per_epoch":7200,"quality_weight":1.0,"warmup":0.1,"weight_decay":0.0},"seed":0,)"
      R"("source":"detections","train_sequences":[],"val_samples":2000,"val_sequences":[]})");
  EXPECT_TRUE(train_config_json(TrainConfig{}, TrainMethod::Lora)["seed"].is_number_unsigned());
}

TEST(TrainConfigKeys, EveryKeyRoundTripsThroughTheDump) {
  const TrainConfig c = parse(R"(train:
  seed: 7
  source: gt
  detector: sim_ov
  match: {metric: centre_distance, iou: 0.5, distance: 1.5, same_class: false}
  history_length: 4
  max_history_gap: 6
  ratios: {positive: 0.25, hard: 0.125, local: 0.5, random: 0.0625, on_policy: 2}
  hard_k: 5
  local_radius: 6.5
  jitter: {centre: 0.25, size: 0.03, yaw: 0.05}
  hybrid_prompting: false
  geometry_frame: track_relative
  gt_score: 0.75
  train_sequences: ["0001", "0002"]
  val_sequences: ["0003"]
  val_samples: 300
  lora: {r: 8, alpha: 16.5, dropout: 0.125, lr_lm: 1.0e-4, lr_head: 3.0e-4, weight_decay: 0.01, warmup: 0.2, clip: 0,
         batch: 2, accumulation: 3, epochs: 2, max_samples_per_epoch: 100, quality_weight: 0.5}
  scratch: {hidden_size: 64, num_layers: 3, num_heads: 8, num_kv_heads: 4, intermediate_size: 100, vocab_size: 500,
            lr_lm: 0.002, lr_head: 0.004, weight_decay: 0.1, warmup: 0.3, clip: 2, batch: 5, accumulation: 6, epochs: 7,
            max_samples_per_epoch: 800, quality_weight: 2}
)");
  EXPECT_EQ(c.mining.seed, 7u);
  EXPECT_EQ(c.mining.source, BoxSource::GroundTruth);
  EXPECT_EQ(c.mining.geometry_frame, model::GeometryFrame::TrackRelative);
  EXPECT_EQ(c.scratch_arch.num_kv_heads, 4);
  EXPECT_EQ(c.lora_optim.max_samples_per_epoch, 100);
  const TrainConfig back = parse(format_train_config(c));
  EXPECT_EQ(json_of(back), json_of(c));
  EXPECT_EQ(format_train_config(back), format_train_config(c));
  EXPECT_EQ(json_of(parse(format_train_config(TrainConfig{}))), json_of(TrainConfig{}));
  for (const char* name : {"kitti.yaml", "nuscenes.yaml"}) {
    const TrainConfig p = from_preset(name);
    EXPECT_EQ(json_of(parse(format_train_config(p))), json_of(p)) << name;
  }
}

TEST(TrainConfigKeys, BadValuesAreOneLineNamingFileAndKey) {
  EXPECT_EQ(error_of("train: {seed: -1}\n"), "t.yaml: train.seed: must be >= 0");
  EXPECT_EQ(error_of("train: {source: lidar}\n"), "t.yaml: train.source: expected detections or gt, got 'lidar'");
  EXPECT_EQ(error_of("train: {match: {metric: foo}}\n"),
            "t.yaml: train.match.metric: expected iou_3d or centre_distance, got 'foo'");
  EXPECT_EQ(error_of("train: {history_length: 0}\n"), "t.yaml: train.history_length: must be >= 1");
  EXPECT_EQ(error_of("train: {ratios: {hard: -1}}\n"), "t.yaml: train.ratios.hard: must be >= 0");
  EXPECT_EQ(error_of("train: {ratios: {on_policy: 1001}}\n"), "t.yaml: train.ratios.on_policy: must be in [0, 1000]");
  EXPECT_EQ(error_of("train: {jitter: {yaw: .nan}}\n"), "t.yaml: train.jitter.yaw: must be finite");
  EXPECT_EQ(error_of("train: {geometry_frame: relative}\n"),
            "t.yaml: train.geometry_frame: expected absolute, track_relative or track_extrapolated, got 'relative'");
  EXPECT_EQ(error_of("train: {train_sequences: 3}\n"), "t.yaml: train.train_sequences: expected a list of strings");
  EXPECT_EQ(error_of("train: {val_samples: 5000000000}\n"), "t.yaml: train.val_samples: must be <= 2147483647");
  EXPECT_EQ(error_of("train: {lora: {r: 0}}\n"), "t.yaml: train.lora.r: must be >= 1");
  EXPECT_EQ(error_of("train: {lora: {dropout: 1}}\n"), "t.yaml: train.lora.dropout: must be in [0, 1)");
  EXPECT_EQ(error_of("train: {lora: {lr_head: -1}}\n"), "t.yaml: train.lora.lr_head: must be >= 0");
  EXPECT_EQ(error_of("train: {lora: {warmup: 1.5}}\n"), "t.yaml: train.lora.warmup: must be in [0, 1]");
  EXPECT_EQ(error_of("train: {scratch: {batch: 0}}\n"), "t.yaml: train.scratch.batch: must be >= 1");
  EXPECT_EQ(error_of("train: {scratch: {hidden_size: 0}}\n"), "t.yaml: train.scratch.hidden_size: must be >= 1");
  EXPECT_EQ(error_of("train: {scratch: {vocab_size: 299}}\n"), "t.yaml: train.scratch.vocab_size: must be >= 300");
  EXPECT_EQ(error_of("train: {scratch: {num_heads: 3}}\n"),
            "t.yaml: train.scratch: num_heads must divide hidden_size and num_kv_heads num_heads");
}

TEST(TrainConfigKeys, UnknownKeysAreErrorsAtEveryLevel) {
  EXPECT_EQ(error_of("train: {ratio: 1}\n"), "t.yaml: train.ratio: unknown key");
  EXPECT_EQ(error_of("train: {match: {sam_class: true}}\n"), "t.yaml: train.match.sam_class: unknown key");
  EXPECT_EQ(error_of("train: {jitter: {x: 1}}\n"), "t.yaml: train.jitter.x: unknown key");
  EXPECT_EQ(error_of("train: {lora: {hidden_size: 3}}\n"), "t.yaml: train.lora.hidden_size: unknown key");
  EXPECT_EQ(error_of("train: {scratch: {r: 3}}\n"), "t.yaml: train.scratch.r: unknown key");
}
