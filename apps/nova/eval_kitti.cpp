// Evaluation protocols "kitti" (AB3DMOT's KITTI evaluator) and "v2x" (the same protocol on
// LiDAR-frame boxes, V2X-Seq-SPD classes), registered into `nova eval --protocol`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli.hpp"
#include "eval_options.hpp"
#include "v2x_eval_inputs.hpp"
#include "report_targets.hpp"
#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/v2x_dataset.hpp"
#include "nova/eval/clear_mot_lidar.hpp"
#include "nova/eval/kitti_protocol.hpp"
#include "nova/viz/report_files.hpp"

namespace {
namespace fs = std::filesystem;

using nova::cli::summation_of;

nova::DatasetPreset preset_or_default(const nova::cli::Args& args, const std::string& default_path,
                                      const nova::ClassSplit& fallback) {
  return nova::cli::preset_or_default(args.get("config"), default_path, fallback, "eval");
}

void add_report_options(nova::cli::Args& args) {
  args.option("score-sum", "MODE",
              "how track-mean scores are summed, to agree bit for bit with the Python reference: "
              "sequential (Python <= 3.11 sum) or compensated (Python >= 3.12 sum)",
              "sequential")
      .option("json", "FILE", "write the full report (per class, aggregates, per sequence, curves) as JSON")
      .option("markdown", "FILE", "write the report as Markdown tables")
      .option("html", "FILE", "write the report as one self-contained HTML page (tables and curves inline, no network)")
      .option("plots", "DIR", "write sMOTA / MOTA / MOTP vs recall curves per class as SVG files")
      .flag("no-per-sequence", "skip the per-sequence breakdown");
}

void emit_report(const nova::EvalReport& rep, const nova::cli::Args& args) {
  std::printf("%s", nova::format_metric_table(rep.classes, rep.aggregates).c_str());
  for (const auto& n : rep.notes) std::fprintf(stderr, "nova eval: note: %s\n", n.c_str());
  nova::ReportFiles files;
  if (args.has("json")) files.json_path = args.get("json");
  if (args.has("markdown")) files.markdown_path = args.get("markdown");
  if (args.has("html")) files.html_path = args.get("html");
  if (args.has("plots")) files.plots_dir = args.get("plots");
  for (const auto& p : nova::write_report_files(rep, files)) std::fprintf(stderr, "nova eval: wrote %s\n", p.c_str());
}

using nova::cli::read_kitti_eval_section;

int run_kitti(int argc, char** argv) {
  nova::cli::Args args("eval --protocol kitti",
                       "KITTI tracking protocol as AB3DMOT's evaluator: per class (Car, Pedestrian, Cyclist)\n"
                       "sAMOTA/AMOTA/AMOTP over 40 recall levels and CLEAR-MOT at the best-MOTA threshold,\n"
                       "plus Base/Novel/All aggregates from the preset's class split.");
  args.option("gt", "DIR", "ground truth: DIR/seqmap.txt and DIR/label_02/<seq>.txt", std::nullopt, true)
      .option("results", "DIR", "tracker output: DIR/<seq>.txt in KITTI tracking result format", std::nullopt, true)
      .option("iou", "THR", "3D IoU a match needs (default: the preset's eval.iou_threshold, else 0.25)")
      .option("config", "FILE", "dataset preset (class split, optional eval: section)", "configs/kitti.yaml");
  add_report_options(args);
  if (!args.parse(argc, argv)) return 0;
  nova::cli::check_report_targets(args);
  const nova::DatasetPreset preset = preset_or_default(args, "configs/kitti.yaml", nova::cli::builtin_kitti_split());
  nova::KittiEvalOptions opt;
  read_kitti_eval_section(preset, opt);
  if (args.has("iou")) opt.iou_threshold = args.get_double("iou");
  if (!(opt.iou_threshold > 0 && opt.iou_threshold <= 1)) throw nova::Error("--iou must lie in (0, 1]");
  // The per-sequence breakdown is only shown by report files: without one it is not computed.
  opt.per_sequence = !args.get_flag("no-per-sequence") && (args.has("json") || args.has("markdown") || args.has("html"));
  opt.summation = summation_of(args.get("score-sum"));
  // A sequence at a time (issue 14); every input is read and checked first, so bad input gets
  // exactly one line of error.
  nova::KittiEvalStream stream(args.get("gt"), args.get("results"), opt);
  stream.read_all();
  std::fprintf(stderr, "nova eval: protocol kitti, gt %s, results %s, config %s, iou %g, min height %g px, "
                       "max truncation %d, max occlusion %d\n",
               args.get("gt").c_str(), args.get("results").c_str(), preset.path.c_str(), opt.iou_threshold,
               opt.min_height, opt.max_truncation, opt.max_occlusion);
  nova::KittiStreamedEvaluation evs = stream.finish();
  nova::EvalReport rep = nova::kitti_report(stream.report_inputs(), evs.classes, preset.split, opt);
  for (auto& n : evs.summation_notes) rep.notes.push_back(std::move(n));
  emit_report(rep, args);
  return 0;
}

int run_v2x(int argc, char** argv) {
  nova::cli::Args args("eval --protocol v2x",
                       "V2X-Seq-SPD (vehicle side) with the AB3DMOT protocol on LiDAR-frame boxes: per class of the\n"
                       "preset, 3D IoU matching, no image-based ignore rules; sAMOTA/AMOTA/AMOTP, CLEAR-MOT, HOTA,\n"
                       "plus Base/Novel/All aggregates.");
  args.option("gt", "DIR", "dataset root (DIR/vehicle-side/ or vehicle-side/ itself) with data_info.json and labels",
              std::nullopt, true)
      .option("results", "DIR", "tracker output: DIR/<sequence_id>/<frame_id>.json (nova track --dataset v2x)",
              std::nullopt, true)
      .option("iou", "THR", "3D IoU a match needs", "0.25")
      .option("config", "FILE", "dataset preset (classes and Base/Novel split)", "configs/v2x.yaml");
  add_report_options(args);
  if (!args.parse(argc, argv)) return 0;
  nova::cli::check_report_targets(args);
  const nova::DatasetPreset preset = preset_or_default(args, "configs/v2x.yaml", nova::cli::builtin_v2x_split());
  nova::LidarEvalOptions opt;
  opt.iou_threshold = args.get_double("iou");
  if (!(opt.iou_threshold > 0 && opt.iou_threshold <= 1)) throw nova::Error("--iou must lie in (0, 1]");
  opt.per_sequence = !args.get_flag("no-per-sequence") && (args.has("json") || args.has("markdown") || args.has("html"));
  opt.summation = summation_of(args.get("score-sum"));
  // A sequence at a time (issue 14): its labels and results are read, evaluated and dropped.
  // Nothing is printed before the last sequence is read, so bad input is the only line of output.
  const auto gt_files = nova::cli::index_v2x_ground_truth(args.get("gt"));
  std::vector<std::string> notes;
  if (!fs::is_directory(args.get("results"))) throw nova::Error(args.get("results") + ": results folder not found");
  nova::LidarEvalStream stream(preset.split.classes(), opt);
  std::vector<std::string> names;
  for (const auto& f : gt_files) {
    const nova::V2xSequence gt = nova::cli::read_v2x_ground_truth_sequence(f, preset.split);
    const nova::SequenceResult results = nova::cli::read_v2x_result_sequence(args.get("results"), gt, preset.split, notes);
    stream.add(gt.sequence, &results);
    names.push_back(f.name);
  }
  std::fprintf(stderr, "nova eval: protocol v2x, gt %s, results %s, config %s, iou %g\n", args.get("gt").c_str(),
               args.get("results").c_str(), preset.path.c_str(), opt.iou_threshold);
  const auto evs = stream.finish();
  nova::EvalReport rep = nova::lidar_protocol_report("v2x", names, evs, preset.split, opt);
  rep.settings.emplace_back("gt", args.get("gt"));
  rep.settings.emplace_back("results", args.get("results"));
  rep.notes.insert(rep.notes.end(), notes.begin(), notes.end());
  emit_report(rep, args);
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("eval", "v2x", "V2X-Seq-SPD, AB3DMOT protocol on LiDAR boxes (3D IoU, sAMOTA)", run_v2x);
NOVA_SUBCOMMAND("eval", "kitti", "KITTI tracking, AB3DMOT protocol (3D IoU, sAMOTA)", run_kitti);
