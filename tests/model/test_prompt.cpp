// The NOVA prompt serializer against docs/design.md §1.2's template, hybrid prompting, `(none)`, the
// last-L rule, the geometry features of §1.3 and the text-geometry ablation.
#include <gtest/gtest.h>

#include <cmath>

#include "detection_fixture.hpp"
#include "nova/core/error.hpp"

#include "nova/model/prompt.hpp"
#include "kitti_split_fixture.hpp"

using namespace nova;
using namespace nova::model;

namespace {

using nova::testing::kitti_split;

// The prompt tests' box (its numbers are in the expected texts): at (1, -2, 0.5), 4 × 2 × 1.5 m,
// yaw 0.25, score 0.9.
const nova::testing::DetectionMaker kBox =
    nova::testing::det().at(1, -2, 0.5).size(4, 2, 1.5).yaw(0.25).score(0.9);

}  // namespace

TEST(Prompt, MatchesTheDesignTemplate) {
  std::vector<Detection> hist = {kBox.frame(3), kBox.frame(4), kBox.frame(5)};
  const std::string p = serialize_prompt(hist, kBox.frame(6).label("pedestrian"), kitti_split(), {});
  EXPECT_EQ(p,
            "Task: 3D Association.\n"
            "History:\n"
            "<box> Role:history_0 Class:car Frame:3\n"
            "<box> Role:history_1 Class:car Frame:4\n"
            "<box> Role:history_2 Class:car Frame:5\n"
            "Candidate:\n"
            "<box> Role:candidate Class:Unknown Frame:6\n"
            "Question: Is this the same object?\n"
            "Answer:");
}

TEST(Prompt, EmptyHistoryIsNone) {
  const std::string p = serialize_prompt({}, kBox.frame(0).label("cyclist"), kitti_split(), {});
  EXPECT_EQ(p,
            "Task: 3D Association.\nHistory:\n(none)\nCandidate:\n"
            "<box> Role:candidate Class:cyclist Frame:0\nQuestion: Is this the same object?\nAnswer:");
  EXPECT_EQ(prompt_box_features({}, kBox.frame(0).label("cyclist"), {}).size(), 1u);
}

TEST(Prompt, ShowsOnlyTheLastLOldestFirst) {
  std::vector<Detection> hist = {kBox.frame(1), kBox.frame(2).label("van"), kBox.frame(3),
                                 kBox.frame(4).label("Person_sitting")};
  PromptOptions opt;
  opt.history_length = 2;
  const std::string s = history_section(hist, kitti_split(), opt);
  EXPECT_EQ(s, "<box> Role:history_0 Class:car Frame:3\n<box> Role:history_1 Class:Unknown Frame:4\nCandidate:\n");
  EXPECT_EQ(prompt_box_features(hist, kBox.frame(5), opt).size(), 3u);
  // Fewer than L: all of them.
  opt.history_length = 3;
  EXPECT_EQ(shown_history(std::span<const Detection>(hist).first(2), opt).size(), 2u);
}

TEST(Prompt, HybridPromptingHidesNovelAndUnlistedLabels) {
  auto split = kitti_split();
  PromptOptions opt;
  EXPECT_NE(candidate_section(kBox.frame(1).label("stroller"), split, opt).find("Class:Unknown"), std::string::npos);
  EXPECT_NE(candidate_section(kBox.frame(1).label("Van"), split, opt).find("Class:car"), std::string::npos);  // alias
  EXPECT_NE(candidate_section(kBox.frame(1).label("pedestrian"), split, opt).find("Class:Unknown"), std::string::npos);
  opt.hybrid = false;
  EXPECT_NE(candidate_section(kBox.frame(1).label("pedestrian"), split, opt).find("Class:pedestrian"),
            std::string::npos);
}

TEST(Prompt, GeometryFeaturesInDesignOrder) {
  Detection d = kBox.frame(0).at(12.0, -2).score(0.75);
  auto f = box_features(d);
  const float expected[9] = {1.2f, -0.2f, 0.05f, 4.0f, 2.0f, 1.5f, 12.0f, 0.25f, 0.75f};
  for (int i = 0; i < 9; ++i) EXPECT_FLOAT_EQ(f[i], expected[i]) << i;
}

