// `nova crossval`: out-of-fold validation (src/nova/experiment/crossval.hpp). Splits the dataset's
// sequences into K folds; for each fold trains the LM on the other folds (or uses --model) and
// tracks the held-out fold; pools the held-out results and evaluates them once with the dataset's
// protocol; also evaluates each fold alone for the spread. Writes
//   OUT/<scorer>/results/            pooled out-of-fold results in the dataset's format
//   OUT/<scorer>/eval.json           the protocol's report on them
//   OUT/<scorer>/folds/<k>/eval.json each fold's held-out results evaluated alone
//   OUT/models/fold<k>/              the fold's trained model (when trained here)
//   OUT/summary.json                 per scorer: per class and Base / Novel metrics, spread over folds
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "quiet_stdout.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/nuscenes_format.hpp"
#include "nova/data/preset.hpp"
#include "nova/eval/report.hpp"
#include "nova/experiment/crossval.hpp"
#include "nova/experiment/nested_choice.hpp"

namespace {
namespace fs = std::filesystem;

// The metrics the summary keeps per row (those a row lacks are left out).
const std::vector<std::string> kSummaryMetrics = {"sAMOTA", "AMOTA", "MOTA", "IDS", "FRAG", "HOTA", "FP", "FN", "GT"};

std::string join(const std::vector<std::string>& v, const char* sep = ",") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// Evaluates `results_dir` (as the dataset's format wrote it) against `data_dir`, restricted to
// `sequences` when given; the report goes to `json_path`.
void evaluate(const nova::DatasetPreset& preset, const std::string& format, const std::string& data_dir,
              const std::string& results_dir, const std::vector<std::string>* sequences,
              const std::string& json_path, const std::string& work_dir) {
  nova::cli::QuietStdout quiet;
  if (format == "kitti") {
    std::string gt = data_dir;
    if (sequences) {
      // A ground-truth view holding only these sequences: the protocol reads DIR/seqmap.txt.
      gt = (fs::path(work_dir) / "gt").string();
      fs::create_directories(gt);
      std::string seqmap;
      for (const auto& line : nova::read_lines((fs::path(data_dir) / "seqmap.txt").string())) {
        const std::string name = line.substr(0, line.find_first_of(" \t"));
        if (std::find(sequences->begin(), sequences->end(), name) != sequences->end()) seqmap += line + "\n";
      }
      nova::write_file_atomic((fs::path(gt) / "seqmap.txt").string(), seqmap);
      for (const char* sub : {"label_02", "calib"}) {
        const fs::path link = fs::path(gt) / sub;
        if (!fs::exists(link) && fs::exists(fs::path(data_dir) / sub))
          fs::create_directory_symlink(fs::absolute(fs::path(data_dir) / sub), link);
      }
    }
    nova::cli::run_command("eval", "kitti", {"--gt", gt, "--results", results_dir, "--config", preset.path, "--json", json_path,
                                  "--no-per-sequence"});
  } else if (format == "nuscenes") {
    const auto [root, version] = nova::resolve_nuscenes_root(data_dir);
    std::vector<std::string> a = {"--gt", root, "--version", version, "--results",
                                  (fs::path(results_dir) / nova::kNuScenesSubmissionFile).string(),
                                  "--config", preset.path, "--json", json_path};
    if (sequences) {
      a.insert(a.end(), {"--eval-set", "fold", "--scenes", join(*sequences)});
    } else {
      a.insert(a.end(), {"--eval-set", "all"});
    }
    nova::cli::run_command("eval", "nuscenes", a);
  } else {
    throw nova::Error("no evaluation for dataset format '" + format + "' (kitti, nuscenes)");
  }
}

// {row name → {metric → value}} of a report's classes and aggregates.
std::map<std::string, std::map<std::string, double>> report_rows(const std::string& json_path) {
  const nova::EvalReport rep = nova::report_from_json(nova::read_text_file(json_path), json_path);
  std::map<std::string, std::map<std::string, double>> out;
  auto add = [&](const nova::MetricRow& r) {
    for (const auto& m : kSummaryMetrics)
      if (const nova::Metric* v = r.find(m)) out[r.name][m] = v->value;
  };
  for (const auto& r : rep.classes) add(r);
  for (const auto& r : rep.aggregates) add(r);
  return out;
}

nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

int run_crossval_cmd(int argc, char** argv) {
  nova::cli::Args args("crossval",
                       "Out-of-fold validation: K folds over the dataset's sequences; each fold is tracked with a\n"
                       "model trained on the other folds only (or --model); the pooled held-out results are\n"
                       "evaluated once with the dataset's protocol, and each fold alone for the spread.");
  args.option("config", "YAML", "dataset preset, e.g. configs/kitti.yaml", std::nullopt, true)
      .option("data", "DIR", "labelled dataset folder", std::nullopt, true)
      .option("out", "DIR", "output folder (results, reports, models, summary.json)", std::nullopt, true)
      .option("folds", "K", "number of folds (sequence i goes to fold i mod K)", "5")
      .option("scorers", "A,B,...", "scorers to compare (scorer registry)", "kinematic,lm,oracle")
      .option("model", "DIR", "use this model in every fold instead of training one per fold (it must not have seen the data)")
      .option("adapter", "DIR", "LoRA adapter directory for --model")
      .option("dataset", "NAME", "dataset format (default: the preset's `dataset`)")
      .option("detector", "NAME", "detector whose detections are read", "pointrcnn")
      .option("scorer-opt", "K=V,...", "extra scorer options")
      .option("threads", "N", "torch threads for training", "2")
      .option("epochs", "N", "override the preset's training epochs")
      .option("choose", "KEY=V1,V2,...",
              "choose the lm's veto or weight (KEY) per class out-of-fold: for each fold, an inner crossval over its\n"
              "training folds tracks with each value, and each class keeps the value of its best sAMOTA + HOTA\n"
              "(AMOTA + HOTA on nuScenes); ties keep the earlier value. The other settings are the preset's and\n"
              "--scorer-opt's")
      .flag("quiet", "no per-fold progress");
  if (!args.parse(argc, argv)) return 0;

  // Everything is checked before anything is written.
  const nova::DatasetPreset preset = nova::load_preset(args.get("config"));
  const std::string format_name = args.has("dataset") ? args.get("dataset") : preset.dataset;
  if (format_name != "kitti" && format_name != "nuscenes")
    throw nova::Error("dataset format '" + format_name + "' has no pooled evaluation here (kitti, nuscenes)");
  auto format = nova::make_dataset_format(format_name);
  const std::vector<std::string> scorers = nova::split_name_list(args.get("scorers"), "--scorers");
  for (const auto& s : scorers)
    if (!nova::has_scorer(s)) throw nova::Error("--scorers: unknown scorer '" + s + "'");
  std::map<std::string, std::string> options;
  if (args.has("model")) options["model"] = args.get("model");
  if (args.has("adapter")) options["adapter"] = args.get("adapter");
  if (args.has("scorer-opt")) nova::parse_scorer_options(args.get("scorer-opt"), "--scorer-opt", options);
  nova::DatasetReadOptions ro;
  ro.detector = args.get("detector");
  ro.load_labels = ro.require_labels = true;
  const std::vector<nova::Sequence> sequences = format->read(args.get("data"), preset, ro);
  std::vector<std::string> names;
  for (const auto& s : sequences) names.push_back(s.name);
  const int k = args.get_int("folds");
  const auto folds = nova::assign_folds(names, k);
  const int threads = args.get_int("threads");
  if (threads < 1 || threads > 256) throw nova::Error("--threads must be in [1, 256]");
  if (args.has("epochs") && (args.get_int("epochs") < 1 || args.get_int("epochs") > 1000))
    throw nova::Error("--epochs must be in [1, 1000]");
  const fs::path out(args.get("out"));
  const bool quiet = args.get_flag("quiet");
  nova::NestedChoice choice;
  if (args.has("choose")) {
    const std::string spec = args.get("choose");
    const std::size_t eq = spec.find('=');
    choice.option = spec.substr(0, eq);
    if (eq == std::string::npos || (choice.option != "veto" && choice.option != "weight"))
      throw nova::Error("--choose: expected veto=V1,V2,... or weight=W1,W2,..., got '" + spec + "'");
    for (const std::string& v : nova::split_name_list(spec.substr(eq + 1), "--choose")) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      const bool in_range = choice.option == "veto" ? (x >= 0 && x <= 1) : (x >= 0 && std::isfinite(x));
      if (end == v.c_str() || *end != '\0' || !in_range)
        throw nova::Error("--choose " + choice.option + ": '" + v + "' is not a number in " +
                          (choice.option == "veto" ? "[0, 1]" : "[0, inf)"));
      choice.values.push_back(v);
    }
    if (k < 3) throw nova::Error("--choose needs --folds >= 3 (an inner crossval over the training folds)");
    if (std::find(scorers.begin(), scorers.end(), "lm") == scorers.end())
      throw nova::Error("--choose chooses a setting of the lm scorer, but --scorers has no lm");
  }

