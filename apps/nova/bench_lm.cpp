// `nova bench lm`: throughput of the language-model scorer. For the same pairs in the same run it
// times the reference path (one prompt per pair) and the fast path (one batched forward per
// frame, shared header KV, one history row per track with block-masked candidates), for
// (a) a Qwen2.5-0.5B-shaped model (random weights in a temp dir unless --model is given) and
// (b) the tiny shape, in fp32 and bf16 (the decoder's weights cast once); prints pairs/s, the
// fast/per-pair ratio, the GFLOP/s reached and its share of the matmul peak measured in this run
// at the decoder's own GEMM shapes, for each path's rows per forward (gemm_peak.hpp).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "cli.hpp"
#include "gemm_peak.hpp"
#include "scoped_temp_dir.hpp"
#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/lm_pair_engine.hpp"
#include "nova/model/tokenizer.hpp"
#include "nova/model/torch_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace nova;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Frame {  // one synthetic frame: every track × every detection (KITTI: no gate)
  std::vector<std::vector<Detection>> tracks;
  std::vector<Detection> detections;
  std::vector<model::PairRef> pairs;
};

Frame make_frame(int n_tracks, int n_dets, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const char* labels[] = {"car", "car", "cyclist", "pedestrian"};
  auto det = [&](int frame, int obj) {
    Detection d;
    d.frame = frame;
    d.label = labels[obj % 4];
    d.box = {5 + 3.0 * obj + u(rng), -8 + 2.0 * obj + u(rng), -0.8, 3.9, 1.6, 1.5, u(rng) * 3};
    d.score = 0.5 + 0.5 * u(rng);
    return d;
  };
  Frame f;
  const int frame = 137;
  for (int t = 0; t < n_tracks; ++t) {
    std::vector<Detection> h;
    for (int k = 3; k >= 1; --k) h.push_back(det(frame - k, t));
    f.tracks.push_back(h);
  }
  for (int d = 0; d < n_dets; ++d) f.detections.push_back(det(frame, d));
  for (int t = 0; t < n_tracks; ++t)
    for (int d = 0; d < n_dets; ++d) f.pairs.push_back({t, d});
  return f;
}

// How far bf16 scoring may move p(Yes) from fp32 (docs/design.md §2.3; tests/model/test_fastpath.cpp).
constexpr double kBf16Tolerance = 0.05;

struct PathTiming {
  double pairs_per_s = 0, gflops = 0;
};

// The decoder's linear layers for a forward over `rows` tokens (count: products per layer stack).
std::vector<cli::GemmShape> decoder_gemms(const Qwen2Config& c, int64_t rows) {
  const int64_t d = c.hidden_size, q = int64_t(c.num_attention_heads) * c.head_dim,
                kv = int64_t(c.num_key_value_heads) * c.head_dim, L = c.num_hidden_layers;
  return {{"q proj", rows, d, q, double(L)},          {"k/v proj", rows, d, kv, 2.0 * L},
          {"o proj", rows, q, d, double(L)},          {"mlp gate/up", rows, d, c.intermediate_size, 2.0 * L},
          {"mlp down", rows, c.intermediate_size, d, double(L)}};
}

