// Out-of-fold validation: every sequence lands in exactly one fold; the pooled results hold every
// sequence once, tracked by its own fold; a fold's model never saw its held-out sequences — a
// planted fold-specific artefact (the model "remembers" the sequences it was trained on, and its
// scorer refuses to track any of them) passes through the driver, and a leaking trainer is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/experiment/crossval.hpp"
#include "trained_on_model.hpp"

using namespace nova;

namespace {

std::vector<std::string> names(int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back("s" + std::to_string(i));
  return v;
}

// A scorer whose "model" option lists the sequences it was trained on; tracking one of them throws.
class LeakProbe : public PairScorer {
 public:
  explicit LeakProbe(std::set<std::string> seen) : seen_(std::move(seen)) {}
  std::string name() const override { return "leak_probe"; }
  void begin_sequence(const std::string& name) override {
    if (seen_.count(name)) throw Error("leak: the model was trained on held-out sequence " + name);
    tracked.push_back(name);
  }
  void score(const ScoreRequest& req, PairScores& s) override {}
  static inline std::vector<std::string> tracked;

 private:
  std::set<std::string> seen_;
};

ScorerSetup make_probe(const ScorerContext& ctx) {
  ScorerSetup s;
  s.scorer = std::make_unique<LeakProbe>(nova::testing::sequences_trained_on(ctx.option("model")));
  return s;
}
NOVA_REGISTER_SCORER("leak_probe", make_probe);

std::vector<Sequence> dataset(int n) {
  std::vector<Sequence> out;
  for (const auto& name : names(n)) {
    Sequence s;
    s.name = name;
    s.num_frames = 2;
    for (int i = 0; i < 2; ++i) {
      Frame f;
      f.index = i;
      Detection d;
      d.box = Box3D{1.0 * i, 0, 0, 4, 2, 1.5, 0};
      d.label = "car";
      d.score = 1;
      f.detections.push_back(d);
      s.frames.push_back(f);
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(Crossval, EverySequenceLandsInExactlyOneFold) {
  for (int n : {2, 3, 7, 10}) {
    for (int k = 2; k <= n; ++k) {
      const auto folds = assign_folds(names(n), k);
      ASSERT_EQ(static_cast<int>(folds.size()), k);
      std::multiset<std::string> all;
      std::size_t smallest = 1000, largest = 0;
      for (const auto& f : folds) {
        all.insert(f.begin(), f.end());
        smallest = std::min(smallest, f.size());
        largest = std::max(largest, f.size());
      }
      const auto expected = names(n);
      EXPECT_EQ(all, std::multiset<std::string>(expected.begin(), expected.end())) << n << " / " << k;
      EXPECT_LE(largest - smallest, 1u);
      EXPECT_GE(smallest, 1u);
    }
  }
}

TEST(Crossval, BadFoldCountsAreOneLineErrors) {
  auto error_of = [](const std::vector<std::string>& n, int k) {
    try {
      assign_folds(n, k);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of(names(10), 11), "--folds 11 is more than the 10 sequences of the dataset");
  EXPECT_EQ(error_of(names(10), 1), "--folds must be >= 2, got 1");
  EXPECT_EQ(error_of({"a", "b", "a"}, 2), "sequence 'a' appears twice in the dataset");
}

TEST(Crossval, AFoldsModelNeverSeesItsHeldOutSequences) {
  DatasetPreset preset;
  const auto seqs = dataset(7);
  const auto folds = assign_folds(names(7), 3);
  CrossvalHooks hooks;
  std::vector<std::vector<std::string>> trained_on;
  hooks.train = [&](int fold, const std::vector<std::string>& training) {
    trained_on.push_back(training);
    return nova::testing::model_trained_on(training);
  };
  LeakProbe::tracked.clear();
  const CrossvalRun run = run_crossval(preset, seqs, folds, "leak_probe", {}, hooks);
  ASSERT_EQ(trained_on.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(trained_on[f].size() + folds[f].size(), 7u);
    for (const auto& h : folds[f])
      EXPECT_EQ(std::count(trained_on[f].begin(), trained_on[f].end(), h), 0) << "fold " << f << " trained on " << h;
  }
  // Pooled results: every sequence once, in the dataset's order; each tracked exactly once.
  ASSERT_EQ(run.results.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(run.results[i].name, seqs[i].name);
  EXPECT_EQ(LeakProbe::tracked.size(), 7u);

  // The control: a trainer that uses every sequence plants a leak, and the probe catches it.
  CrossvalHooks leaky;
  leaky.train = [&](int, const std::vector<std::string>&) { return nova::testing::model_trained_on(names(7)); };
  EXPECT_THROW(run_crossval(preset, seqs, folds, "leak_probe", {}, leaky), Error);
}
