// Nested out-of-fold choice (`nova crossval --choose veto=...`): a fold's chosen settings never see its
// held-out sequences — a planted fold-specific artefact (an inner model "remembers" what it was
// trained on and its scorer refuses those sequences; the inner scorer refuses the outer held-out
// ones) passes through the nested driver — each class gets its own best value, ties keep the
// earlier one, and the chosen options reach the outer fold's scorer.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/experiment/nested_choice.hpp"
#include "trained_on_model.hpp"

using namespace nova;

namespace {

// The "model" option is "trained:a,b,..." (the sequences it saw); tracking one of them throws.
// Every run records the options it was built with and the sequences it tracked.
struct ProbeLog {
  static inline std::vector<std::map<std::string, std::string>> built;
  static inline std::vector<std::string> tracked;
};

class ChoiceProbe : public PairScorer {
 public:
  explicit ChoiceProbe(std::set<std::string> seen) : seen_(std::move(seen)) {}
  std::string name() const override { return "choice_probe"; }
  void begin_sequence(const std::string& name) override {
    if (seen_.count(name)) throw Error("leak: the model was trained on " + name);
    ProbeLog::tracked.push_back(name);
  }
  void score(const ScoreRequest&, PairScores&) override {}

 private:
  std::set<std::string> seen_;
};

ScorerSetup make_choice_probe(const ScorerContext& ctx) {
  ProbeLog::built.push_back(ctx.options);
  ScorerSetup s;
  s.scorer = std::make_unique<ChoiceProbe>(nova::testing::sequences_trained_on(ctx.option("model")));
  return s;
}
NOVA_REGISTER_SCORER("choice_probe", make_choice_probe);

std::vector<Sequence> dataset(int n) {
  std::vector<Sequence> out;
  for (int i = 0; i < n; ++i) {
    Sequence s;
    s.name = "s" + std::to_string(i);
    s.num_frames = 1;
    Frame f;
    f.index = 0;
    s.frames.push_back(f);
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> names_of(const std::vector<Sequence>& seqs) {
  std::vector<std::string> v;
  for (const auto& s : seqs) v.push_back(s.name);
  return v;
}

DatasetPreset two_class_preset() {
  DatasetPreset p;
  p.split = ClassSplit({"car", "pedestrian"}, {}, {"car"}, {"pedestrian"});
  return p;
}

}  // namespace

TEST(NestedChoice, AFoldsChoiceNeverSeesItsHeldOutSequencesAndEachClassGetsItsBest) {
  const DatasetPreset preset = two_class_preset();
  const auto seqs = dataset(8);
  const auto folds = assign_folds(names_of(seqs), 4);
  const NestedChoice choice{"veto", {"0", "0.04", "0.08"}};

  CrossvalHooks outer;
  outer.train = [](int, const std::vector<std::string>& training) { return nova::testing::model_trained_on(training); };
  std::map<int, std::vector<std::string>> scored_on;  // outer fold → sequences the inner scorer saw
  outer.choose = [&](int f, const std::vector<std::string>& training) {
    std::vector<std::vector<std::string>> inner;
    for (int g = 0; g < 4; ++g)
      if (g != f) inner.push_back(folds[g]);
    std::vector<Sequence> subset;
    for (const auto& s : seqs)
      if (std::count(training.begin(), training.end(), s.name)) subset.push_back(s);
    CrossvalHooks ih;
    ih.train = [](int, const std::vector<std::string>& t) { return nova::testing::model_trained_on(t); };
    auto score = [&](const std::vector<SequenceResult>& results, const std::vector<std::string>& names,
                     const std::string& value) {
      for (const auto& r : results)  // the planted artefact: the outer held-out fold must not appear
        if (std::count(folds[f].begin(), folds[f].end(), r.name)) throw Error("leak: choice saw " + r.name);
      scored_on[f] = names;
      // car is best at 0.04; pedestrian ties between 0.04 and 0.08 (the earlier wins).
      const double car = value == "0.04" ? 2 : 1, ped = value == "0" ? 1 : 3;
      return std::map<std::string, double>{{"car", car}, {"pedestrian", ped}};
    };
    return choose_per_class(preset, subset, inner, "choice_probe", {}, ih, choice, score).options;
  };
  ProbeLog::built.clear();
  ProbeLog::tracked.clear();
  const CrossvalRun run = run_crossval(preset, seqs, folds, "choice_probe", {}, outer);

  ASSERT_EQ(run.folds.size(), 4u);
  for (int f = 0; f < 4; ++f) {
    const auto& fo = run.folds[f];
    EXPECT_EQ(fo.chosen, (std::map<std::string, std::string>{{"veto.car", "0.04"}, {"veto.pedestrian", "0.04"}}));
    // The inner scorer saw exactly the outer fold's training sequences.
    auto a = scored_on[f], b = fo.training;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "fold " << f;
  }
  // Per outer fold: 3 candidates × 3 inner folds inner scorers, then the outer scorer; the outer
  // one is built with the chosen options, the inner ones with each candidate.
  ASSERT_EQ(ProbeLog::built.size(), 4u * (3 * 3 + 1));
  for (int f = 0; f < 4; ++f) {
    const auto& outer_opts = ProbeLog::built[f * 10 + 9];
    EXPECT_EQ(outer_opts.at("veto.car"), "0.04");
    EXPECT_EQ(outer_opts.at("veto.pedestrian"), "0.04");
    EXPECT_EQ(ProbeLog::built[f * 10].at("veto"), "0");
    EXPECT_EQ(ProbeLog::built[f * 10 + 8].at("veto"), "0.08");
  }
  // Each inner fold of each outer fold is tracked once per candidate, the outer folds once each.
  EXPECT_EQ(ProbeLog::tracked.size(), 4u * (3 * 6 + 2));
}

TEST(NestedChoice, ALeakingInnerTrainerIsCaught) {
  const DatasetPreset preset = two_class_preset();
  const auto seqs = dataset(6);
  const std::vector<std::string> all = names_of(seqs);
  const auto folds = assign_folds(all, 3);
  CrossvalHooks leaky;
  leaky.train = [&](int, const std::vector<std::string>&) { return nova::testing::model_trained_on(all); };  // saw everything
  auto score = [](const std::vector<SequenceResult>&, const std::vector<std::string>&, const std::string&) {
    return std::map<std::string, double>{};
  };
  EXPECT_THROW(choose_per_class(preset, seqs, folds, "choice_probe", {}, leaky, NestedChoice{"veto", {"0"}}, score), Error);
  // No candidates is a one-line error; a class nobody scored keeps the first value.
  EXPECT_THROW(choose_per_class(preset, seqs, folds, "choice_probe", {}, CrossvalHooks{}, NestedChoice{"veto", {}}, score),
               Error);
  CrossvalHooks fair;
  fair.train = [](int, const std::vector<std::string>& t) { return nova::testing::model_trained_on(t); };
  const ClassChoice c = choose_per_class(preset, seqs, folds, "choice_probe", {}, fair, NestedChoice{"veto", {"0.1", "0.2"}}, score);
  EXPECT_EQ(c.options, (std::map<std::string, std::string>{{"veto.car", "0.1"}, {"veto.pedestrian", "0.1"}}));
}
