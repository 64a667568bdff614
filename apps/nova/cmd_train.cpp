// `nova train`: trains the NOVA association model on a labelled dataset (docs/design.md §1.4).
// Without --init it builds the small model from scratch (train.scratch shape, all weights train);
// with --init HF_DIR it fine-tunes that model with LoRA (base frozen) — or fully with --method full.
// Data parallel: launch N copies with RANK / WORLD_SIZE / MASTER_ADDR / MASTER_PORT set.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "cli.hpp"
#include "nova/core/error.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/preset.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/train/on_policy_pairs.hpp"
#include "nova/train/scratch_model.hpp"
#include "nova/train/train_config.hpp"
#include "nova/train/training_checkpoint.hpp"
#include "nova/train/trainer.hpp"

namespace {

int run_train(int argc, char** argv) {
  nova::cli::Args args("train", "Train the association model (pairs mined from ground truth) into a model folder.");
  args.option("config", "YAML", "dataset preset with a train: section, e.g. configs/kitti.yaml", std::nullopt, true)
      .option("data", "DIR", "labelled dataset folder (KITTI: seqmap.txt, calib/, label_02/, detections/)",
              std::nullopt, true)
      .option("out", "DIR", "model folder to write (HF files; checkpoint/ inside)", std::nullopt, true)
      .option("init", "DIR", "start from this HF model folder (default: a new small model, train.scratch)")
      .option("method", "lora|full", "lora: base frozen (default with --init); full: every weight (default without)")
      .option("epochs", "N", "override the epochs of the preset")
      .option("seed", "N", "override train.seed (the sample miner's and the model's seed)")
      .option("threads", "N", "torch intra-op threads", "2")
      .option("checkpoint-every", "N", "also checkpoint every N optimiser steps", "0")
      .option("max-steps", "N", "stop after N optimiser steps of the run (checkpointed; --resume continues)", "0")
      .option("detector", "NAME", "detector whose detections are read (default: train.detector)")
      .option("sequences", "A,B,...", "train on these sequences (default: train.train_sequences)")
      .option("val-sequences", "A,B,...|none", "validate on these sequences (default: train.val_sequences)")
      .flag("resume", "continue the checkpoint in --out")
      .flag("bf16", "bf16 autocast (f32 master weights)")
      .flag("no-progress", "no progress bar");
  if (!args.parse(argc, argv)) return 0;

  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  nova::train::TrainConfig config = nova::train::parse_train_config(preset);
  nova::train::TrainerOptions opt;
  opt.out_dir = args.get("out");
  opt.resume = args.get_flag("resume");
  opt.bf16 = args.get_flag("bf16");
  opt.progress = !args.get_flag("no-progress");
  opt.threads = args.get_int("threads");
  opt.checkpoint_every = args.get_int("checkpoint-every");
  opt.max_steps = args.get_int("max-steps");
  if (opt.checkpoint_every < 0 || opt.max_steps < 0)
    throw nova::Error("--checkpoint-every and --max-steps must be >= 0");
  // Resuming needs a checkpoint: said before anything is read or written (the scratch model in OUT/init/).
  if (opt.resume && !nova::train::has_checkpoint(opt.out_dir))
    throw nova::Error(opt.out_dir + "/checkpoint: no checkpoint to resume");
  opt.distributed = nova::train::distributed_env_from_environment();
  const bool has_init = args.has("init");
  opt.method = has_init ? nova::train::TrainMethod::Lora : nova::train::TrainMethod::Full;
  if (args.has("method")) {
    const std::string m = args.get("method");
    if (m == "lora")
      opt.method = nova::train::TrainMethod::Lora;
    else if (m == "full")
      opt.method = nova::train::TrainMethod::Full;
    else
      throw nova::Error("--method: '" + m + "' is not one of lora, full");
  }
  if (args.has("epochs")) {
    const int e = args.get_int("epochs");
    if (e < 1) throw nova::Error("--epochs: must be >= 1");
    config.lora_optim.epochs = config.scratch_optim.epochs = e;
  }
  if (args.has("seed")) {
    const int seed = args.get_int("seed");
    if (seed < 0) throw nova::Error("--seed: must be >= 0");
    config.mining.seed = static_cast<uint64_t>(seed);
  }
  if (args.has("detector")) config.detector = args.get("detector");
  if (args.has("sequences")) config.train_sequences = nova::split_name_list(args.get("sequences"), "--sequences");
  if (args.has("val-sequences"))
    config.val_sequences = args.get("val-sequences") == "none"
                               ? std::vector<std::string>{}
                               : nova::split_name_list(args.get("val-sequences"), "--val-sequences");
  for (const auto& v : config.val_sequences)
    if (std::find(config.train_sequences.begin(), config.train_sequences.end(), v) != config.train_sequences.end())
      throw nova::Error("sequence '" + v + "' is both a train and a val sequence");

  // Data: the preset's train / val sequence lists select from the folder.
  auto format = nova::make_dataset_format(preset.dataset);
  nova::DatasetReadOptions ro;
  ro.detector = config.detector;
  ro.load_labels = true;
  ro.require_labels = true;
  std::vector<nova::Sequence> all = format->read(args.get("data"), preset, ro);
  const std::set<std::string> val_names(config.val_sequences.begin(), config.val_sequences.end());
  const std::set<std::string> train_names(config.train_sequences.begin(), config.train_sequences.end());
  std::set<std::string> present;
  std::vector<nova::Sequence> train_seqs, val_seqs;
  for (auto& s : all) {
    present.insert(s.name);
    if (val_names.count(s.name))
      val_seqs.push_back(std::move(s));
    else if (train_names.empty() || train_names.count(s.name))
      train_seqs.push_back(std::move(s));
  }
  for (const auto& n : train_names)
    if (!present.count(n)) throw nova::Error(preset.path + ": train.train_sequences: '" + n + "' not in " + args.get("data"));
  for (const auto& n : val_names)
    if (!present.count(n)) throw nova::Error(preset.path + ": train.val_sequences: '" + n + "' not in " + args.get("data"));

  // Starting model.
  if (has_init) {
    opt.init_dir = opt.init_label = args.get("init");
  } else {
    // Seeded, so every rank builds the same starting model in its own folder (no rank waits for another).
    const int r = opt.distributed.rank;
    opt.init_label = "scratch";
    opt.init_dir = (std::filesystem::path(opt.out_dir) / (r == 0 ? "init" : ".init-rank" + std::to_string(r))).string();
    if (!opt.resume || !std::filesystem::exists(std::filesystem::path(opt.init_dir) / "config.json"))
      nova::train::write_scratch_model(opt.init_dir, config.scratch_arch, preset.split, config.mining.seed);
  }
  if (opt.distributed.rank == 0) {
    nlohmann::json eff = nova::train::train_config_json(config, opt.method);
    eff["init"] = opt.init_label;
    std::fprintf(stderr, "# nova train: preset %s, data %s, out %s\n# effective config: %s\n# train: %zu sequences, val: %zu\n",
                 preset.path.c_str(), args.get("data").c_str(), opt.out_dir.c_str(), eff.dump().c_str(),
                 train_seqs.size(), val_seqs.size());
  }
  if (config.mining.ratio_on_policy > 0) {
    // The pairs the kinematic scorer would show the LM on the training sequences, labelled by GT.
    std::vector<nova::Sequence> tied = train_seqs;
    nova::GtTie tie{config.mining.match_metric, config.mining.match_iou, config.mining.match_distance,
                    config.mining.match_same_class};
    nova::tie_sequences_to_gt(tied, tie);
    nova::ScorerSetup kinematic = nova::make_kinematic_scorer(nova::ScorerContext{preset, {}});
    kinematic.tracker.history_length = config.mining.history_length;
    nova::train::OnPolicyStats st;
    const bool gated = config.mining.on_policy_cells == nova::train::MiningConfig::OnPolicyCells::Gated;
    opt.on_policy = nova::train::collect_on_policy_pairs(tied, kinematic, &st, gated);
    if (opt.distributed.rank == 0)
      std::fprintf(stderr, "# on-policy pairs (kinematic tracker on the train sequences, %s cells): %ld, %ld true continuations, "
                           "drawn at ratio %g\n",
                   gated ? "gated" : "accepted", st.pairs, st.same, config.mining.ratio_on_policy);
    if (opt.on_policy.empty()) throw nova::Error("train.ratios.on_policy > 0 but the tracker asked no pair");
  }
  const auto result = nova::train::train_model(config, preset.split, std::move(train_seqs), std::move(val_seqs), opt);
  if (opt.distributed.rank == 0)
    std::fprintf(stderr, "%s after %ld optimiser steps; model in %s\n", result.finished ? "done" : "stopped",
                 result.global_step, opt.out_dir.c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("train", "train the association model from labelled data", run_train);

// `nova config keys` lists the `train:` keys from the tables that parse them.
#include "nova/data/config_keys.hpp"

namespace {
const bool train_reference_registered = [] {
  nova::config_reference_registry()["train"] = {
      "`train:` — `nova train` (src/nova/train/train_config.cpp; `--epochs`, `--seed`, `--detector`, `--sequences` and "
      "`--val-sequences` override)",
      nova::train::train_config_reference};
  return true;
}();
}  // namespace
