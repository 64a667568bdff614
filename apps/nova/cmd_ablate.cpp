// `nova ablate`: runs one of the paper's ablation tables (a grid file, src/nova/experiment/
// ablation_grid.hpp) with the out-of-fold protocol of `nova crossval` and prints it in the paper's
// layout. Writes
//   OUT/<row>/preset.yaml   the row's preset (extends the grid's base preset)
//   OUT/<row>/run.json      what the row runs with (preset text, folds, budget, data, detector)
//   OUT/<row>/...           crossval's output for the row (models, results, summary.json)
//   OUT/table.md            the table
// A row whose run.json matches and whose summary.json exists is not run again, so a rerun only
// fills in what is missing (or what changed); a row killed half-way resumes with the fold models
// it had finished.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "quiet_stdout.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/preset.hpp"
#include "nova/experiment/ablation_grid.hpp"

namespace {
namespace fs = std::filesystem;

// The epochs a row trains for at `budget` × its preset's train.scratch.epochs (at least 1).
int budget_epochs(const std::string& preset_path, double budget) {
  const nova::DatasetPreset p = nova::load_preset(preset_path);
  const YAML::Node e = p.section("train")["scratch"]["epochs"];
  if (!e || !e.IsScalar())
    throw nova::Error(preset_path + ": --budget needs train.scratch.epochs in the preset (the rows train from scratch)");
  return std::max(1, static_cast<int>(std::lround(budget * e.as<double>())));
}

int run_ablate_cmd(int argc, char** argv) {
  nova::cli::Args args("ablate",
                       "Runs an ablation grid (configs/ablations/<table>.yaml): every row with the out-of-fold\n"
                       "protocol of `nova crossval` (its model trained per fold on the other folds), then prints\n"
                       "the table in the paper's layout, the paper's numbers next to ours where the grid has them.\n"
                       "Finished rows are cached in OUT: a rerun only runs what is missing or changed.");
  args.option("grid", "YAML", "ablation grid, e.g. configs/ablations/table4_quality_loss.yaml", std::nullopt, true)
      .option("data", "DIR", "labelled dataset folder", std::nullopt, true)
      .option("out", "DIR", "output folder (one subfolder per row, table.md)", std::nullopt, true)
      .option("preset", "YAML", "base preset for every row instead of the grid's `preset:` (e.g. configs/nuscenes.yaml\n"
              "with --detector sim_ov to run a table on simulated open-vocabulary scenes)")
      .option("folds", "K", "number of folds", "5")
      .option("budget", "F", "training budget: each row trains F x its preset's epochs (at least 1)", "1")
      .option("detector", "NAME", "detector whose detections are read", "pointrcnn")
      .option("threads", "N", "torch threads for training", "2")
      .flag("quiet", "no per-fold progress");
  if (!args.parse(argc, argv)) return 0;

  nova::AblationGrid grid = nova::load_ablation_grid(args.get("grid"));
  if (args.has("preset")) {
    // The same rows over another dataset's preset: each row's keys are laid over this one instead.
    if (!fs::is_regular_file(args.get("preset"))) throw nova::Error("--preset: " + args.get("preset") + " is not a file");
    grid.preset = args.get("preset");
  }
  const nova::DatasetPreset base = nova::load_preset(grid.preset);
  const std::string metric = base.dataset == "nuscenes" ? "AMOTA" : "sAMOTA";
  const double budget = args.get_double("budget");  // a finite number, the whole text
  if (budget <= 0 || budget > 100) throw nova::Error("--budget must be a number in (0, 100]");
  const int folds = args.get_int("folds");
  const fs::path out(args.get("out"));
  std::fprintf(stderr, "# nova ablate: table %s (%s), %zu rows, base preset %s, %d folds, budget %g\n", grid.table.c_str(),
               grid.title.c_str(), grid.variants.size(), grid.preset.c_str(), folds, budget);

  // Every row's preset is written and checked (it must load) before anything runs.
  std::vector<std::string> texts, stamps;
  for (const auto& v : grid.variants) {
    texts.push_back(nova::variant_preset_text(grid, v));
    nlohmann::ordered_json stamp = {{"preset", texts.back()}, {"folds", folds},          {"budget", budget},
                                    {"data", fs::absolute(args.get("data")).lexically_normal().string()},
                                    {"detector", args.get("detector")}, {"scorer", grid.scorer}};
    stamps.push_back(stamp.dump(2) + "\n");
  }
  std::vector<nova::AblationRowResult> results(grid.variants.size());
  std::vector<const nova::AblationRowResult*> shown(grid.variants.size(), nullptr);
  for (std::size_t i = 0; i < grid.variants.size(); ++i) {
    const auto& v = grid.variants[i];
    const fs::path dir = out / v.slug;
    const std::string summary = (dir / "summary.json").string(), stamp_path = (dir / "run.json").string();
    const bool same = fs::exists(stamp_path) && nova::read_text_file(stamp_path) == stamps[i];
    if (same && fs::exists(summary)) {
      std::fprintf(stderr, "# row %zu/%zu '%s': cached in %s\n", i + 1, grid.variants.size(), v.name.c_str(), dir.c_str());
    } else {
      if (!same) {
        // A new or changed row starts over: fold models trained for other settings must not be
        // reused. An unfinished row with the same settings keeps its finished fold models
        // (crossval reuses them).
        std::error_code ec;
        fs::remove_all(dir, ec);
        fs::create_directories(dir);
        nova::write_file_atomic(stamp_path, stamps[i]);
      }
      const std::string preset_path = (dir / "preset.yaml").string();
      nova::write_file_atomic(preset_path, texts[i]);
      std::vector<std::string> a = {"--config", preset_path, "--data", args.get("data"), "--out", dir.string(),
                                    "--folds", std::to_string(folds), "--scorers", grid.scorer,
                                    "--detector", args.get("detector"), "--threads", args.get("threads")};
      if (budget != 1) a.insert(a.end(), {"--epochs", std::to_string(budget_epochs(preset_path, budget))});
      if (args.get_flag("quiet")) a.push_back("--quiet");
      std::fprintf(stderr, "# row %zu/%zu '%s'\n", i + 1, grid.variants.size(), v.name.c_str());
      {
        nova::cli::QuietStdout quiet;  // crossval's own table; the row's numbers are in the table below
        nova::cli::run_command("", "crossval", a);
      }
    }
    results[i] = nova::read_crossval_summary(summary, grid.scorer);
    shown[i] = &results[i];
  }
  const std::string table = nova::render_ablation_table(grid, metric, shown);
  nova::write_file_atomic((out / "table.md").string(), table);
  std::printf("%s", table.c_str());
  std::fprintf(stderr, "# table in %s\n", (out / "table.md").string().c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("ablate", "run a paper ablation table (grid of preset variants) out-of-fold and print it", run_ablate_cmd);
