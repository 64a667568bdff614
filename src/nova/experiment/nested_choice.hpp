#pragma once
// Nested out-of-fold choice of one scorer option per class (`nova crossval --choose veto=...`).
//
// For an outer fold, the candidates are compared by an inner crossval over that fold's training
// sequences only: each inner fold is tracked with a model that never saw it, with every candidate
// value; the pooled inner results are scored per class; each class gets the value of its best
// score. The outer fold is then tracked with those values, so its numbers stay out-of-fold: neither
// its model nor its settings saw it.
//
//   NestedChoice c{"veto", {"0", "0.04", "0.08"}};
//   auto chosen = choose_per_class(preset, training_sequences, inner_folds, "lm", options, inner_hooks,
//                                  c, score_per_class);   // {"veto.car": "0.04", ...}
//
// Classes are independent when the scorer's tracker gates by class (the kinematic prior's KITTI
// tracker: one tracker per class), so one inner run per value serves every class.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "nova/experiment/crossval.hpp"

namespace nova {

struct NestedChoice {
  std::string option;               // scorer option, set per class as "<option>.<class>"
  std::vector<std::string> values;  // candidates; on a tie the earlier one wins
};

// Scores pooled inner out-of-fold results per class (higher is better), e.g. sAMOTA + HOTA from
// the dataset's protocol. `value` is the candidate that produced them (for file names, progress).
using InnerScorer = std::function<std::map<std::string, double>(const std::vector<SequenceResult>& results,
                                                                const std::vector<std::string>& sequences,
                                                                const std::string& value)>;

struct ClassChoice {
  std::map<std::string, std::string> options;  // "<option>.<class>" → chosen value
  // Per candidate value, its inner score per class (what the choice saw).
  std::map<std::string, std::map<std::string, double>> scores;
};

// `sequences`: the outer fold's training sequences only; `inner_folds` partition their names.
// `inner_hooks.train` makes each inner fold's model from the other inner folds. Classes are the
// preset's; a class no candidate scored (no ground truth inside) keeps the first value. Throws
// nova::Error when there are no candidates or an inner fold names a sequence not given.
ClassChoice choose_per_class(const DatasetPreset& preset, const std::vector<Sequence>& sequences,
                             const std::vector<std::vector<std::string>>& inner_folds, const std::string& scorer,
                             const std::map<std::string, std::string>& options, const CrossvalHooks& inner_hooks,
                             const NestedChoice& choice, const InnerScorer& score);

}  // namespace nova