  std::fprintf(stderr, "# nova crossval: preset %s, data %s, %zu sequences in %d folds, scorers %s\n", preset.path.c_str(),
               args.get("data").c_str(), names.size(), k, join(scorers, ", ").c_str());
  for (int f = 0; f < k; ++f) std::fprintf(stderr, "#   fold %d: %s\n", f + 1, join(folds[f], " ").c_str());
  if (!choice.values.empty())
    std::fprintf(stderr, "# lm's %s chosen per class, nested, among %s\n", choice.option.c_str(), join(choice.values, ", ").c_str());

  // One model per training set, trained once and shared by every scorer that needs a model: the
  // outer folds' (OUT/models/fold<k>) and, for --choose, the inner ones trained without two
  // folds (OUT/models/without<a>_<b>; the inner crossvals of outer folds a and b share it).
  std::map<std::string, std::string> trained;
  auto train_in = [&](const std::string& name, const std::vector<std::string>& training) {
    if (auto it = trained.find(name); it != trained.end()) return it->second;
    const std::string dir = (out / "models" / name).string();
    if (fs::exists(fs::path(dir) / "config.json") && fs::exists(fs::path(dir) / "training.json")) {
      std::fprintf(stderr, "# %s: reusing the model in %s\n", name.c_str(), dir.c_str());
    } else {
      std::fprintf(stderr, "# %s: training on %s\n", name.c_str(), join(training, " ").c_str());
      std::vector<std::string> a = {"--config", preset.path, "--data", args.get("data"), "--out", dir,
                                    "--sequences", join(training), "--val-sequences", "none",
                                    "--threads", std::to_string(threads), "--no-progress",
                                    "--detector", args.get("detector")};
      if (args.has("epochs")) a.insert(a.end(), {"--epochs", args.get("epochs")});
      nova::cli::run_command("", "train", a);
    }
    trained[name] = dir;
    return dir;
  };
  auto train = [&](int fold, const std::vector<std::string>& training) {
    return train_in("fold" + std::to_string(fold + 1), training);
  };

