#include "nova/experiment/nested_choice.hpp"

#include <cmath>

#include "nova/core/error.hpp"

namespace nova {

ClassChoice choose_per_class(const DatasetPreset& preset, const std::vector<Sequence>& sequences,
                             const std::vector<std::vector<std::string>>& inner_folds, const std::string& scorer,
                             const std::map<std::string, std::string>& options, const CrossvalHooks& inner_hooks,
                             const NestedChoice& choice, const InnerScorer& score) {
  if (choice.values.empty()) throw Error("nested choice of " + choice.option + ": no candidate values");
  std::vector<std::string> names;
  for (const auto& f : inner_folds) names.insert(names.end(), f.begin(), f.end());
  ClassChoice out;
  for (const std::string& value : choice.values) {
    std::map<std::string, std::string> o = options;
    o[choice.option] = value;
    const CrossvalRun run = run_crossval(preset, sequences, inner_folds, scorer, o, inner_hooks);
    out.scores[value] = score(run.results, names, value);
  }
  for (const std::string& cls : preset.split.classes()) {
    std::string best = choice.values.front();
    double best_score = -INFINITY;
    for (const std::string& value : choice.values) {
      const auto& s = out.scores[value];
      const auto it = s.find(cls);
      if (it == s.end() || !std::isfinite(it->second)) continue;
      if (it->second > best_score) {  // strictly: ties keep the earlier candidate
        best_score = it->second;
        best = value;
      }
    }
    out.options[choice.option + "." + cls] = best;
  }
  return out;
}

}  // namespace nova
