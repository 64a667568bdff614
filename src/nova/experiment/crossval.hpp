#pragma once
// Out-of-fold validation (`nova crossval`): the dataset's sequences (scenes) are split into K folds;
// each fold is tracked by a scorer built for it — its model trained on the other folds only — and
// the held-out results of all folds are pooled, so every number comes from data no choice saw.
//
//   auto folds = assign_folds(names, 5);                        // every name in exactly one fold
//   CrossvalRun run = run_crossval(preset, sequences, folds, "lm", options, hooks);
//   // run.results: every sequence once, tracked by the fold that held it out
//
// What is data-driven in a scorer is made from the training folds only: the LM's weights by
// hooks.train, and scorer settings chosen on data by hooks.choose (e.g. the per-class veto chosen by
// an inner crossval over the training folds, experiment/nested_choice.hpp). Every other setting
// is the preset's, fixed before the run.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "nova/data/detection.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/tracking_result.hpp"
#include "nova/track/tracker.hpp"

namespace nova {

// Sequence i (in the order given) goes to fold i mod k. Throws nova::Error when k < 2 or k exceeds
// the number of sequences.
std::vector<std::vector<std::string>> assign_folds(const std::vector<std::string>& names, int k);

struct CrossvalHooks {
  // Makes the fold's model from the training folds' sequence names; returns its directory, passed
  // to the scorer as option "model". Unset: the scorer's options are used as given in every fold.
  std::function<std::string(int fold, const std::vector<std::string>& training)> train;
  // Chooses scorer options from the training folds' sequence names only; what it returns is added
  // to the fold's scorer options (after hooks.train, which it may call for inner models). Unset: none.
  std::function<std::map<std::string, std::string>(int fold, const std::vector<std::string>& training)> choose;
  std::function<void(const std::string& line)> progress;  // one line per fold (may be unset)
};

struct FoldOutcome {
  int fold = 0;
  std::vector<std::string> held_out, training;
  std::string model_dir;   // "" when the scorer needs none (or --model was given)
  std::map<std::string, std::string> chosen;  // hooks.choose's options for this fold
  RunStats stats;
  double track_seconds = 0;
  long frames = 0;
};

struct CrossvalRun {
  std::string scorer;
  std::vector<SequenceResult> results;  // pooled out-of-fold results, in the order of `sequences`
  std::vector<FoldOutcome> folds;
};

// Tracks each fold's held-out sequences with `scorer` (scorer registry) built for that fold. A scorer
// that needs ground-truth identity (the oracle) gets its own tied copy of the held-out sequences.
CrossvalRun run_crossval(const DatasetPreset& preset, const std::vector<Sequence>& sequences,
                         const std::vector<std::vector<std::string>>& folds, const std::string& scorer,
                         const std::map<std::string, std::string>& options, const CrossvalHooks& hooks);

}  // namespace nova
