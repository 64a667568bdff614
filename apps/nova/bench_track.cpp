// `nova bench track`: frames/s of the full tracker loop (gating, scoring, assignment, lifecycle)
// with a registered scorer — by default the LM scorer with the bundled model — over a dataset's
// sequences, I/O excluded. Two variants run in the same process on the same scorer object:
//   * the preset's effective settings for that scorer (`tracker:` with `<scorer>.tracker:` on top;
//     for configs/kitti.yaml's lm: the LM refining the kinematic scorer, on its lifecycle), timed
//     over every frame;
//   * the baseline: the preset's plain `tracker:` section (for KITTI the NOVA release's settings:
//     no distance gate, no class gate, so every track–detection pair is scored) with the scorer
//     alone (a refiner without its prior), timed over at most --baseline-seconds, split evenly
//     over the sequences (the first frames of each), because it is far slower.
// It prints frames/s, pairs scored per frame, the ratio to the baseline and to the 10 Hz-sensor
// target of 30 frames/s.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_dataset.hpp"
#include "cli.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/track/tracker.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct TrackTiming {
  double seconds = 0;
  long frames = 0;
  long pairs = 0;  // pairs the scorer was asked for (gated pairs)
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
  double pairs_per_frame() const { return frames > 0 ? static_cast<double>(pairs) / frames : 0; }
};

// Steps every frame of every sequence in order. With `max_seconds` > 0 each sequence gets an equal
// share of that budget and is cut at a frame boundary once its share is spent, so a slow baseline
// still samples every sequence (the first frames of one sequence alone are not representative).
TrackTiming time_frames(nova::PairScorer& scorer, const nova::TrackerConfig& cfg,
                        const std::vector<nova::Sequence>& seqs, double max_seconds, long& checksum) {
  nova::Tracker tracker(cfg, scorer);
  TrackTiming t;
  const double share = seqs.empty() ? 0 : max_seconds / static_cast<double>(seqs.size());
  for (const auto& s : seqs) {
    tracker.begin_sequence(s.name);
    const auto start = Clock::now();
    double spent = 0;
    for (const auto& f : s.frames) {
      checksum += static_cast<long>(tracker.step(f).size());
      ++t.frames;
      spent = std::chrono::duration<double>(Clock::now() - start).count();
      if (share > 0 && spent >= share) break;
    }
    t.seconds += spent;
  }
  t.pairs = tracker.run_stats().gated_pairs;
  return t;
}

int run_bench_track(int argc, char** argv) {
  nova::cli::Args args("bench track",
                       "Tracker frames/s with a scorer (default: the LM scorer and the bundled model), I/O excluded, "
                       "against the preset's plain tracker: settings in the same run.");
  args.option("data", "DIR", "dataset folder, e.g. ../shared/data/kitti-tracking-train", std::nullopt, true)
      .option("config", "YAML", "dataset preset", "configs/kitti.yaml")
      .option("detector", "NAME", "detector", "pointrcnn")
      .option("scorer", "NAME", "pair scorer", "lm")
      .option("model", "DIR", "model directory (LM scorer; default: the preset's lm.model)")
      .option("scorer-opt", "K=V,...", "extra scorer options, e.g. threads=1")
      .option("baseline-seconds", "S", "time budget of the baseline run, split over the sequences (0 = skip it)", "30")
      .option("target", "FPS", "frames/s target", "30");
  if (!args.parse(argc, argv)) return 0;

  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  const nova::cli::BenchDataset data = nova::cli::read_bench_dataset(preset, args.get("data"), args.get("detector"));
  const auto& sequences = data.sequences;

  nova::ScorerContext ctx{preset, {}};
  if (args.has("scorer-opt"))
    nova::parse_scorer_options(args.get("scorer-opt"), "nova bench track: --scorer-opt", ctx.options);
  if (args.has("model")) ctx.options["model"] = args.get("model");
  const std::string scorer_name = args.get("scorer");
  nova::ScorerSetup setup = nova::make_scorer(scorer_name, ctx);
  std::printf("nova bench track: scorer %s, %zu sequences, %ld frames, %ld detections (%.1f per frame)\n",
              scorer_name.c_str(), sequences.size(), data.frames, data.detections, data.detections_per_frame());
  std::fflush(stdout);

  long checksum = 0;
  const TrackTiming main_run = time_frames(*setup.scorer, setup.tracker, sequences, 0, checksum);
  // A refiner on a prior: the baseline runs the refiner alone, and the pairs it scored are counted.
  auto* fused = dynamic_cast<nova::PriorFusedScorer*>(setup.scorer.get());
  std::printf("  %-52s %8.1f frames/s  %7.1f pairs/frame  (%ld frames, %.2f s)\n",
              ("preset settings (" + setup.scorer->name() + ")").c_str(), main_run.fps(),
              main_run.pairs_per_frame(), main_run.frames, main_run.seconds);
  if (fused) {
    const double per_frame = main_run.frames > 0 ? 1.0 / static_cast<double>(main_run.frames) : 0.0;
    std::printf("  %-52s %8.1f pairs/frame scored by %s, %.1f%% of them vetoed\n", "",
                static_cast<double>(fused->stats().refined) * per_frame, fused->refiner().name().c_str(),
                fused->stats().vetoed_percent());
    if (fused->stats().rescue_asked > 0)  // lm.kinematic_prior.rescue: the pairs the prior rejected
      std::printf("  %-52s %8.1f rejected pairs/frame asked about, %.1f%% of them rescued\n", "",
                  static_cast<double>(fused->stats().rescue_asked) * per_frame,
                  100.0 * static_cast<double>(fused->stats().rescued) / static_cast<double>(fused->stats().rescue_asked));
  }
  std::fflush(stdout);

  const double base_s = args.get_double("baseline-seconds");
  if (base_s > 0) {
    // The plain `tracker:` section: the section name below names no preset section.
    const nova::TrackerConfig base_cfg = nova::tracker_config_from_preset(preset, "tracker-only");
    nova::PairScorer& base_scorer = fused ? fused->refiner() : *setup.scorer;
    const TrackTiming base = time_frames(base_scorer, base_cfg, sequences, base_s, checksum);
    std::printf("  %-52s %8.1f frames/s  %7.1f pairs/frame  (%ld frames, %.2f s)\n",
                ("baseline: plain tracker: section (" + base_scorer.name() + ")").c_str(), base.fps(),
                base.pairs_per_frame(), base.frames, base.seconds);
    std::printf("  ratio preset / baseline: %.2fx\n", base.fps() > 0 ? main_run.fps() / base.fps() : 0.0);
  }
  const double target = args.get_double("target");
  std::printf("  ratio preset / %.0f frames/s target: %.2fx\n", target, main_run.fps() / target);
  std::printf("  (checksum %ld)\n", checksum);
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("bench", "track", "tracker frames/s with a scorer (default lm), vs the plain tracker: settings",
                run_bench_track);
