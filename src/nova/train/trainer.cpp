#include "nova/train/trainer.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/lora_adapter.hpp"
#include "nova/model/geo_components.hpp"
#include "nova/model/torch_util.hpp"
#include "nova/train/adamw.hpp"
#include "nova/train/lr_schedule.hpp"
#include "nova/train/pair_loss.hpp"
#include "nova/train/pair_metrics.hpp"
#include "nova/train/progress_bar.hpp"
#include "nova/train/sample_miner.hpp"
#include "nova/train/training_checkpoint.hpp"

namespace fs = std::filesystem;

namespace nova::train {

const OptimConfig& optim_for(const TrainConfig& c, TrainMethod m) {
  return m == TrainMethod::Lora ? c.lora_optim : c.scratch_optim;
}

namespace {

model::LoraConfig lora_config(const TrainConfig& c, const std::string& init_dir) {
  model::LoraConfig lc;
  lc.settings.r = c.lora_r;
  lc.settings.alpha = c.lora_alpha;
  lc.settings.dropout = c.lora_dropout;
  lc.save_embeddings = true;  // embeddings and LM head train with the adapters (docs/design.md §1.4)
  lc.base_model_name_or_path = init_dir;
  return lc;
}

bool is_lora_name(const std::string& name) { return name.find("lora_") != std::string::npos; }

// Trainable parameters in AdamW groups: decoder (lr_lm), Geometry Encoder and quality head (lr_head).
std::vector<AdamWGroup> parameter_groups(model::NovaLm& m, TrainMethod method, const OptimConfig& o) {
  AdamWGroup lm{"lm", {}, {}, o.lr_lm}, enc{"encoder", {}, {}, o.lr_head}, head{"head", {}, {}, o.lr_head};
  for (auto& p : m.lm->named_parameters()) {
    const std::string& n = p.key();
    const bool train = method == TrainMethod::Full || is_lora_name(n) || n == "model.embed_tokens.weight" ||
                       n == "lm_head.weight";
    p.value().set_requires_grad(train);
    if (train) {
      lm.names.push_back("lm." + n);
      lm.params.push_back(p.value());
    }
  }
  for (auto& p : m.geo->named_parameters()) {
    p.value().set_requires_grad(true);
    AdamWGroup& g = p.key().rfind("geo_encoder.", 0) == 0 ? enc : head;
    g.names.push_back("head." + p.key());
    g.params.push_back(p.value());
  }
  return {lm, enc, head};
}

// Writes the Hugging Face model directory into out_dir: built in out_dir/.export.tmp, then each
// file renamed into place (so every file is whole; a reader never sees a partial file).
void export_model(const std::string& out_dir, model::NovaLm& m, TrainMethod method, const model::LoraConfig& lc,
                  const nlohmann::json& summary) {
  const fs::path tmp = fs::path(out_dir) / ".export.tmp";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw Error(tmp.string() + ": cannot create: " + ec.message());
  write_qwen2_config((tmp / "config.json").string(), m.lm->config);
  // In the family's stored layout (phi3: fused projections), so the directory loads as it was read.
  model::save_decoder_weights(m.lm, (tmp / "model.safetensors").string(), DType::F32,
                              [](const std::string& n) { return !is_lora_name(n); });
  m.tokenizer->save((tmp / "tokenizer.json").string());
  model::save_geo_components(m.geo, (tmp / model::kGeoComponentsFile).string());
  if (method == TrainMethod::Lora) model::save_lora_adapter(m.lm, lc, tmp.string());
  write_file_atomic((tmp / "training.json").string(), summary.dump(2) + "\n");
  for (const auto& entry : fs::directory_iterator(tmp)) {
    fs::rename(entry.path(), fs::path(out_dir) / entry.path().filename(), ec);
    if (ec) throw Error((fs::path(out_dir) / entry.path().filename()).string() + ": cannot install: " + ec.message());
  }
  fs::remove_all(tmp, ec);
}

struct ValidationResult {
  double accuracy = -1, auc = -1;
  long pairs = 0;
};

ValidationResult validate(model::NovaLm& m, const SampleMiner* miner, long max_pairs, const ClassSplit& split,
                          const model::PromptOptions& popt, bool bf16) {
  ValidationResult r;
  if (!miner || miner->num_anchors() == 0 || max_pairs == 0) return r;
  torch::NoGradGuard ng;
  m.lm->eval();
  m.geo->eval();
  // A fixed, seeded sample of the dev anchors (epoch 0's order), the same every epoch.
  const auto order = miner->epoch_order(0, true);
  const size_t n = std::min<size_t>(order.size(), static_cast<size_t>(max_pairs));
  std::vector<double> scores;
  std::vector<bool> labels;
  constexpr size_t kBatch = 16;
  for (size_t i = 0; i < n; i += kBatch) {
    std::vector<PairSample> batch;
    for (size_t j = i; j < std::min(n, i + kBatch); ++j) batch.push_back(miner->sample(order, 0, j));
    const PairLoss out = pair_loss(m, make_prompt_batch(m, batch, split, popt), 1.0, bf16);
    for (size_t j = 0; j < batch.size(); ++j) {
      scores.push_back(out.p_yes[static_cast<int64_t>(j)].item<double>());
      labels.push_back(batch[j].same);
    }
  }
  m.lm->train();
  m.geo->train();
  r.pairs = static_cast<long>(n);
  r.accuracy = pair_accuracy(scores, labels, 0.5);
  r.auc = roc_auc(scores, labels);
  return r;
}

}  // namespace

TrainResult train_model(const TrainConfig& config, const ClassSplit& split, std::vector<Sequence> train_sequences,
                        std::vector<Sequence> val_sequences, const TrainerOptions& options) {
  if (options.out_dir.empty()) throw Error("train: --out is required");
  if (options.init_dir.empty()) throw Error("train: --init is required (a model directory to start from)");
  const OptimConfig& oc = optim_for(config, options.method);
  const DistributedEnv& env = options.distributed;
  const int eff = oc.effective_batch();
  if (eff % env.world_size != 0)
    throw Error("train: batch × accumulation = " + std::to_string(eff) + " is not divisible by WORLD_SIZE " +
                std::to_string(env.world_size));
  const int share = eff / env.world_size;  // samples of every optimiser step this rank computes
  const bool rank0 = env.rank == 0;

  model::set_torch_threads(options.threads);
  torch::manual_seed(config.mining.seed);

  // Data first: a bad data folder fails before any model work.
  if (train_sequences.empty()) throw Error("train: no training sequences");
  SampleMiner miner(std::move(train_sequences), split, config.mining);
  if (config.mining.ratio_on_policy > 0) miner.set_on_policy(options.on_policy);
  std::unique_ptr<SampleMiner> val_miner;
  if (!val_sequences.empty()) val_miner = std::make_unique<SampleMiner>(std::move(val_sequences), split, config.mining);
  long n_epoch = static_cast<long>(miner.num_anchors());
  if (oc.max_samples_per_epoch > 0) n_epoch = std::min(n_epoch, oc.max_samples_per_epoch);
  const long steps_per_epoch = n_epoch / eff;
  if (steps_per_epoch < 1)
    throw Error("train: only " + std::to_string(n_epoch) + " training pairs per epoch, fewer than one optimiser step (" +
                std::to_string(eff) + ")");
  const long total_steps = steps_per_epoch * oc.epochs;

  // Model.
  auto m = model::NovaLm::load(options.init_dir, "", /*allow_missing_geo=*/true);
  const model::LoraConfig lc = lora_config(config, options.init_dir);
  if (options.method == TrainMethod::Lora) model::attach_lora(m->lm, lc);
  m->lm->train();
  m->geo->train();
  AdamW opt(parameter_groups(*m, options.method, oc), oc.beta1, oc.beta2, oc.eps, oc.weight_decay);
  DataParallel dp(env);
  dp.broadcast_from_rank0(opt.all_params());

  model::PromptOptions popt;
  popt.history_length = config.mining.history_length;
  popt.hybrid = config.mining.hybrid_prompting;
  popt.frame = config.mining.geometry_frame;
  popt.geometry = config.mining.geometry;
  if (m->geo->geometry_frame != popt.frame && m->geo->geometry_frame != model::GeometryFrame::Absolute)
    throw Error(options.init_dir + ": model was trained with geometry frame " + model::to_string(m->geo->geometry_frame) +
                ", the preset asks for " + model::to_string(popt.frame) + " (train.geometry_frame)");
  m->geo->geometry_frame = popt.frame;  // saved with the model's geo_components

  nlohmann::json cfg_json = train_config_json(config, options.method);
  cfg_json["init"] = options.init_label.empty() ? options.init_dir : options.init_label;
  CheckpointState state;
  state.config = cfg_json;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw Error(options.out_dir + ": cannot create: " + ec.message());
  if (options.resume) {
    state = load_checkpoint(options.out_dir, cfg_json, *m, opt);
    if (rank0)
      std::fprintf(stderr, "resuming %s at epoch %d step %ld (global step %ld)\n", options.out_dir.c_str(),
                   state.position.epoch + 1, state.position.step_in_epoch, state.position.global_step);
  } else if (has_checkpoint(options.out_dir)) {
    throw Error(options.out_dir + ": holds a training checkpoint already; pass --resume to continue it or use another --out");
  }
  if (rank0) {
    std::fprintf(stderr, "train: %zu anchors (%ld pairs/epoch, %ld steps/epoch of %d), %d epochs, %ld steps, method %s, "
                 "world size %d\n", miner.num_anchors(), n_epoch, steps_per_epoch, eff, oc.epochs, total_steps,
                 options.method == TrainMethod::Lora ? "lora" : "full", env.world_size);
  }

  TrainResult result;
  result.global_step = state.position.global_step;
  auto export_now = [&] {
    nlohmann::json summary{{"config", cfg_json}, {"history", state.history},
                           {"global_step", state.position.global_step},
                           // What the prompts showed: inference checks it against its preset.
                           {"class_split", {{"base", split.base()}, {"novel", split.novel()}}}};
    export_model(options.out_dir, *m, options.method, lc, summary);
  };
  auto save_all = [&](bool epoch_end) {
    if (rank0) {
      save_checkpoint(options.out_dir, state, *m, opt);
      if (epoch_end && options.export_model) export_now();
    }
    dp.barrier();
  };

  const bool finished_before = state.position.epoch >= oc.epochs;  // a resume of a complete run
  for (int epoch = state.position.epoch; epoch < oc.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto order = miner.epoch_order(epoch, true);
    EpochReport rep;
    rep.epoch = epoch + 1;
    // Resumed mid-epoch: the sums of the steps done before the checkpoint carry on.
    double sum_loss = state.epoch_sums.loss, sum_ce = state.epoch_sums.ce, sum_mse = state.epoch_sums.mse,
           sum_n = state.epoch_sums.pairs;
    char title[32];
    std::snprintf(title, sizeof title, "epoch %d/%d", epoch + 1, oc.epochs);
    ProgressBar bar(title, steps_per_epoch, options.progress && rank0);
    long steps_run = 0;
    for (long step = state.position.step_in_epoch; step < steps_per_epoch; ++step) {
      if (options.max_steps > 0 && state.position.global_step >= options.max_steps) {
        bar.finish();
        return result;  // stopped early; the checkpoint at this position was written below
      }
      opt.zero_grad();
      const size_t first = static_cast<size_t>(step * eff + env.rank * share);
      double l = 0, c = 0, q = 0;
      for (int off = 0; off < share; off += oc.batch) {
        const int nb = std::min(oc.batch, share - off);
        std::vector<PairSample> batch;
        batch.reserve(nb);
        for (int k = 0; k < nb; ++k) batch.push_back(miner.sample(order, epoch, first + off + k));
        const PairLoss out = pair_loss(*m, make_prompt_batch(*m, batch, split, popt), oc.quality_weight, options.bf16);
        // Mean over this rank's share of the step; ranks are averaged by the all-reduce.
        (out.loss * (static_cast<double>(nb) / share)).backward();
        l += out.loss.item<double>() * nb;
        c += out.ce.item<double>() * nb;
        q += out.mse.item<double>() * nb;
      }
      const auto params = opt.all_params();
      dp.average_gradients(params);
      if (oc.clip > 0) torch::nn::utils::clip_grad_norm_(params, oc.clip);
      opt.step(lr_factor(state.position.global_step, total_steps, oc.warmup));
      const auto sums = dp.sum({l, c, q, static_cast<double>(share)});
      sum_loss += sums[0];
      sum_ce += sums[1];
      sum_mse += sums[2];
      sum_n += sums[3];
      result.step_losses.push_back(sums[0] / sums[3]);
      ++state.position.global_step;
      state.position.step_in_epoch = step + 1;
      result.global_step = state.position.global_step;
      state.epoch_sums = EpochSums{sum_loss, sum_ce, sum_mse, sum_n};
      ++steps_run;
      bar.update(step + 1, static_cast<long>(steps_run * eff), sum_loss / sum_n, sum_ce / sum_n, "ce");
      const bool stop_here = options.max_steps > 0 && state.position.global_step >= options.max_steps &&
                             step + 1 < steps_per_epoch;
      if (stop_here || (options.checkpoint_every > 0 && state.position.global_step % options.checkpoint_every == 0 &&
                        step + 1 < steps_per_epoch))
        save_all(false);
    }
    bar.finish();
    rep.train_loss = sum_n > 0 ? sum_loss / sum_n : 0;
    rep.train_ce = sum_n > 0 ? sum_ce / sum_n : 0;
    rep.train_mse = sum_n > 0 ? sum_mse / sum_n : 0;
    if (rank0) {
      const ValidationResult v = validate(*m, val_miner.get(), config.val_samples, split, popt, options.bf16);
      rep.val_accuracy = v.accuracy;
      rep.val_auc = v.auc;
      rep.val_pairs = v.pairs;
    }
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rank0) {
      std::fprintf(stderr, "epoch %d/%d: train loss %.4f (ce %.4f, mse %.4f)", rep.epoch, oc.epochs, rep.train_loss,
                   rep.train_ce, rep.train_mse);
      if (rep.val_pairs > 0)
        std::fprintf(stderr, " | val accuracy %.4f, ROC-AUC %.4f (%ld pairs)", rep.val_accuracy, rep.val_auc,
                     rep.val_pairs);
      std::fprintf(stderr, " | %s\n", format_duration(rep.seconds).c_str());
    }
    state.history.push_back({{"epoch", rep.epoch},
                             {"train_loss", rep.train_loss},
                             {"train_ce", rep.train_ce},
                             {"train_mse", rep.train_mse},
                             {"val_accuracy", rep.val_accuracy},
                             {"val_auc", rep.val_auc},
                             {"val_pairs", rep.val_pairs}});
    state.position.epoch = epoch + 1;
    state.position.step_in_epoch = 0;
    state.epoch_sums = EpochSums{};
    save_all(true);
    result.epochs.push_back(rep);
  }
  // A finished checkpoint whose exported model is missing (deleted, or the run killed between the
  // checkpoint and the export) exports it now instead of resuming to "done" with nothing in OUT.
  if (finished_before && rank0 && options.export_model) export_now();
  result.finished = true;
  return result;
}

}  // namespace nova::train
