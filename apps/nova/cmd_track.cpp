// `nova track`: reads a dataset through the DatasetFormat seam, tracks every sequence with the
// chosen PairScorer (scorer registry, nova/assoc/scorer_registry.hpp), writes the format's results.
#include <chrono>
#include <cstdio>

#include "cli.hpp"
#include "progress_line.hpp"
#include "nova/assoc/pair_log.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/preset.hpp"
#include "nova/track/tracker.hpp"

namespace {

int run_track(int argc, char** argv) {
  nova::cli::Args args("track", "Track every sequence of a dataset and write the results in its format.");
  args.option("config", "YAML", "dataset preset, e.g. configs/kitti.yaml", std::nullopt, true)
      .option("data", "DIR", "dataset folder (KITTI: seqmap.txt, calib/, detections/<detector>/)", std::nullopt, true)
      .option("out", "DIR", "output folder (KITTI: OUT/<seq>.txt)", std::nullopt, true)
      .option("scorer", "NAME", "pair scorer from the scorer registry", "kinematic")
      .option("dataset", "NAME", "dataset format (default: the preset's `dataset`)")
      .option("detector", "NAME", "detector whose detections are read", "pointrcnn")
      .option("model", "DIR", "model directory (language-model scorer)")
      .option("adapter", "DIR", "LoRA adapter directory (language-model scorer)")
      .option("scorer-opt", "K=V,...", "extra scorer options")
      .option("sequences", "A,B,...", "track only these sequences (scenes) of the dataset")
      .option("pair-log", "CSV", "write every pair the LM was asked about on the kinematic prior (with both p's)")
      .flag("quiet", "print nothing but errors and warnings (no config, progress or summary)");
  if (!args.parse(argc, argv)) return 0;

  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  const std::string format_name = args.has("dataset") ? args.get("dataset") : preset.dataset;
  auto format = nova::make_dataset_format(format_name);

  nova::ScorerContext ctx{preset, {}};
  for (const char* k : {"model", "adapter"})
    if (args.has(k)) ctx.options[k] = args.get(k);
  if (args.has("scorer-opt")) nova::parse_scorer_options(args.get("scorer-opt"), "nova track: --scorer-opt", ctx.options);
  nova::ScorerSetup setup = nova::make_scorer(args.get("scorer"), ctx);
  auto* fused = dynamic_cast<nova::PriorFusedScorer*>(setup.scorer.get());
  nova::PairLog pair_log;
  if (args.has("pair-log")) {
    if (!fused) throw nova::Error("--pair-log: needs a scorer on a prior (the lm scorer with lm.kinematic_prior)");
    fused->set_observer(pair_log.observer());
  }

  // Read (and validate) all input before printing anything, so bad input gets one line of error.
  nova::DatasetReadOptions ro;
  ro.detector = args.get("detector");
  ro.load_labels = setup.gt_tie.has_value();  // tracking needs detections only, the oracle GT too
  ro.require_labels = ro.load_labels;
  const auto t_read = std::chrono::steady_clock::now();
  std::vector<nova::Sequence> sequences = format->read(args.get("data"), preset, ro);
  if (args.has("sequences")) sequences = nova::select_sequences(std::move(sequences), nova::split_name_list(args.get("sequences"), "--sequences"), "--sequences");
  if (setup.gt_tie) nova::tie_sequences_to_gt(sequences, *setup.gt_tie);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();

  const bool quiet = args.get_flag("quiet");
  if (!quiet) {
    std::fprintf(stderr, "# nova track: preset %s, dataset %s, scorer %s\n# effective config:\n%s%s",
                 preset.path.c_str(), format_name.c_str(), args.get("scorer").c_str(),
                 nova::format_tracker_config(setup.tracker).c_str(), setup.description.c_str());
    // Scorers with their own calibrated thresholds replace tracker.yes_threshold per class.
    std::string own;
    for (const auto& label : preset.split.classes())
      if (auto thr = setup.scorer->yes_threshold(label)) own += " " + label + " " + std::to_string(*thr);
    if (!own.empty())
      std::fprintf(stderr, "# match thresholds (p_yes) from the scorer, replacing yes_threshold:%s\n", own.c_str());
  }

  nova::Tracker tracker(setup.tracker, *setup.scorer);
  std::vector<nova::SequenceResult> results;
  double track_s = 0;
  long frames = 0, total_frames = 0;
  for (const nova::Sequence& seq : sequences) total_frames += static_cast<long>(seq.frames.size());
  // A line per sequence where there are few (KITTI's 10 or 21); many scenes (nuScenes' 150) get
  // only the live progress line on a terminal, and logs only the summary.
  const bool per_sequence_lines = !quiet && sequences.size() <= 24;
  nova::cli::ProgressLine progress("nova track", total_frames, "frames", !quiet);
  for (const nova::Sequence& seq : sequences) {
    progress.update(frames, "sequence " + seq.name);
    const auto t0 = std::chrono::steady_clock::now();
    pair_log.begin_sequence(seq.name);
    results.push_back(tracker.run(seq));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    track_s += s;
    frames += static_cast<long>(seq.frames.size());
    long reported = 0;
    for (const auto& f : results.back().frames) reported += static_cast<long>(f.size());
    if (per_sequence_lines) {
      progress.finish();
      std::fprintf(stderr, "  %s: %zu frames, %ld boxes reported, %.1f ms\n", seq.name.c_str(), seq.frames.size(),
                   reported, s * 1e3);
    }
  }
  progress.finish();
  const auto& rs = tracker.run_stats();
  if (rs.scorer_failures > 0)
    std::fprintf(stderr, "nova track: warning: the scorer failed on %ld frames (first: %s); their tracks were left unmatched\n",
                 rs.scorer_failures, rs.first_scorer_error.c_str());
  if (const std::string summary = setup.scorer->run_summary(); !summary.empty() && !quiet)
    std::fprintf(stderr, "# %s\n", summary.c_str());
  if (const std::string changed = nova::changed_associations_line(args.get("scorer"), rs); !changed.empty() && !quiet)
    std::fprintf(stderr, "# %s\n", changed.c_str());
  format->write_results(args.get("out"), args.get("data"), results);
  if (args.has("pair-log"))
    nova::write_file_atomic(args.get("pair-log"), nova::PairLog::header() + pair_log.rows());
  if (!quiet)
    std::fprintf(stderr, "# %zu sequences, %ld frames: read %.2f s, tracked %.3f s (%.0f frames/s); results in %s\n",
               sequences.size(), frames, read_s, track_s, track_s > 0 ? frames / track_s : 0.0, args.get("out").c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("track", "track a dataset's sequences and write results (--scorer kinematic|...)", run_track);
