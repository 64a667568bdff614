// The lm scorer's factory wires the model as the preset says: on the kinematic prior it is a
// PriorFusedScorer with the preset's veto, and the tracker settings are the kinematic scorer's
// (per-class lifecycle kept) with lm.tracker on top; without a prior it is the LM alone on the
// tracker section; a model trained with another Base/Novel split or geometry frame is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "error_of.hpp"
#include "kitti_split_fixture.hpp"
#include "nova/assoc/lm/lm_scorer.hpp"
#include "nova/assoc/lm/lm_scorer_factory.hpp"
#include "nova/assoc/prior_fused_scorer.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/nova_lm.hpp"

using namespace nova;
namespace fs = std::filesystem;
using nova::testing::error_of;

namespace {

const fs::path kRoot = fs::temp_directory_path() / ("nova_lm_factory_" + std::to_string(::getpid()));

// A random tiny model directory (KITTI classes), written once.
const fs::path& model_dir() {
  static const fs::path dir = [] {
    const fs::path d = kRoot / "model";
    fs::create_directories(d);
    auto tok = model::compact_prompt_tokenizer(nova::testing::kitti_split(), 400);
    auto cfg = model::arch_config("tiny");
    cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;
    cfg.num_hidden_layers = 1;
    auto m = model::make_random_nova_lm(cfg, tok, model::InitOptions{});
    model::write_model_dir(*m, d.string());
    return d;
  }();
  return dir;
}

DatasetPreset preset(const std::string& lm_section, const std::string& extra = "") {
  const fs::path p = kRoot / "configs" / "p.yaml";
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "dataset: kitti\nclasses: [car, pedestrian, cyclist]\nbase: [car, cyclist]\nnovel: [pedestrian]\n"
                   << "tracker: {history: 3, max_age: 5, min_hits: 1}\n"
                   << "kinematic:\n  tracker:\n    classes:\n      car: {min_hits: 2, max_age: 1}\n"
                   << "lm:\n  model: " << model_dir().string() << "\n" << lm_section << extra;
  return load_preset(p.string());
}

}  // namespace

TEST(LmScorerFactory, OnTheKinematicPriorKeepsItsLifecycleWithLmTrackerOnTop) {
  const DatasetPreset p = preset("  kinematic_prior: {veto: 0.3}\n  tracker: {hit_credit: p_yes}\n");
  ScorerSetup s = make_lm_scorer(ScorerContext{p, {}});
  auto* fused = dynamic_cast<PriorFusedScorer*>(s.scorer.get());
  ASSERT_NE(fused, nullptr);
  EXPECT_EQ(fused->name(), "lm+kinematic");
  EXPECT_EQ(s.tracker.for_class("car").min_hits, 2);   // kinematic.tracker's class setting kept
  EXPECT_EQ(s.tracker.for_class("car").max_age, 1);
  EXPECT_EQ(s.tracker.for_class("pedestrian").max_age, 5);  // tracker: section underneath
  EXPECT_EQ(s.tracker.for_class("car").hit_credit, HitCredit::PYes);  // lm.tracker on top, every class
  EXPECT_EQ(s.tracker.for_class("cyclist").hit_credit, HitCredit::PYes);
  EXPECT_NE(s.description.find("veto: 0.3"), std::string::npos) << s.description;
}

TEST(LmScorerFactory, WithoutAPriorTheLmAloneOnTheTrackerSection) {
  const DatasetPreset p = preset("  tracker: {max_age: 7}\n");
  ScorerSetup s = make_lm_scorer(ScorerContext{p, {}});
  EXPECT_NE(dynamic_cast<LmScorer*>(s.scorer.get()), nullptr);
  EXPECT_EQ(s.tracker.for_class("car").max_age, 7);
  EXPECT_EQ(s.tracker.for_class("car").min_hits, 1);  // kinematic.tracker plays no part
  EXPECT_EQ(s.tracker.for_class("car").hit_credit, HitCredit::One);
}

TEST(LmScorerFactory, RefusesAModelOfAnotherSplitOrGeometryFrame) {
  const fs::path other = kRoot / "other_split";
  fs::remove_all(other);
  fs::copy(model_dir(), other);
  std::ofstream(other / "training.json") << R"({"class_split": {"base": ["car"], "novel": ["pedestrian", "cyclist"]}})";
  const DatasetPreset p = preset("");
  std::map<std::string, std::string> opt = {{"model", other.string()}};
  EXPECT_NE(error_of([&] { make_lm_scorer(ScorerContext{p, opt}); }).find("was trained with Base [car]"), std::string::npos);
  const DatasetPreset rel = preset("", "train: {geometry_frame: track_relative}\n");
  EXPECT_NE(error_of([&] { make_lm_scorer(ScorerContext{rel, {}}); }).find("geometry frame"), std::string::npos);
}

// A model directory with ensemble.json loads every member (model_ensemble.hpp); a malformed list,
// a name leaving the directory, a missing or nested member, or a member of another split is refused.
TEST(LmScorerFactory, AnEnsembleDirectoryLoadsEveryMemberAndRefusesABadList) {
  const fs::path ens = kRoot / "ensemble";
  fs::remove_all(ens);
  fs::create_directories(ens);
  fs::copy(model_dir(), ens / "a");
  fs::copy(model_dir(), ens / "b");
  auto list = [&](const std::string& json) { std::ofstream(ens / "ensemble.json") << json; };
  const DatasetPreset p = preset("");
  const std::map<std::string, std::string> opt = {{"model", ens.string()}};
  list(R"({"members": ["a", "b"]})");
  ScorerSetup s = make_lm_scorer(ScorerContext{p, opt});
  auto* lm = dynamic_cast<LmScorer*>(s.scorer.get());
  ASSERT_NE(lm, nullptr);
  EXPECT_EQ(lm->members(), 2);
  EXPECT_NE(s.description.find("ensemble: 2 members"), std::string::npos) << s.description;
  auto refused = [&](const std::string& json, const std::string& says) {
    list(json);
    const std::string e = error_of([&] { make_lm_scorer(ScorerContext{p, opt}); });
    EXPECT_NE(e.find(says), std::string::npos) << json << " -> " << e;
    EXPECT_NE(e.find("ensemble.json"), std::string::npos) << e;
  };
  refused(R"({"members": []})", "at least one member");
  refused(R"({"members": "a"})", "at least one member");
  refused(R"({"members": ["a"], "mean": "geometric"})", "only the key");
  refused(R"({"members": ["a", 3]})", "members[1]: expected a directory name");
  refused(R"({"members": ["../model"]})", "members[0] '../model'");
  refused(R"({"members": ["a", "a"]})", "listed twice");
  refused(R"({"members": ["c"]})", "no such model directory");
  refused(R"({"members": ["a",)", "ensemble.json: invalid JSON: ");
  fs::create_directories(ens / "nested");
  std::ofstream(ens / "nested" / "ensemble.json") << R"({"members": ["x"]})";
  refused(R"({"members": ["a", "nested"]})", "is itself an ensemble");
  // Every member is checked against the preset, as one model is.
  std::ofstream(ens / "b" / "training.json") << R"({"class_split": {"base": ["car"], "novel": ["pedestrian", "cyclist"]}})";
  list(R"({"members": ["a", "b"]})");
  EXPECT_NE(error_of([&] { make_lm_scorer(ScorerContext{p, opt}); }).find("was trained with Base [car]"), std::string::npos);
}
