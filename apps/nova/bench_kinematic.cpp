// `nova bench kinematic`: frames/s of the kinematic tracker over a dataset on one thread, I/O
// excluded, against a baseline measured in the same run — the same tracker scoring every
// (track, detection) pair of a frame (no class gate; the naive O(n·m) association a per-class
// implementation avoids) — and against the 1000 frames/s target. With a registered KITTI
// evaluator (`nova eval --protocol kitti`) it also times one evaluation of the results.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_dataset.hpp"
#include "cli.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/track/tracker.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double seconds = 0;
  long frames = 0;
  int repeats = 0;
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

// Runs the whole dataset repeatedly until at least `min_seconds` have passed (and at least once).
Timing time_tracker(const nova::ScorerSetup& setup, const nova::TrackerConfig& cfg,
                    const std::vector<nova::Sequence>& seqs, double min_seconds, long& checksum) {
  nova::Tracker tracker(cfg, *setup.scorer);
  Timing t;
  const auto start = Clock::now();
  do {
    for (const auto& s : seqs) {
      const nova::SequenceResult r = tracker.run(s);
      for (const auto& f : r.frames) checksum += static_cast<long>(f.size());
      t.frames += static_cast<long>(s.frames.size());
    }
    ++t.repeats;
    t.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  } while (t.seconds < min_seconds);
  return t;
}

int run_bench_kinematic(int argc, char** argv) {
  nova::cli::Args args("bench kinematic",
                       "Kinematic tracker frames/s on one thread (I/O excluded), with a same-run baseline.");
  args.option("data", "DIR", "dataset folder, e.g. ../shared/data/kitti-tracking-train", std::nullopt, true)
      .option("config", "YAML", "dataset preset", "configs/kitti.yaml")
      .option("detector", "NAME", "detector", "pointrcnn")
      .option("min-seconds", "S", "minimum timed seconds per variant", "1.0")
      .flag("no-eval", "skip timing the evaluator");
  if (!args.parse(argc, argv)) return 0;

  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  auto format = nova::make_dataset_format(preset.dataset);
  const nova::cli::BenchDataset data = nova::cli::read_bench_dataset(preset, args.get("data"), args.get("detector"));
  const auto& sequences = data.sequences;
  const double min_s = args.get_double("min-seconds");

  nova::ScorerContext ctx{preset, {}};
  nova::ScorerSetup setup = nova::make_scorer("kinematic", ctx);
  long checksum = 0;
  const Timing fast = time_tracker(setup, setup.tracker, sequences, min_s, checksum);
  nova::TrackerConfig naive_cfg = setup.tracker;
  naive_cfg.class_gate = false;
  const Timing naive = time_tracker(setup, naive_cfg, sequences, min_s, checksum);

  std::printf("nova bench kinematic: %zu sequences, %ld frames, %ld detections (%.1f per frame), 1 thread\n",
              sequences.size(), data.frames, data.detections, data.detections_per_frame());
  std::printf("  %-44s %10.0f frames/s  (%d passes, %.2f s)\n", "kinematic tracker (per-class association)",
              fast.fps(), fast.repeats, fast.seconds);
  std::printf("  %-44s %10.0f frames/s  (%d passes, %.2f s)\n", "baseline: all-pairs association (no class gate)",
              naive.fps(), naive.repeats, naive.seconds);
  std::printf("  ratio kinematic / all-pairs baseline: %.2fx\n", naive.fps() > 0 ? fast.fps() / naive.fps() : 0.0);
  std::printf("  ratio kinematic / 1000 frames/s target: %.2fx\n", fast.fps() / 1000.0);

  auto& eval_reg = nova::cli::group_registry("eval");
  if (!args.get_flag("no-eval") && eval_reg.count("kitti") && preset.dataset == "kitti") {
    namespace fs = std::filesystem;
    const fs::path out = fs::temp_directory_path() / ("nova-bench-kinematic-" + std::to_string(::getpid()));
    nova::Tracker tracker(setup.tracker, *setup.scorer);
    std::vector<nova::SequenceResult> results;
    for (const auto& s : sequences) results.push_back(tracker.run(s));
    format->write_results(out.string(), args.get("data"), results);
    const auto t0 = Clock::now();
    const int rc = nova::cli::run_command("eval", "kitti", {"--gt", args.get("data"), "--results", out.string()});
    const double es = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("  KITTI evaluation of the results (3 classes, incl. reading): %.3f s (rc %d)\n", es, rc);
    fs::remove_all(out);
  }
  std::printf("  (checksum %ld)\n", checksum);
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("bench", "kinematic", "kinematic tracker frames/s over a dataset, vs a same-run baseline",
                run_bench_kinematic);
