// The fast batched scorer (shared header KV, one row per track with block-masked candidates,
// positions continuing after the history) gives the same p_yes as one prompt per pair, to 1e-4 in
// fp32, for the tiny shape and for a reduced-layer Qwen2.5-0.5B-width shape (and to 1e-5 for a
// phi3-tiny model with a SentencePiece-style tokenizer); bf16 scoring runs on
// a decoder whose weights are exactly a one-time cast of the fp32 ones, and stays close to fp32.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

#include "nova/core/error.hpp"
#include "nova/model/lora_adapter.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/lm_pair_engine.hpp"
#include "nova/model/tokenizer.hpp"
#include "kitti_split_fixture.hpp"
#include "metaspace_prompt_tokenizer.hpp"

using namespace nova;
using namespace nova::model;

namespace {

using nova::testing::kitti_split;

struct RandomFrame {
  std::vector<std::vector<Detection>> tracks;
  std::vector<Detection> detections;
  std::vector<PairRef> pairs;
};

RandomFrame random_frame(uint32_t seed, int n_tracks, int n_dets, double keep) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const std::vector<std::string> labels = {"car", "pedestrian", "cyclist", "van", "stroller"};
  auto random_det = [&](int frame) {  // any label, box and score
    Detection d;
    d.frame = frame;
    d.label = labels[rng() % labels.size()];
    d.box = {u(rng) * 60 - 10, u(rng) * 30 - 15, u(rng) * 2 - 1, 1 + u(rng) * 4, 0.5 + u(rng) * 2, 1 + u(rng), u(rng) * 6 - 3};
    d.score = u(rng);
    return d;
  };
  const int frame = 20 + static_cast<int>(rng() % 80);
  RandomFrame f;
  for (int t = 0; t < n_tracks; ++t) {
    std::vector<Detection> h;
    const int len = static_cast<int>(rng() % 6);  // 0 = "(none)", > 3 = truncated to L
    for (int k = 0; k < len; ++k) h.push_back(random_det(frame - len + k));
    f.tracks.push_back(h);
  }
  for (int d = 0; d < n_dets; ++d) f.detections.push_back(random_det(frame));
  for (int t = 0; t < n_tracks; ++t)
    for (int d = 0; d < n_dets; ++d)
      if (u(rng) < keep) f.pairs.push_back({t, d});
  return f;
}

double compare(LmPairEngine& s, const RandomFrame& f, std::vector<float>* fast_out = nullptr) {
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  std::vector<float> fast;
  s.score_batch(hs, f.detections, f.pairs, fast);
  double worst = 0;
  for (size_t i = 0; i < f.pairs.size(); ++i) {
    const float ref = s.score_one(f.tracks[f.pairs[i].history], f.detections[f.pairs[i].candidate]);
    worst = std::max(worst, double(std::abs(ref - fast[i])));
  }
  if (fast_out) *fast_out = fast;
  return worst;
}

double spread(const std::vector<float>& v) {
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

std::shared_ptr<NovaLm> tiny_model(uint64_t seed) {
  auto tok = compact_prompt_tokenizer(kitti_split(), 512);
  auto cfg = arch_config("tiny");
  cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;
  InitOptions init;
  init.seed = seed;
  init.init_std = 0.12;
  init.norm_jitter = 0.1;
  return make_random_nova_lm(cfg, tok, init);
}

}  // namespace

TEST(FastPath, TinyShapeEqualsPerPair) {
  auto m = tiny_model(1);
  ScorerOptions opt;
  opt.threads = 2;
  LmPairEngine s(m, kitti_split(), opt);
  auto f = random_frame(11, 7, 9, 0.7);
  std::vector<float> p;
  EXPECT_LE(compare(s, f, &p), 1e-4);
  EXPECT_GT(spread(p), 1e-3) << "p_yes hardly varies: the comparison would prove little";
}

TEST(FastPath, SplitRowsAndSeveralForwardsStillEqual) {
  auto m = tiny_model(2);
  ScorerOptions opt;
  opt.threads = 2;
  opt.max_candidates_per_row = 2;    // a track's candidates spread over several rows
  opt.max_tokens_per_forward = 200;  // several forwards per call
  LmPairEngine s(m, kitti_split(), opt);
  auto f = random_frame(12, 5, 6, 0.9);
  s.reset_counters();
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  std::vector<float> fast;
  s.score_batch(hs, f.detections, f.pairs, fast);
  EXPECT_GT(s.counters().forwards, 1);
  EXPECT_LE(compare(s, f), 1e-4);
}

TEST(FastPath, TextGeometryModeEqualsPerPair) {
  auto m = tiny_model(3);
  ScorerOptions opt;
  opt.threads = 2;
  opt.prompt.geometry = GeometryMode::Text;
  LmPairEngine s(m, kitti_split(), opt);
  EXPECT_LE(compare(s, random_frame(13, 4, 5, 0.8)), 1e-4);
}

