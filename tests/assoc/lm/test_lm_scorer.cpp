// LmScorer through the PairScorer seam: gated cells get the per-pair reference p_yes, gated-out
// cells stay unevaluated; the lm: preset section parses with overrides and rejects unknown keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <fstream>

#include "detection_fixture.hpp"
#include "nova/assoc/lm/lm_config.hpp"
#include "nova/assoc/lm/lm_scorer.hpp"
#include "nova/core/error.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/tokenizer.hpp"
#include "kitti_split_fixture.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

using nova::testing::kitti_split;

// The LM scorer tests' box: 4 × 1.7 × 1.5 m at z = -0.5, score 0.8 (yaw set per call).
const nova::testing::DetectionMaker kBox = nova::testing::det().at(0, 0, -0.5).size(4, 1.7, 1.5).score(0.8);

fs::path write_preset(const std::string& body) {
  const auto dir = fs::temp_directory_path() / ("nova_lm_cfg_" + std::to_string(::getpid())) / "configs";
  fs::create_directories(dir);
  const auto p = dir / "p.yaml";
  std::ofstream(p) << "dataset: kitti\nclasses: [car, pedestrian, cyclist]\nbase: [car, cyclist]\nnovel: [pedestrian]\n"
                   << body;
  return p;
}

// A random tiny 2-layer model on the KITTI split's compact prompt tokenizer (init std 0.1, so its
// p_yes differs between seeds).
std::shared_ptr<model::NovaLm> random_lm(int seed) {
  auto tok = model::compact_prompt_tokenizer(kitti_split(), 400);
  auto cfg = model::arch_config("tiny");
  cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;
  cfg.num_hidden_layers = 2;
  model::InitOptions init;
  init.seed = seed;
  init.init_std = 0.1;
  return model::make_random_nova_lm(cfg, tok, init);
}

}  // namespace

TEST(LmScorer, GatedCellsGetTheReferencePYes) {
  auto split = kitti_split();
  auto m = random_lm(3);
  model::ScorerOptions opt;
  opt.threads = 2;
  LmScorer scorer(m, split, opt);
  EXPECT_EQ(scorer.name(), "lm");

  Track a, b, c;
  a.history = {kBox.frame(4).at(10, 2).yaw(1.0), kBox.frame(5).at(11, 2).yaw(1.1)};
  b.history = {kBox.frame(5).label("pedestrian").at(3, -4).yaw(0.3)};
  c.history = {kBox.frame(2).label("cyclist").at(20, 5).yaw(2.0), kBox.frame(3).label("cyclist").at(21, 5).yaw(2.1),
               kBox.frame(4).label("cyclist").at(22, 5).yaw(2.2), kBox.frame(5).label("cyclist").at(23, 5).yaw(2.3)};
  std::vector<const Track*> tracks = {&a, &b, &c};
  std::vector<Detection> dets = {kBox.frame(6).at(12, 2).yaw(1.2),
                                 kBox.frame(6).label("pedestrian").at(3.5, -4).yaw(0.35),
                                 kBox.frame(6).label("cyclist").at(24, 5).yaw(2.4)};
  GateMask gate;
  gate.rows = 3;
  gate.cols = 3;
  gate.allowed = {1, 0, 1, 0, 1, 1, 1, 1, 0};
  ScoreRequest req;
  req.frame = 6;
  req.tracks = tracks;
  req.detections = dets;
  req.gate = &gate;
  PairScores scores;
  scores.reset(3, 3);
  scorer.score(req, scores);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      EXPECT_EQ(scores.was_evaluated(r, col), gate.at(r, col)) << r << "," << col;
      if (!gate.at(r, col)) continue;
      const float ref = scorer.engine().score_one(tracks[r]->history, dets[col]);
      EXPECT_NEAR(scores.at(r, col), ref, 1e-4) << r << "," << col;
    }
}