  nlohmann::ordered_json summary;
  summary["preset"] = preset.path;
  summary["data"] = args.get("data");
  summary["folds"] = folds;
  summary["scorers"] = nlohmann::ordered_json::object();
  for (const std::string& scorer : scorers) {
    nova::CrossvalHooks hooks;
    // A scorer that reads a model gets one trained per fold unless --model was given.
    const bool needs_model = scorer == "lm" && !args.has("model");
    if (needs_model) hooks.train = train;
    if (!quiet) hooks.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
    nlohmann::ordered_json choice_log = nlohmann::ordered_json::array();
    if (scorer == "lm" && !choice.values.empty()) {
      hooks.choose = [&](int f, const std::vector<std::string>& training) {
        // Inner folds: the other outer folds, each tracked by a model trained without it and without f.
        std::vector<std::vector<std::string>> inner;
        std::vector<int> outer_of;
        for (int g = 0; g < k; ++g)
          if (g != f) {
            inner.push_back(folds[g]);
            outer_of.push_back(g);
          }
        std::vector<nova::Sequence> subset;
        for (const auto& sq : sequences)
          if (std::find(training.begin(), training.end(), sq.name) != training.end()) subset.push_back(sq);
        nova::CrossvalHooks ih;
        if (needs_model)
          ih.train = [&](int j, const std::vector<std::string>& inner_training) {
            const int a = std::min(f, outer_of[j]) + 1, b = std::max(f, outer_of[j]) + 1;
            return train_in("without" + std::to_string(a) + "_" + std::to_string(b), inner_training);
          };
        const fs::path cdir = out / scorer / "choice" / ("fold" + std::to_string(f + 1));
        auto score = [&](const std::vector<nova::SequenceResult>& results, const std::vector<std::string>& names,
                         const std::string& value) {
          const fs::path vdir = cdir / (choice.option + "_" + value);
          format->write_results((vdir / "results").string(), args.get("data"), results);
          const std::string js = (vdir / "eval.json").string();
          evaluate(preset, format_name, args.get("data"), (vdir / "results").string(), &names, js, vdir.string());
          std::map<std::string, double> per_class;
          const std::string primary = format_name == "nuscenes" ? "AMOTA" : "sAMOTA";
          for (const auto& [row, m] : report_rows(js)) {
            const std::string cls = preset.split.canonical(row);  // the protocol's "Car" → "car"
            if (!preset.split.is_known(cls)) continue;              // Base, Novel, All
            const auto gt = m.find("GT");
            if (gt != m.end() && !(gt->second > 0)) continue;  // no ground truth here: says nothing
            if (m.count(primary) && m.count("HOTA")) per_class[cls] = m.at(primary) + m.at("HOTA");
          }
          if (!quiet) {
            std::string line = "  fold " + std::to_string(f + 1) + " choice: " + choice.option + " " + value +
                               " on the training folds, " + primary + " + HOTA:";
            for (const auto& [c, v] : per_class) {
              char buf[32];
              std::snprintf(buf, sizeof buf, " %.2f", 100 * v);
              line += " " + c + buf;
            }
            std::fprintf(stderr, "%s\n", line.c_str());
          }
          return per_class;
        };
        const nova::ClassChoice c =
            nova::choose_per_class(preset, subset, inner, scorer, options, ih, choice, score);
        nlohmann::ordered_json jf;
        jf["fold"] = f + 1;
        jf["chosen"] = c.options;
        jf["scores"] = c.scores;
        choice_log.push_back(jf);
        return c.options;
      };
    }
    const nova::CrossvalRun run = nova::run_crossval(preset, sequences, folds, scorer, options, hooks);

    const fs::path dir = out / scorer;
    format->write_results((dir / "results").string(), args.get("data"), run.results);
    const std::string pooled_json = (dir / "eval.json").string();
    std::fprintf(stderr, "# %s: pooled out-of-fold evaluation\n", scorer.c_str());
    evaluate(preset, format_name, args.get("data"), (dir / "results").string(), nullptr, pooled_json, dir.string());
    const auto pooled = report_rows(pooled_json);

    // Each fold alone, for the spread.
    std::vector<std::map<std::string, std::map<std::string, double>>> per_fold;
    for (int f = 0; f < k; ++f) {
      const fs::path fdir = dir / "folds" / std::to_string(f + 1);
      std::vector<nova::SequenceResult> fold_results;
      for (const auto& r : run.results)
        if (std::find(folds[f].begin(), folds[f].end(), r.name) != folds[f].end()) fold_results.push_back(r);
      format->write_results((fdir / "results").string(), args.get("data"), fold_results);
      const std::string fj = (fdir / "eval.json").string();
      std::fprintf(stderr, "# %s: fold %d alone\n", scorer.c_str(), f + 1);
      evaluate(preset, format_name, args.get("data"), (fdir / "results").string(), &folds[f], fj, fdir.string());
      per_fold.push_back(report_rows(fj));
    }

    nlohmann::ordered_json js;
    long changed = 0, compared = 0;
    double seconds = 0;
    long frames = 0;
    for (const auto& f : run.folds) {
      changed += f.stats.changed_matches;
      compared += f.stats.compared_matches;
      seconds += f.track_seconds;
      frames += f.frames;
    }
    js["frames_per_second"] = seconds > 0 ? frames / seconds : 0.0;
    if (compared > 0) js["changed_associations"] = {{"changed", changed}, {"of", compared}};
    js["rows"] = nlohmann::ordered_json::object();
    for (const auto& [row, metrics] : pooled) {
      nlohmann::ordered_json jr;
      for (const auto& [m, v] : metrics) {
        std::vector<double> vals;
        for (const auto& pf : per_fold) {
          auto it = pf.find(row);
          if (it == pf.end()) continue;
          // A fold without ground truth of this row says nothing about it.
          if (auto gt = it->second.find("GT"); gt != it->second.end() && !(gt->second > 0)) continue;
          auto mv = it->second.find(m);
          if (mv != it->second.end() && std::isfinite(mv->second)) vals.push_back(mv->second);
        }
        nlohmann::ordered_json cell;
        cell["pooled"] = number(v);
        if (!vals.empty()) {
          std::sort(vals.begin(), vals.end());
          cell["fold_min"] = vals.front();
          cell["fold_max"] = vals.back();
          double mean = 0;
          for (double x : vals) mean += x;
          cell["fold_mean"] = mean / vals.size();
        }
        jr[m] = cell;
      }
      js["rows"][row] = jr;
    }
    if (!choice_log.empty()) js["choice"] = choice_log;
    summary["scorers"][scorer] = js;
  }
  nova::write_file_atomic((out / "summary.json").string(), summary.dump(2) + "\n");

