// `nova eval --protocol nuscenes`: the nuScenes tracking protocol (nuscenes-devkit,
// tracking_nips_2019) with per-class rows, Base / Novel / All aggregates and HOTA.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "nuscenes_eval_inputs.hpp"
#include "report_targets.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/preset.hpp"
#include "nova/eval/nuscenes_protocol.hpp"
#include "nova/eval/report.hpp"
#include "nova/viz/report_files.hpp"

namespace {

int run_eval_nuscenes(int argc, char** argv) {
  nova::cli::Args args("eval --protocol nuscenes",
                       "Evaluate a nuScenes tracking submission as nuscenes-devkit does (tracking_nips_2019), "
                       "with Base/Novel aggregates and HOTA.");
  args.option("protocol", "NAME", "evaluation protocol (nuscenes)", "nuscenes")
      .option("dataset", "NAME", "dataset (accepted for symmetry with other protocols; must be nuscenes)", "nuscenes")
      .option("gt", "DATAROOT", "nuScenes data root holding the version folder", std::nullopt, true)
      .option("version", "NAME", "database version folder", "v1.0-mini")
      .option("eval-set", "SPLIT", "split: mini_val, mini_train, mini, train, val, test, train_detect, train_track (built in), all (every scene of the database) or any name with --scenes", "mini_val")
      .option("scenes", "LIST", "scene names of the split, comma-separated or @FILE (needed for splits that are not built in)")
      .option("results", "FILE", "tracking submission JSON", std::nullopt, true)
      .option("config", "FILE", "dataset preset with the Base/Novel split", "configs/nuscenes.yaml")
      .option("json", "FILE", "write the report as JSON")
      .option("markdown", "FILE", "write the report as Markdown tables")
      .option("html", "FILE", "write the report as one self-contained HTML page (tables and curves inline, no network)")
      .option("plots", "DIR", "write MOTAR / MOTA / MOTP vs recall curves per class as SVG files")
      .flag("no-per-scene", "skip the per-scene breakdown");
  if (!args.parse(argc, argv)) return 0;
  nova::cli::check_report_targets(args);
  if (args.get("dataset") != "nuscenes")
    throw nova::Error("--dataset " + args.get("dataset") + ": the nuscenes protocol evaluates nuScenes data only");

  // The paper's split when the default preset is not reachable from the working directory.
  nova::DatasetPreset preset;
  if (!args.get("config").empty() && (std::filesystem::exists(args.get("config")) || args.get("config") != "configs/nuscenes.yaml")) {
    preset = nova::load_preset(args.get("config"));
  } else {
    preset.dataset = "nuscenes";
    preset.split = nova::ClassSplit({"car", "truck", "bus", "trailer", "pedestrian", "motorcycle", "bicycle"}, {},
                                    {"car", "trailer", "pedestrian", "bicycle"}, {"truck", "bus", "motorcycle"});
    std::fprintf(stderr, "nova eval: configs/nuscenes.yaml not found; using the paper's Base/Novel split\n");
  }
  nova::NuScenesEvalOptions o = nova::cli::nuscenes_eval_options(args);
  // The breakdown is shown only in report files; without one it is not computed (nor held).
  o.per_scene = !args.get_flag("no-per-scene") && (args.has("json") || args.has("markdown") || args.has("html"));

  const auto t0 = std::chrono::steady_clock::now();
  const nova::NuScenesEvalResult result = nova::evaluate_nuscenes(o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nova::EvalReport report = nova::nuscenes_report(result, preset.split);
  report.settings.emplace_back("eval_set", o.eval_set);
  report.settings.emplace_back("version", o.version);

  std::printf("nuScenes tracking (%s, %s): %zu scenes, %ld samples, %.2f s\n", o.version.c_str(), o.eval_set.c_str(),
              result.scene_names.size(), result.num_samples, seconds);
  std::fputs(nova::format_metric_table(report.classes, report.aggregates).c_str(), stdout);
  for (const auto& n : report.notes) std::printf("note: %s\n", n.c_str());
  // Every file is rendered in memory first and written atomically (nothing is written on error).
  nova::ReportFiles files;
  if (args.has("json")) files.json_path = args.get("json");
  if (args.has("markdown")) files.markdown_path = args.get("markdown");
  if (args.has("html")) files.html_path = args.get("html");
  if (args.has("plots")) files.plots_dir = args.get("plots");
  for (const auto& p : nova::write_report_files(report, files)) std::fprintf(stderr, "nova eval: wrote %s\n", p.c_str());
  return 0;
}

}  // namespace

NOVA_SUBCOMMAND("eval", "nuscenes", "nuScenes tracking protocol (AMOTA, AMOTP, MOTA, …, HOTA) per class and Base/Novel",
                run_eval_nuscenes);
