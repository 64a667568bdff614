// `nova track`: reads a dataset through the DatasetFormat seam, tracks every sequence with the
// chosen PairScorer (scorer registry, nova/assoc/scorer_registry.hpp), writes the format's results
// — a sequence at a time: read, tracked frame by frame, written, freed (issue 14).
#include <chrono>
#include <cstdio>
#include <numeric>

#include "cli.hpp"
#include "progress_line.hpp"
#include "nova/assoc/pair_log.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/track_mean_score_sink.hpp"
#include "nova/track/gt_matching.hpp"
#include "nova/track/track_mean_scores.hpp"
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

  // Check all input before printing anything, so bad input gets one line of error. The
  // dataset is then read a sequence (KITTI: a frame) at a time and each sequence's results are
  // staged as it ends, so memory stays flat in the size of the data (issue 14).
  nova::DatasetReadOptions ro;
  ro.detector = args.get("detector");
  ro.load_labels = setup.gt_tie.has_value();  // tracking needs detections only, the oracle GT too
  ro.require_labels = ro.load_labels;
  const auto t_read = std::chrono::steady_clock::now();
  const std::unique_ptr<nova::SequenceSource> source = format->open(args.get("data"), preset, ro);
  std::vector<std::size_t> order(source->size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (args.has("sequences"))
    order = nova::select_sequence_indices(*source, nova::split_name_list(args.get("sequences"), "--sequences"), "--sequences");
  double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();
  // Staged next to --out before the run, so that a bad --out is reported before any tracking.
  const std::unique_ptr<nova::ResultSink> sink = format->result_sink(args.get("out"), args.get("data"));
  std::unique_ptr<nova::TrackMeanScoreSink> track_means;  // tracker.output_score: track_mean, as Tracker::run applies it
  if (setup.tracker.output_score == nova::OutputScore::TrackMean)
    track_means = std::make_unique<nova::TrackMeanScoreSink>(*sink, nova::kTrackMeanScoreStep);
  nova::ResultSink& results = track_means ? *track_means : *sink;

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
  double track_s = 0;
  long frames = 0, total_frames = 0;
  for (std::size_t i : order) total_frames += source->num_frames(i);
  // A line per sequence where there are few (KITTI's 10 or 21); many scenes (nuScenes' 150) get
  // only the live progress line on a terminal, and logs only the summary.
  const bool per_sequence_lines = !quiet && order.size() <= 24;
  nova::cli::ProgressLine progress("nova track", total_frames, "frames", !quiet);
  nova::Frame frame;
  std::vector<int> alive;  // track ids
  using clock = std::chrono::steady_clock;
  for (std::size_t i : order) {
    const std::string name = source->name(i);
    progress.update(frames, "sequence " + name);
    auto t0 = clock::now();
    std::unique_ptr<nova::FrameReader> reader;
    if (setup.gt_tie) {  // the oracle ties the detections of the whole sequence to its ground truth
      std::vector<nova::Sequence> one;
      one.push_back(source->read(i));
      nova::tie_sequences_to_gt(one, *setup.gt_tie);
      reader = nova::make_frame_reader(std::move(one.front()));
    } else {
      reader = source->frames(i);
    }
    pair_log.begin_sequence(name);
    tracker.begin_sequence(name);
    results.begin_sequence(name);
    double s = 0;
    long n = 0, reported = 0;
    for (;;) {
      const bool more = reader->next(frame);
      const auto t1 = clock::now();
      read_s += std::chrono::duration<double>(t1 - t0).count();
      if (!more) break;
      const std::vector<nova::TrackedObject>& objects = tracker.step(frame);
      s += std::chrono::duration<double>(clock::now() - t1).count();
      results.add_frame(objects);
      reported += static_cast<long>(objects.size());
      if (track_means) {  // tracks gone from the tracker have their final mean
        alive.clear();
        for (const nova::Track& t : tracker.tracks()) alive.push_back(t.id);
        track_means->end_tracks_except(alive);
      }
      if (++n % 256 == 0) progress.update(frames + n, "sequence " + name);
      t0 = clock::now();  // writing counts as neither reading nor tracking
    }
    results.end_sequence();
    track_s += s;
    frames += n;
    if (per_sequence_lines) {
      progress.finish();
      std::fprintf(stderr, "  %s: %ld frames, %ld boxes reported, %.1f ms\n", name.c_str(), n, reported, s * 1e3);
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
  results.commit();  // every sequence appears at once
  if (args.has("pair-log"))
    nova::write_file_atomic(args.get("pair-log"), nova::PairLog::header() + pair_log.rows());
  if (!quiet)
    std::fprintf(stderr, "# %zu sequences, %ld frames: read %.2f s, tracked %.3f s (%.0f frames/s); results in %s\n",
               order.size(), frames, read_s, track_s, track_s > 0 ? frames / track_s : 0.0, args.get("out").c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("track", "track a dataset's sequences and write results (--scorer kinematic|...)", run_track);
