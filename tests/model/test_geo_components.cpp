// Geometry Encoder + quality head: layer shapes and the release's key names, a hand-computed
// forward, geo_components.safetensors round trip, and a whole model directory written by
// write_model_dir loading back through NovaLm::load.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include <torch/torch.h>

#include "nova/core/error.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/geo_components.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/lm_pair_engine.hpp"
#include "nova/model/safetensors.hpp"
#include "nova/model/tokenizer.hpp"
#include "kitti_split_fixture.hpp"

using namespace nova;
using namespace nova::model;
namespace fs = std::filesystem;

namespace {
using nova::testing::kitti_split;

}  // namespace

TEST(GeoComponents, ReleaseKeyNamesAndShapes) {
  GeoComponents head(24);
  std::map<std::string, std::vector<int64_t>> want = {
      {"geo_encoder.mlp.0.weight", {1024, 9}},  {"geo_encoder.mlp.0.bias", {1024}},
      {"geo_encoder.mlp.1.weight", {1024}},     {"geo_encoder.mlp.1.bias", {1024}},
      {"geo_encoder.mlp.3.weight", {1024, 1024}}, {"geo_encoder.mlp.3.bias", {1024}},
      {"geo_encoder.mlp.5.weight", {24, 1024}}, {"geo_encoder.mlp.5.bias", {24}},
      {"score_head.0.weight", {256, 24}},       {"score_head.0.bias", {256}},
      {"score_head.2.weight", {1, 256}},        {"score_head.2.bias", {1}}};
  std::map<std::string, std::vector<int64_t>> got;
  for (const auto& p : head->named_parameters(true)) got[p.key()] = p.value().sizes().vec();
  EXPECT_EQ(got, want);
}

TEST(GeoComponents, ForwardIsLinearLayerNormGeluStack) {
  torch::manual_seed(3);
  GeoComponents head(16);
  torch::NoGradGuard ng;
  for (auto& p : head->named_parameters(true)) p.value().normal_(0, 0.1);
  auto x = torch::randn({5, 9});
  auto P = head->named_parameters(true);
  auto lin = [&](const torch::Tensor& v, const std::string& n) {
    return v.matmul(P[n + ".weight"].t()) + P[n + ".bias"];
  };
  auto gelu = [](const torch::Tensor& v) { return 0.5 * v * (1 + torch::erf(v / std::sqrt(2.0))); };
  auto h = lin(x, "geo_encoder.mlp.0");
  auto mu = h.mean(-1, true), var = (h - mu).pow(2).mean(-1, true);
  h = (h - mu) / torch::sqrt(var + 1e-5) * P["geo_encoder.mlp.1.weight"] + P["geo_encoder.mlp.1.bias"];
  h = lin(gelu(lin(gelu(h), "geo_encoder.mlp.3")), "geo_encoder.mlp.5");
  EXPECT_LT((head->encode(x) - h).abs().max().item<double>(), 1e-5);
  auto q = torch::sigmoid(lin(gelu(lin(h, "score_head.0")), "score_head.2")).squeeze(-1);
  auto got = head->quality(h);
  EXPECT_EQ(got.sizes(), (std::vector<int64_t>{5}));
  EXPECT_LT((got - q).abs().max().item<double>(), 1e-6);
  EXPECT_TRUE((got > 0).all().item<bool>() && (got < 1).all().item<bool>());
}

TEST(GeoComponents, GeoComponentsRoundTripAndShapeErrors) {
  torch::manual_seed(4);
  GeoComponents a(32), b(32), wrong(48);
  const auto path = (fs::temp_directory_path() / ("nova_geo_" + std::to_string(::getpid()) + ".safetensors")).string();
  save_geo_components(a, path);
  load_geo_components(b, path);
  auto x = torch::randn({2, 9});
  torch::NoGradGuard ng;
  EXPECT_TRUE(torch::equal(a->encode(x), b->encode(x)));
  try {
    load_geo_components(wrong, path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("geo_encoder.mlp.5.weight: shape [32, 1024] does not match the model's [48, 1024]"),
              std::string::npos)
        << e.what();
  }
}

TEST(GeoComponents, GeometryFrameTravelsInTheMetadata) {
  GeoComponents a(16), b(16);
  const auto path = (fs::temp_directory_path() / ("nova_geo_frame_" + std::to_string(::getpid()) + ".safetensors")).string();
  a->geometry_frame = GeometryFrame::TrackRelative;
  save_geo_components(a, path);
  EXPECT_EQ(SafetensorsFile::open(path).metadata().at("nova.geometry_frame"), "track_relative");
  load_geo_components(b, path);
  EXPECT_EQ(b->geometry_frame, GeometryFrame::TrackRelative);
  // A file without the key (the release's) is the absolute frame.
  save_parameters(*a, path, DType::F32, {{"format", "pt"}});
  load_geo_components(b, path);
  EXPECT_EQ(b->geometry_frame, GeometryFrame::Absolute);
  save_parameters(*a, path, DType::F32, {{"format", "pt"}, {"nova.geometry_frame", "sideways"}});
  try {
    load_geo_components(b, path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nova.geometry_frame: unknown geometry frame 'sideways'"), std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

TEST(GeoComponents, ModelDirectoryRoundTrip) {
  auto split = kitti_split();
  auto tok = compact_prompt_tokenizer(split, 400);
  ASSERT_EQ(tok->encode(" Yes").size(), 1u);
  ASSERT_EQ(tok->encode(" No").size(), 1u);
  auto cfg = arch_config("tiny");
  cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;
  cfg.num_hidden_layers = 2;
  InitOptions init;
  init.seed = 9;
  init.init_std = 0.1;
  auto m = make_random_nova_lm(cfg, tok, init);
  const auto dir = fs::temp_directory_path() / ("nova_model_dir_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_model_dir(*m, dir.string(), DType::F32);
  for (const char* f : {"config.json", "model.safetensors", "tokenizer.json", "geo_components.safetensors"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  auto back = NovaLm::load(dir.string());
  EXPECT_EQ(back->box_id, m->box_id);
  EXPECT_EQ(back->yes_id, m->yes_id);
  Detection h, c;
  h.frame = 1;
  h.label = "car";
  h.box = {1, 2, 0, 4, 2, 1.5, 0.3};
  h.score = 0.8;
  c = h;
  c.frame = 2;
  c.box.x = 1.5;
  LmPairEngine s1(m, split), s2(back, split);
  std::vector<Detection> hist = {h};
  const float p1 = s1.score_one(hist, c), p2 = s2.score_one(hist, c);
  EXPECT_GT(p1, 0.0f);
  EXPECT_LT(p1, 1.0f);
  EXPECT_FLOAT_EQ(p1, p2);
  // The geometry really enters: moving the candidate changes p_yes.
  c.box.x = 30;
  EXPECT_GT(std::abs(s1.score_one(hist, c) - p1), 1e-6);
  // No geometry weights: an error unless allowed.
  fs::remove(dir / "geo_components.safetensors");
  EXPECT_THROW(NovaLm::load(dir.string()), Error);
}