// A Phi-3-family model (phi3-tiny: LongRoPE, no biases) with a SentencePiece-style tokenizer
// (Phi-3's Prepend + Replace normaliser): the sections after the header are encoded as its
// continuation, so an empty history's "(none)" and text geometry's "Box:[" get no "▁" the whole
// prompt lacks, and the fast path equals the per-pair path in both geometry modes.
TEST(FastPath, Phi3WithAMetaspaceTokenizerEqualsPerPairInBothGeometryModes) {
  auto tok = nova::testing::metaspace_prompt_tokenizer(kitti_split(), nova::testing::MetaspaceStyle::PrependNormalizer);
  auto cfg = arch_config("phi3-tiny");
  cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;
  InitOptions init;
  init.seed = 9;
  init.init_std = 0.12;
  init.norm_jitter = 0.1;
  auto m = make_random_nova_lm(cfg, tok, init);
  ASSERT_EQ(m->lm->config.model_type, "phi3");
  ASSERT_FALSE(m->tokenizer->byte_level());
  auto f = random_frame(17, 6, 5, 0.8);
  f.tracks.front().clear();  // an empty history: "(none)" opens its section
  for (auto geometry : {GeometryMode::BoxToken, GeometryMode::Text}) {
    const char* mode = geometry == GeometryMode::Text ? "text geometry" : "box tokens";
    ScorerOptions opt;
    opt.threads = 2;
    opt.prompt.geometry = geometry;
    LmPairEngine s(m, kitti_split(), opt);
    std::vector<float> p;
    const double worst = compare(s, f, &p);
    std::printf("phi3-tiny + metaspace tokenizer, %s: max |fast - per-pair| = %.2e over %zu pairs\n", mode, worst,
                f.pairs.size());
    EXPECT_LE(worst, 1e-5) << mode;
    EXPECT_GT(spread(p), 1e-3) << mode << ": p_yes hardly varies, the comparison would prove little";
  }
}

TEST(Bf16Decoder, WeightsAreOneTimeCastAndMadeOnce) {
  auto m = tiny_model(5);
  const auto before = m->lm->named_parameters(true);
  auto d16 = m->bf16_decoder();
  EXPECT_EQ(d16.ptr().get(), m->bf16_decoder().ptr().get()) << "second call made a new copy";
  const auto cast = d16->named_parameters(true);
  ASSERT_EQ(cast.size(), before.size());
  for (const auto& item : before) {
    const torch::Tensor* c = cast.find(item.key());
    ASSERT_NE(c, nullptr) << item.key();
    EXPECT_EQ(c->scalar_type(), torch::kBFloat16) << item.key();
    EXPECT_FALSE(c->requires_grad()) << item.key();
    EXPECT_TRUE(torch::equal(*c, item.value().to(torch::kBFloat16))) << item.key() << " is not the one-time cast";
    EXPECT_EQ(item.value().scalar_type(), torch::kFloat32) << item.key() << ": the fp32 reference was changed";
  }
}

TEST(Bf16Decoder, RefusesAnUnmergedAdapter) {
  auto m = tiny_model(6);
  LoraConfig cfg;
  cfg.settings = {4, 8, 0};
  attach_lora(m->lm, cfg);
  EXPECT_THROW(cast_decoder(m->lm, torch::kBFloat16), nova::Error);
  merge_lora(m->lm);
  EXPECT_NO_THROW(cast_decoder(m->lm, torch::kBFloat16));
}