// An ensemble asks each member the same questions and reports the mean p_yes (model_ensemble.hpp).
TEST(LmScorer, AnEnsembleReportsTheMeanOfItsMembers) {
  auto split = kitti_split();
  const std::vector<std::shared_ptr<model::NovaLm>> members = {random_lm(3), random_lm(4)};
  model::ScorerOptions opt;
  opt.threads = 2;
  LmScorer ensemble(members, split, opt), first(members[0], split, opt), second(members[1], split, opt);
  EXPECT_EQ(ensemble.members(), 2);
  Track a, b;
  a.history = {kBox.frame(4).at(10, 2).yaw(1.0), kBox.frame(5).at(11, 2).yaw(1.1)};
  b.history = {kBox.frame(5).label("pedestrian").at(3, -4).yaw(0.3)};
  std::vector<const Track*> tracks = {&a, &b};
  std::vector<Detection> dets = {kBox.frame(6).at(12, 2).yaw(1.2), kBox.frame(6).label("pedestrian").at(3.5, -4).yaw(0.35)};
  ScoreRequest req;
  req.frame = 6;
  req.tracks = tracks;
  req.detections = dets;
  PairScores e, p1, p2;
  for (PairScores* s : {&e, &p1, &p2}) s->reset(2, 2);
  ensemble.score(req, e);
  first.score(req, p1);
  second.score(req, p2);
  int differ = 0;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      ASSERT_TRUE(e.was_evaluated(r, c));
      EXPECT_NEAR(e.at(r, c), 0.5f * (p1.at(r, c) + p2.at(r, c)), 1e-6) << r << "," << c;
      differ += std::abs(p1.at(r, c) - p2.at(r, c)) > 1e-3;
    }
  EXPECT_GT(differ, 0);  // two different models, so the mean is not either one
}

TEST(LmConfig, ParsesOverridesAndRejectsUnknownKeys) {
  auto p = write_preset("lm:\n  model: models/x\n  geometry: text\n  bf16: true\n  threads: 3\n");
  DatasetPreset preset = load_preset(p.string());
  LmConfig c = parse_lm_config(preset, {});
  EXPECT_EQ(c.model_dir, (p.parent_path().parent_path() / "models/x").lexically_normal().string());
  EXPECT_EQ(c.scorer.prompt.geometry, model::GeometryMode::Text);
  EXPECT_TRUE(c.scorer.bf16);
  EXPECT_EQ(c.scorer.threads, 3);
  c = parse_lm_config(preset, {{"model", "/abs/m"}, {"bf16", "0"}, {"max_candidates_per_row", "7"}});
  EXPECT_EQ(c.model_dir, "/abs/m");
  EXPECT_FALSE(c.scorer.bf16);
  EXPECT_EQ(c.scorer.max_candidates_per_row, 7);
  EXPECT_THROW(parse_lm_config(preset, {{"colour", "red"}}), Error);
  EXPECT_THROW(parse_lm_config(preset, {{"bf16", "maybe"}}), Error);
  auto bad = write_preset("lm:\n  modle: x\n");
  try {
    parse_lm_config(load_preset(bad.string()), {});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lm.modle: unknown key"), std::string::npos) << e.what();
  }
  auto none = write_preset("");
  EXPECT_THROW(parse_lm_config(load_preset(none.string()), {}), Error);  // no model anywhere
}

