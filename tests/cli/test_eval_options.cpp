// The preset's `eval:` section (apps/nova/eval_options.cpp) read by its key table: every key
// round-trips through format_kitti_eval_section, and a bad value or an unknown key is one line
// naming the file and the key.
#include <gtest/gtest.h>

#include <string>

#include "eval_options.hpp"
#include "preset_file.hpp"

using namespace nova;

namespace {

KittiEvalOptions read(const std::string& body) {
  return nova::testing::with_preset("e.yaml", body, [](const DatasetPreset& p) {
    KittiEvalOptions o;
    cli::read_kitti_eval_section(p, o);
    return o;
  });
}

std::string error_of(const std::string& body) {
  return nova::testing::preset_error("e.yaml", body, [](const DatasetPreset& p) {
    KittiEvalOptions o;
    cli::read_kitti_eval_section(p, o);
  });
}

}  // namespace

TEST(EvalSection, AbsentOrEmptyKeepsTheDefaults) {
  const KittiEvalOptions d;
  for (const char* body : {"", "eval:\n", "eval: {}\n"}) {
    const KittiEvalOptions o = read(body);
    EXPECT_EQ(o.iou_threshold, d.iou_threshold) << body;
    EXPECT_EQ(o.min_height, d.min_height) << body;
    EXPECT_EQ(o.max_truncation, d.max_truncation) << body;
    EXPECT_EQ(o.max_occlusion, d.max_occlusion) << body;
  }
}

TEST(EvalSection, EveryKeyRoundTripsThroughItsWrittenForm) {
  const KittiEvalOptions o = read("eval: {iou_threshold: 0.7, min_height_px: 40.5, max_truncation: 1, max_occlusion: 3}\n");
  EXPECT_EQ(o.iou_threshold, 0.7);
  EXPECT_EQ(o.min_height, 40.5);
  EXPECT_EQ(o.max_truncation, 1);
  EXPECT_EQ(o.max_occlusion, 3);
  const std::string written = cli::format_kitti_eval_section(o);
  EXPECT_EQ(written, "eval:\n  iou_threshold: 0.7\n  min_height_px: 40.5\n  max_truncation: 1\n  max_occlusion: 3\n");
  const KittiEvalOptions back = read(written);
  EXPECT_EQ(cli::format_kitti_eval_section(back), written);
  EXPECT_EQ(back.min_height, 40.5);
}

TEST(EvalSection, TheKittiPresetSaysWhatTheDefaultsAre) {
  nova::KittiEvalOptions o;
  cli::read_kitti_eval_section(load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/kitti.yaml"), o);
  EXPECT_EQ(cli::format_kitti_eval_section(o), cli::format_kitti_eval_section(KittiEvalOptions{}));
}

TEST(EvalSection, BadValuesAndUnknownKeysAreOneLineNamingFileAndKey) {
  EXPECT_EQ(error_of("eval: {iou_threshold: high}\n"), "e.yaml: eval.iou_threshold: expected a number, got 'high'");
  EXPECT_EQ(error_of("eval: {min_height_px: .inf}\n"), "e.yaml: eval.min_height_px: must be finite");
  EXPECT_EQ(error_of("eval: {max_truncation: 1.5}\n"), "e.yaml: eval.max_truncation: expected an integer, got '1.5'");
  EXPECT_EQ(error_of("eval: {max_occlusion: 99999999999}\n"), "e.yaml: eval.max_occlusion: must be <= 2147483647");
  EXPECT_EQ(error_of("eval: {iou: 0.5}\n"), "e.yaml: eval.iou: unknown key");
  EXPECT_EQ(error_of("eval: 3\n"), "e.yaml: eval: expected a mapping");
}