  // The side-by-side table: pooled value (fold min … max) per row and scorer.
  const bool nuscenes = format_name == "nuscenes";
  const std::vector<std::string> shown = nuscenes ? std::vector<std::string>{"AMOTA", "MOTA", "IDS", "FRAG", "HOTA"}
                                                  : std::vector<std::string>{"sAMOTA", "MOTA", "IDS", "FRAG", "HOTA"};
  std::printf("out-of-fold, %d folds over %zu sequences (pooled; min..max over the folds holding the class)\n", k, names.size());
  std::vector<std::string> rows;
  for (const auto& c : preset.split.classes()) rows.push_back(c);
  for (const char* a : {"Base", "Novel", "All"}) rows.push_back(a);
  for (const auto& row : rows) {
    bool header = false;
    for (const auto& scorer : scorers) {
      const auto& jr = summary["scorers"][scorer]["rows"];
      // Class rows are named as the protocol names them (KITTI: Car); match case-insensitively.
      const nlohmann::ordered_json* cells = nullptr;
      for (auto it = jr.begin(); it != jr.end(); ++it) {
        std::string a = it.key(), b = row;
        std::transform(a.begin(), a.end(), a.begin(), ::tolower);
        std::transform(b.begin(), b.end(), b.begin(), ::tolower);
        if (a == b) cells = &it.value();
      }
      if (!cells) continue;
      if (!header) {
        std::printf("%-12s", row.c_str());
        for (const auto& m : shown) std::printf(" %22s", m.c_str());
        std::printf("\n");
        header = true;
      }
      std::printf("  %-10s", scorer.c_str());
      for (const auto& m : shown) {
        if (!cells->contains(m) || (*cells)[m]["pooled"].is_null()) {
          std::printf(" %22s", "-");
          continue;
        }
        const auto& c = (*cells)[m];
        const bool count = m == "IDS" || m == "FRAG";
        const double scale = count ? 1.0 : 100.0;
        char buf[64];
        if (c.contains("fold_min"))
          std::snprintf(buf, sizeof buf, count ? "%.0f (%.0f..%.0f)" : "%.2f (%.1f..%.1f)", c["pooled"].get<double>() * scale,
                        c["fold_min"].get<double>() * scale, c["fold_max"].get<double>() * scale);
        else
          std::snprintf(buf, sizeof buf, count ? "%.0f" : "%.2f", c["pooled"].get<double>() * scale);
        std::printf(" %22s", buf);
      }
      std::printf("\n");
    }
  }
  for (const auto& scorer : scorers) {
    const auto& js = summary["scorers"][scorer];
    if (js.contains("changed_associations"))
      std::printf("%s changed %ld of %ld associations against its prior (%.2f %%)\n", scorer.c_str(),
                  js["changed_associations"]["changed"].get<long>(), js["changed_associations"]["of"].get<long>(),
                  100.0 * js["changed_associations"]["changed"].get<long>() /
                      std::max<long>(1, js["changed_associations"]["of"].get<long>()));
  }
  std::fprintf(stderr, "# summary in %s\n", (out / "summary.json").string().c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("crossval", "out-of-fold validation over the dataset's sequences (kinematic, lm, oracle side by side)",
             run_crossval_cmd);