TEST(LmConfig, KinematicPriorParsesAndRejectsBadValues) {
  // The shipped default: the LM vetoes the kinematic scorer's pairs (configs/kitti.yaml).
  const LmConfig kitti = parse_lm_config(load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml"), {});
  ASSERT_TRUE(kitti.kinematic_prior.has_value());
  EXPECT_DOUBLE_EQ(kitti.kinematic_prior->weight, 0.0);
  EXPECT_DOUBLE_EQ(kitti.kinematic_prior->veto, 0.08);
  EXPECT_DOUBLE_EQ(kitti.kinematic_prior->veto_margin, 1.0);  // the veto applies at every margin
  EXPECT_FALSE(kitti.kinematic_prior->suppress_vetoed);
  EXPECT_NE(
      format_lm_config(kitti).find("kinematic_prior: {weight: 0, veto: 0.08, veto_margin: 1, suppress_vetoed: false, rescue: 0, rescue_distance: 0}"),
      std::string::npos);
  // The faithful and motion-gated presets run the LM alone.
  for (const char* name : {"/configs/kitti_nova_release.yaml", "/configs/kitti_lm_motion_gated.yaml"})
    EXPECT_FALSE(parse_lm_config(load_preset(std::string(NOVA_SOURCE_DIR) + name), {}).kinematic_prior) << name;
  auto error_of = [](const std::string& body) -> std::string {
    try {
      parse_lm_config(load_preset(write_preset("lm:\n  model: m\n  kinematic_prior: " + body + "\n").string()), {});
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("{weight: 0.5, veto: 0.1}"), "");
  EXPECT_EQ(error_of("{veto: 0.4, veto_margin: 0.17}"), "");
  EXPECT_EQ(error_of("{veto: 0.08, suppress_vetoed: true}"), "");
  EXPECT_NE(error_of("{suppress_vetoed: maybe}").find("lm.kinematic_prior.suppress_vetoed"), std::string::npos);
  EXPECT_NE(error_of("{veto_margin: 2}").find("lm.kinematic_prior.veto_margin: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(error_of("{weight: -1}").find("lm.kinematic_prior.weight: must be >= 0"), std::string::npos);
  EXPECT_NE(error_of("{veto: 1.5}").find("lm.kinematic_prior.veto: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(error_of("{vet: 0.1}").find("lm.kinematic_prior.vet: unknown key"), std::string::npos);
  EXPECT_NE(error_of("0.1").find("lm.kinematic_prior: expected a map"), std::string::npos);
  EXPECT_NE(error_of("{veto: .nan}").find("veto"), std::string::npos);
}

TEST(LmConfig, APerClassVetoOrWeightComesFromThePresetOrTheCommandLineAndNamesAKnownClass) {
  const DatasetPreset p = load_preset(
      write_preset("lm:\n  model: m\n  kinematic_prior: {veto: 0.08, classes: {car: {veto: 0.02}}}\n").string());
  LmConfig c = parse_lm_config(p, {});
  ASSERT_TRUE(c.kinematic_prior);
  EXPECT_EQ(c.kinematic_prior->class_veto, (std::map<std::string, double>{{"car", 0.02}}));
  EXPECT_DOUBLE_EQ(c.kinematic_prior->veto_for("car"), 0.02);
  EXPECT_DOUBLE_EQ(c.kinematic_prior->veto_for("pedestrian"), 0.08);
  EXPECT_NE(format_lm_config(c).find("classes: {car: {veto: 0.02}}"), std::string::npos) << format_lm_config(c);
  // --scorer-opt veto.<class>=V (what `nova crossval --choose veto=...` passes) adds or replaces one.
  c = parse_lm_config(p, {{"veto.pedestrian", "0.16"}, {"veto.car", "0"}, {"weight.cyclist", "0.5"}});
  EXPECT_EQ(c.kinematic_prior->class_veto, (std::map<std::string, double>{{"car", 0.0}, {"pedestrian", 0.16}}));
  EXPECT_EQ(c.kinematic_prior->class_weight, (std::map<std::string, double>{{"cyclist", 0.5}}));
  EXPECT_NE(format_lm_config(c).find("classes: {car: {veto: 0}, cyclist: {weight: 0.5}, pedestrian: {veto: 0.16}}"),
            std::string::npos) << format_lm_config(c);
  auto error_of = [&](const std::string& body, std::map<std::string, std::string> o) -> std::string {
    try {
      parse_lm_config(load_preset(write_preset("lm:\n  model: m\n  kinematic_prior: " + body + "\n").string()), o);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("{classes: {truck: {veto: 0.1}}}", {}).find("lm.kinematic_prior.classes.truck: 'truck' is not one of the preset's classes"),
            std::string::npos);
  EXPECT_NE(error_of("{classes: {car: {veto: 2}}}", {}).find("veto: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(error_of("{classes: {car: {vet: 0.1}}}", {}).find("lm.kinematic_prior.classes.car.vet: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("{classes: {car: {weight: -2}}}", {}).find("weight: must be >= 0"), std::string::npos);
  EXPECT_NE(error_of("{classes: {car: 0.1}}", {}).find("expected a map {veto: V, weight: W}"), std::string::npos);
  EXPECT_NE(error_of("{veto: 0.1}", {{"veto.bus", "0.1"}}).find("--scorer-opt veto.bus: 'bus' is not one of the preset's classes"),
            std::string::npos);
}