TEST(Prompt, TrackRelativeFeaturesAreOffsetsFromTheNewestShownBox) {
  PromptOptions opt;
  opt.frame = GeometryFrame::TrackRelative;
  std::vector<Detection> hist = {kBox.frame(1).at(5.0, -2), kBox.frame(2).at(7.0, -2), kBox.frame(3).at(9.0, -2),
                                 kBox.frame(4).at(11.0, -2)};
  hist[3].box.yaw = 3.0;
  Detection cand = kBox.frame(5).at(12.5, -2).score(0.6);
  cand.box.y = -1.0;
  cand.box.yaw = -3.0;  // 0.28 rad from the anchor's 3.0 across the ±π seam
  const auto f = prompt_box_features(hist, cand, opt);
  ASSERT_EQ(f.size(), 4u);  // L = 3 shown history boxes + the candidate
  // Oldest shown (x 7) relative to the anchor (x 11, the newest): -4 m; the anchor itself: 0.
  EXPECT_FLOAT_EQ(f[0][0], -4.0f);
  EXPECT_FLOAT_EQ(f[0][7], float(0.25 - 3.0));
  for (int i : {0, 1, 2, 7}) EXPECT_FLOAT_EQ(f[2][i], 0.0f) << i;
  const float expected[9] = {1.5f, 1.0f, 0.0f, 4.0f, 2.0f, 1.5f, 12.0f, float(2 * M_PI - 6.0), 0.6f};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(f[3][i], expected[i], 1e-5) << i;
  // Absolute (the release) is unchanged by the anchor argument.
  const auto a = box_features(cand, GeometryFrame::Absolute, &hist[3]);
  EXPECT_FLOAT_EQ(a[0], 1.25f);
  EXPECT_EQ(parse_geometry_frame("track_relative", "x"), GeometryFrame::TrackRelative);
  EXPECT_THROW(parse_geometry_frame("relative", "x"), Error);
}

TEST(Prompt, TrackExtrapolatedPutsTheCandidateRelativeToTheConstantVelocityGuess) {
  PromptOptions opt;
  opt.frame = GeometryFrame::TrackExtrapolated;
  // Shown: x 7 (frame 2), 9 (frame 3), then a miss, 13 (frame 5): 2 m per frame between the two newest.
  std::vector<Detection> hist = {kBox.frame(1).at(5.0, -2), kBox.frame(2).at(7.0, -2), kBox.frame(3).at(9.0, -2),
                                 kBox.frame(5).at(13.0, -2)};
  Detection on_track = kBox.frame(7).at(17.0, -2);  // two frames on at 2 m/frame: where the track goes
  const auto f = prompt_box_features(hist, on_track, opt);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_FLOAT_EQ(f[0][0], -6.0f);  // history boxes as track_relative: offsets from the newest (x 13)
  EXPECT_FLOAT_EQ(f[2][0], 0.0f);
  for (int i : {0, 1, 2}) EXPECT_NEAR(f[3][i], 0.0f, 1e-6) << i;  // on the guess: no offset
  // A candidate 1.5 m ahead of the guess and 1 m aside.
  Detection off = kBox.frame(7).at(18.5, -2);
  off.box.y = -1.0;
  const auto g = candidate_box_features(hist, off, opt);
  EXPECT_NEAR(g[0], 1.5f, 1e-5);
  EXPECT_NEAR(g[1], 1.0f, 1e-5);
  EXPECT_FLOAT_EQ(g[3], 4.0f);  // sizes stay absolute, as in track_relative
  // One shown box: no velocity, the same as track_relative.
  PromptOptions rel = opt;
  rel.frame = GeometryFrame::TrackRelative;
  const std::vector<Detection> one = {hist[3]};
  const auto a = candidate_box_features(one, off, opt);
  const auto b = candidate_box_features(one, off, rel);
  for (int i = 0; i < kBoxFeatures; ++i) EXPECT_FLOAT_EQ(a[i], b[i]) << i;
  EXPECT_EQ(parse_geometry_frame("track_extrapolated", "x"), GeometryFrame::TrackExtrapolated);
  EXPECT_STREQ(to_string(GeometryFrame::TrackExtrapolated), "track_extrapolated");
}

TEST(Prompt, TextGeometryWritesNumbersInsteadOfBoxTokens) {
  PromptOptions opt;
  opt.geometry = GeometryMode::Text;
  std::vector<Detection> hist = {kBox.frame(3)};
  const std::string p = serialize_prompt(hist, kBox.frame(4).at(-3.456, -2), kitti_split(), opt);
  EXPECT_EQ(p.find("<box>"), std::string::npos);
  EXPECT_NE(p.find("Box:[1.00,-2.00,0.50,4.00,2.00,1.50,0.25,0.90] Role:history_0 Class:car Frame:3\n"),
            std::string::npos);
  EXPECT_NE(p.find("Box:[-3.46,-2.00,0.50,4.00,2.00,1.50,0.25,0.90] Role:candidate"), std::string::npos);
  EXPECT_TRUE(prompt_box_features(hist, kBox.frame(4), opt).empty());
}

TEST(Prompt, PiecesConcatenateToThePrompt) {
  std::vector<Detection> hist = {kBox.frame(7).label("cyclist"), kBox.frame(8).label("cyclist")};
  auto split = kitti_split();
  EXPECT_EQ(serialize_prompt(hist, kBox.frame(9), split, {}),
            prompt_header() + history_section(hist, split, {}) + candidate_section(kBox.frame(9), split, {}));
}