void bench_model(const std::string& title, std::shared_ptr<model::NovaLm> m, const ClassSplit& split, const Frame& f,
                 int threads, const std::vector<bool>& precisions, double min_seconds, size_t per_pair_max,
                 int max_candidates_per_row) {
  const auto& c = m->lm->config;
  std::printf("\n(%s) %d layers, hidden %d, heads %d/%d, MLP %d, vocab %d — %zu tracks x %zu detections = %zu pairs\n",
              title.c_str(), c.num_hidden_layers, c.hidden_size, c.num_attention_heads, c.num_key_value_heads,
              c.intermediate_size, c.vocab_size, f.tracks.size(), f.detections.size(), f.pairs.size());
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  // The per-pair path costs the same for every pair, so on a large frame it is timed on an evenly
  // spread subset of the frame's pairs (and checked against the fast path on those).
  std::vector<size_t> subset;
  const size_t step = std::max<size_t>(1, (f.pairs.size() + per_pair_max - 1) / std::max<size_t>(1, per_pair_max));
  for (size_t i = 0; i < f.pairs.size(); i += step) subset.push_back(i);
  if (subset.size() < f.pairs.size())
    std::printf("  per-pair path timed on %zu of the %zu pairs (every %zu-th)\n", subset.size(), f.pairs.size(), step);
  std::vector<float> fp32_fast;  // the fp32 fast path's p, to state bf16's deviation from it
  for (bool bf16 : precisions) {
    model::ScorerOptions opt;
    opt.threads = threads;
    opt.bf16 = bf16;
    if (max_candidates_per_row > 0) opt.max_candidates_per_row = max_candidates_per_row;
    model::LmPairEngine s(m, split, opt);
    std::vector<float> fast, ref(f.pairs.size());
    s.score_batch(hs, f.detections, f.pairs, fast);  // warm-up (header KV, bf16 weight cache)
    s.score_one(f.tracks[0], f.detections[0]);
    // Per-pair reference: every pair once (at least), as its own prompt.
    s.reset_counters();
    auto t0 = Clock::now();
    int rounds = 0;
    do {
      for (size_t i : subset) ref[i] = s.score_one(f.tracks[f.pairs[i].history], f.detections[f.pairs[i].candidate]);
      ++rounds;
    } while (seconds_since(t0) < min_seconds);
    const double t_ref = seconds_since(t0);
    PathTiming per_pair{rounds * subset.size() / t_ref, s.counters().flops / t_ref / 1e9};
    const long long ref_tokens = s.counters().tokens / rounds * static_cast<long long>(f.pairs.size()) /
                                 static_cast<long long>(subset.size());
    // Fast path: the whole frame per call.
    s.reset_counters();
    t0 = Clock::now();
    rounds = 0;
    do {
      s.score_batch(hs, f.detections, f.pairs, fast);
      ++rounds;
    } while (seconds_since(t0) < min_seconds);
    const double t_fast = seconds_since(t0);
    PathTiming batched{rounds * f.pairs.size() / t_fast, s.counters().flops / t_fast / 1e9};
    const long long fast_tokens = s.counters().tokens / rounds;
    const long long fast_forwards = s.counters().forwards / rounds;
    double worst = 0;
    for (size_t i : subset) worst = std::max(worst, double(std::abs(ref[i] - fast[i])));
    // Each path's peak at its own rows per forward: one prompt (per-pair), one batch (fast).
    const auto dtype = bf16 ? torch::kBFloat16 : torch::kFloat32;
    const int64_t pair_rows = std::max<long long>(1, ref_tokens / static_cast<long long>(f.pairs.size()));
    const int64_t fast_rows = std::max<long long>(1, fast_tokens / std::max(1LL, fast_forwards));
    const double pair_peak = cli::shape_peak_gflops(decoder_gemms(c, pair_rows), dtype, "", 3);
    const double fast_peak = cli::shape_peak_gflops(
        decoder_gemms(c, fast_rows), dtype,
        std::string("  GEMM shapes of the fast path's forwards (") + (bf16 ? "bf16" : "fp32") + ", this run):", 3);
    std::printf("  %-4s per-pair %9.2f pairs/s %8.1f GFLOP/s, %s (%.1f GFLOP/s at %lld rows) | %lld tokens/frame\n",
                bf16 ? "bf16" : "fp32", per_pair.pairs_per_s, per_pair.gflops,
                cli::share_of_peak(per_pair.gflops, pair_peak).c_str(), pair_peak, static_cast<long long>(pair_rows),
                ref_tokens);
    std::printf("       fast     %9.2f pairs/s %8.1f GFLOP/s, %s (%.1f GFLOP/s at %lld rows) | %lld tokens/frame, "
                "%lld forwards\n",
                batched.pairs_per_s, batched.gflops, cli::share_of_peak(batched.gflops, fast_peak).c_str(), fast_peak,
                static_cast<long long>(fast_rows), fast_tokens, fast_forwards);
    std::printf("       fast / per-pair = %.2fx ; max |p_fast - p_pair| = %.2g\n",
                batched.pairs_per_s / per_pair.pairs_per_s, worst);
    if (!bf16) fp32_fast = fast;
    if (bf16 && fp32_fast.size() == fast.size()) {
      double dev = 0;
      for (size_t i = 0; i < fast.size(); ++i) dev = std::max(dev, double(std::abs(fast[i] - fp32_fast[i])));
      std::printf("       bf16 vs fp32: max |p_bf16 - p_fp32| = %.2g over %zu pairs (tolerance %.2g, docs/design.md §2.3)\n",
                  dev, fast.size(), kBf16Tolerance);
    }
  }
}

