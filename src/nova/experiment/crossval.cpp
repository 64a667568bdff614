#include "nova/experiment/crossval.hpp"

#include <algorithm>
#include <chrono>
#include <set>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"

namespace nova {

std::vector<std::vector<std::string>> assign_folds(const std::vector<std::string>& names, int k) {
  if (k < 2) throw Error("--folds must be >= 2, got " + std::to_string(k));
  if (static_cast<std::size_t>(k) > names.size())
    throw Error("--folds " + std::to_string(k) + " is more than the " + std::to_string(names.size()) +
                " sequences of the dataset");
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second) throw Error("sequence '" + n + "' appears twice in the dataset");
  std::vector<std::vector<std::string>> folds(static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < names.size(); ++i) folds[i % k].push_back(names[i]);
  return folds;
}

CrossvalRun run_crossval(const DatasetPreset& preset, const std::vector<Sequence>& sequences,
                         const std::vector<std::vector<std::string>>& folds, const std::string& scorer,
                         const std::map<std::string, std::string>& options, const CrossvalHooks& hooks) {
  CrossvalRun run;
  run.scorer = scorer;
  std::map<std::string, SequenceResult> by_name;
  for (int f = 0; f < static_cast<int>(folds.size()); ++f) {
    FoldOutcome out;
    out.fold = f;
    out.held_out = folds[f];
    for (int g = 0; g < static_cast<int>(folds.size()); ++g)
      if (g != f) out.training.insert(out.training.end(), folds[g].begin(), folds[g].end());
    ScorerContext ctx{preset, options};
    if (hooks.train) {
      out.model_dir = hooks.train(f, out.training);
      ctx.options["model"] = out.model_dir;
    }
    if (hooks.choose) {
      out.chosen = hooks.choose(f, out.training);
      for (const auto& [k, v] : out.chosen) ctx.options[k] = v;
    }
    ScorerSetup setup = make_scorer(scorer, ctx);
    std::vector<Sequence> held;
    for (const Sequence& s : sequences)
      if (std::find(out.held_out.begin(), out.held_out.end(), s.name) != out.held_out.end()) held.push_back(s);
    if (held.size() != out.held_out.size()) throw Error("fold " + std::to_string(f + 1) + " names a sequence the dataset does not hold");
    if (setup.gt_tie) tie_sequences_to_gt(held, *setup.gt_tie);
    Tracker tracker(setup.tracker, *setup.scorer);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Sequence& s : held) {
      by_name[s.name] = tracker.run(s);
      out.frames += static_cast<long>(s.frames.size());
    }
    out.track_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.stats = tracker.run_stats();
    if (hooks.progress) {
      std::string line = scorer + " fold " + std::to_string(f + 1) + "/" + std::to_string(folds.size()) + ": tracked";
      for (const auto& n : out.held_out) line += " " + n;
      line += " (" + std::to_string(out.frames) + " frames";
      if (!out.model_dir.empty()) line += ", model " + out.model_dir;
      for (const auto& [k, v] : out.chosen) line += ", " + k + " " + v;
      line += ")";
      if (const std::string c = changed_associations_line(scorer, out.stats); !c.empty()) line += "; " + c;
      hooks.progress(line);
    }
    run.folds.push_back(std::move(out));
  }
  for (const Sequence& s : sequences) {
    auto it = by_name.find(s.name);
    if (it == by_name.end()) throw Error("sequence '" + s.name + "' is in no fold");
    run.results.push_back(std::move(it->second));
  }
  return run;
}

}  // namespace nova