TEST(FastPath, Bf16IsCloseToFp32AndFastEqualsPerPairInBf16) {
  auto m = tiny_model(4);
  ScorerOptions opt;
  opt.threads = 2;
  LmPairEngine s(m, kitti_split(), opt);
  auto f = random_frame(14, 4, 6, 1.0);
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  std::vector<float> p32, p16;
  s.score_batch(hs, f.detections, f.pairs, p32);
  s.set_bf16(true);
  s.score_batch(hs, f.detections, f.pairs, p16);
  double worst = 0, any = 0;
  for (size_t i = 0; i < p32.size(); ++i) {
    worst = std::max(worst, double(std::abs(p32[i] - p16[i])));
    any += std::abs(p32[i] - p16[i]);
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(any, 0.0) << "bf16 run gave bit-identical results: bf16 not active?";
  EXPECT_LE(compare(s, f), 0.02) << "fast and per-pair paths disagree in bf16";
}

TEST(FastPath, QwenWidthShapeEqualsPerPair) {
  // Qwen2.5-0.5B widths (d 896, 14/2 heads, head dim 64, MLP 4864, θ 1e6) with 2 layers; the
  // real Qwen2.5 tokenizer and vocabulary when scripts/fetch_npm_fixtures.sh has run.
  auto split = kitti_split();
  auto cfg = arch_config("qwen2.5-0.5b");
  cfg.num_hidden_layers = 2;
  std::shared_ptr<Tokenizer> tok;
  const std::string real = find_qwen25_tokenizer(NOVA_SOURCE_DIR);
  if (!real.empty()) {
    tok = std::make_shared<Tokenizer>(Tokenizer::from_file(real));
  } else {
    tok = compact_prompt_tokenizer(split, 512);
    cfg.vocab_size = 576;
  }
  InitOptions init;
  init.seed = 5;
  init.init_std = 0.05;
  init.norm_jitter = 0.1;
  auto m = make_random_nova_lm(cfg, tok, init);
  if (!real.empty()) EXPECT_EQ(m->box_id, 151665);
  ScorerOptions opt;
  opt.threads = 2;
  LmPairEngine s(m, split, opt);
  std::vector<float> p;
  EXPECT_LE(compare(s, random_frame(15, 3, 4, 0.8), &p), 1e-4);
  EXPECT_GT(spread(p), 1e-4);
}

TEST(FastPath, TrackRelativeGeometryEqualsPerPairAndChangesTheScores) {
  auto m = tiny_model(5);
  ScorerOptions opt;
  opt.threads = 2;
  const auto f = random_frame(15, 6, 7, 0.8);
  std::vector<float> absolute, relative;
  {
    LmPairEngine s(m, kitti_split(), opt);
    EXPECT_LE(compare(s, f, &absolute), 1e-4);
  }
  m->geo->geometry_frame = GeometryFrame::TrackRelative;  // the scorer takes the frame from the model
  LmPairEngine s(m, kitti_split(), opt);
  EXPECT_EQ(s.options().prompt.frame, GeometryFrame::TrackRelative);
  EXPECT_LE(compare(s, f, &relative), 1e-4);
  double diff = 0;
  for (size_t i = 0; i < absolute.size(); ++i) diff = std::max(diff, double(std::abs(absolute[i] - relative[i])));
  EXPECT_GT(diff, 1e-3) << "the geometry frame did not reach the encoder input";
  // The extrapolated frame: the fast path's candidate features are the per-pair prompt's too.
  m->geo->geometry_frame = GeometryFrame::TrackExtrapolated;
  LmPairEngine e(m, kitti_split(), opt);
  std::vector<float> extrapolated;
  EXPECT_LE(compare(e, f, &extrapolated), 1e-4);
  diff = 0;
  for (size_t i = 0; i < relative.size(); ++i) diff = std::max(diff, double(std::abs(relative[i] - extrapolated[i])));
  EXPECT_GT(diff, 1e-3) << "the extrapolated frame scored like the relative one";
}

// Issue 14 finding 7: all-NaN weights gave NaN p(Yes), which compares false against every veto
// threshold and so silently turned the LM off. It is a FatalError naming the model instead.
TEST(FastPath, ANanModelIsAFatalErrorNamingTheModel) {
  auto m = tiny_model(7);
  m->source = "models/broken";
  {
    torch::NoGradGuard ng;
    m->lm->model->norm->weight.fill_(std::numeric_limits<float>::quiet_NaN());
  }
  ScorerOptions opt;
  opt.threads = 1;
  LmPairEngine s(m, kitti_split(), opt);
  auto f = random_frame(15, 2, 3, 1.0);
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  std::vector<float> p;
  try {
    s.score_batch(hs, f.detections, f.pairs, p);
    FAIL() << "NaN scores were accepted";
  } catch (const nova::FatalError& e) {
    EXPECT_EQ(std::string(e.what()), "models/broken: p(Yes) is NaN (the weights hold NaN or Inf?); refusing to score with it");
  }
  EXPECT_THROW(s.score_one(f.tracks[0], f.detections[0]), nova::FatalError);
}

// The model is shared read-only; each scorer's session is its own: a bf16 scorer and a scorer
// with another batch layout on the same NovaLm leave a first scorer's p_yes bit-identical.
TEST(PairScoringSession, ScorersSharingOneModelDoNotDisturbEachOther) {
  auto m = tiny_model(7);
  ScorerOptions opt;
  opt.threads = 2;
  LmPairEngine first(m, kitti_split(), opt);
  auto f = random_frame(17, 6, 7, 0.8);
  std::vector<std::span<const Detection>> hs(f.tracks.begin(), f.tracks.end());
  std::vector<float> before, after, other;
  first.score_batch(hs, f.detections, f.pairs, before);

  ScorerOptions opt16 = opt;
  opt16.bf16 = true;
  opt16.max_candidates_per_row = 1;
  LmPairEngine second(m, kitti_split(), opt16);
  auto g = random_frame(18, 4, 5, 0.9);  // another frame: other histories, other candidate cache
  std::vector<std::span<const Detection>> hg(g.tracks.begin(), g.tracks.end());
  second.score_batch(hg, g.detections, g.pairs, other);

  first.score_batch(hs, f.detections, f.pairs, after);
  ASSERT_EQ(before.size(), after.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i], after[i]) << "pair " << i;
  EXPECT_EQ(first.counters().pairs, static_cast<long long>(2 * f.pairs.size())) << "counters are per scorer";
  EXPECT_EQ(second.counters().pairs, static_cast<long long>(g.pairs.size()));
}

TEST(PairScoringSession, AModelInTrainingModeIsRefused) {
  auto m = tiny_model(8);
  m->lm->train();
  EXPECT_THROW(LmPairEngine(m, kitti_split(), ScorerOptions{}), Error);
}