std::shared_ptr<model::NovaLm> random_model_in_dir(const std::string& arch, const ClassSplit& split, int layers,
                                                   const fs::path& dir) {
  auto cfg = model::arch_config(arch);
  if (layers > 0) cfg.num_hidden_layers = layers;
  std::shared_ptr<Tokenizer> tok;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::string real;
  for (fs::path p = exe.parent_path(); arch != "tiny" && real.empty() && !p.empty() && p != p.root_path();
       p = p.parent_path())
    real = model::find_qwen25_tokenizer(p.string());
  if (arch != "tiny" && real.empty()) real = model::find_qwen25_tokenizer(fs::current_path().string());
  if (!real.empty()) tok = std::make_shared<Tokenizer>(Tokenizer::from_file(real));
  else tok = model::compact_prompt_tokenizer(split, 512);
  if (cfg.vocab_size < tok->vocab_size() + 1) cfg.vocab_size = ((tok->vocab_size() + 64) / 64) * 64;
  model::InitOptions init;
  init.seed = 1;
  auto t0 = Clock::now();
  auto m = model::make_random_nova_lm(cfg, tok, init);
  model::write_model_dir(*m, dir.string(), arch == "tiny" ? DType::F32 : DType::BF16);
  m.reset();
  auto loaded = model::NovaLm::load(dir.string());
  std::printf("created %s model in %s (%s tokenizer) in %.1f s\n", arch.c_str(), dir.c_str(),
              real.empty() ? "compact BPE" : "Qwen2.5", seconds_since(t0));
  return loaded;
}

int run_bench_lm(int argc, char** argv) {
  cli::Args args("bench lm", "Pairs/s of the LM scorer: per-pair reference vs the fast batched path.");
  args.option("model", "DIR", "model directory for (a) (default: a random Qwen2.5-0.5B-shaped model in a temp dir)")
      .option("config", "YAML", "preset (class split for the prompts)", "configs/kitti.yaml")
      .option("threads", "N", "torch threads (0 = all cores)", "0")
      .option("tracks", "N", "tracks per frame for (a)", "8")
      .option("detections", "N", "detections per frame for (a)", "12")
      .option("tiny-tracks", "N", "tracks per frame for (b)", "12")
      .option("tiny-detections", "N", "detections per frame for (b)", "12")
      .option("layers", "N", "layers of the random (a) model (default: 24, the real depth)", "24")
      .option("precision", "P", "fp32, bf16 or both", "both")
      .option("seconds", "S", "minimum timing per path", "0.5")
      .option("per-pair-max", "N", "time the per-pair path on at most N of the frame's pairs", "24")
      .option("max-candidates-per-row", "N", "fast path: candidates sharing one history row (0 = the scorer's default)", "0")
      .flag("skip-large", "only the tiny shape");
  if (!args.parse(argc, argv)) return 0;
  const DatasetPreset preset = load_preset(args.get("config"));
  const int threads = model::set_torch_threads(args.get_int("threads"));
  std::vector<bool> precisions;
  const std::string prec = args.get("precision");
  if (prec == "fp32" || prec == "both") precisions.push_back(false);
  if (prec == "bf16" || prec == "both") precisions.push_back(true);
  if (precisions.empty()) throw Error("--precision: expected fp32, bf16 or both, got '" + prec + "'");
  const double min_s = args.get_double("seconds");
  const size_t per_pair_max = static_cast<size_t>(args.get_int("per-pair-max"));
  const int max_candidates_per_row = args.get_int("max-candidates-per-row");

  std::printf("threads: %d\n", threads);

  const nova::cli::ScopedTempDir scratch("nova_bench_lm_");
  const fs::path& tmp = scratch.path();
  if (!args.get_flag("skip-large")) {
    std::shared_ptr<model::NovaLm> big;
    if (args.has("model")) big = model::NovaLm::load(args.get("model"));
    else big = random_model_in_dir("qwen2.5-0.5b", preset.split, args.get_int("layers"), tmp / "qwen");
    bench_model(args.has("model") ? args.get("model") : "a: Qwen2.5-0.5B shape, random", big, preset.split,
                make_frame(args.get_int("tracks"), args.get_int("detections"), 1), threads, precisions, min_s,
                per_pair_max, max_candidates_per_row);
  }
  auto tiny = random_model_in_dir("tiny", preset.split, 0, tmp / "tiny");
  bench_model("b: tiny shape, random", tiny, preset.split,
              make_frame(args.get_int("tiny-tracks"), args.get_int("tiny-detections"), 2), threads, precisions, min_s,
              per_pair_max, max_candidates_per_row);
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("bench", "lm", "LM scorer pairs/s: per-pair vs fast batched path, GFLOP/s vs the matmul peak at its shapes", run_bench_lm);
