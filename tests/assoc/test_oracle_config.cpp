// The `oracle:` section (assoc/oracle_config.cpp): dataset defaults, every key read, the dump
// parsing back to the same ties, one-line errors naming file and key, unknown keys.
#include <gtest/gtest.h>

#include <string>

#include "nova/assoc/oracle_config.hpp"
#include "preset_file.hpp"

using namespace nova;

namespace {

GtTie parse(const std::string& body) {
  return nova::testing::with_preset("o.yaml", body, [](const DatasetPreset& p) { return parse_oracle_config(p); });
}

std::string error_of(const std::string& body) {
  return nova::testing::preset_error("o.yaml", body, [](const DatasetPreset& p) { parse_oracle_config(p); });
}

}  // namespace

TEST(OracleConfig, DefaultsIgnoreLabelsAndFollowTheDataset) {
  const GtTie kitti = parse("");
  EXPECT_EQ(kitti.metric, MatchMetric::Iou3d);
  EXPECT_FALSE(kitti.same_class);
  EXPECT_DOUBLE_EQ(kitti.min_iou, 0.25);
  EXPECT_EQ(default_oracle_tie("nuscenes").metric, MatchMetric::CentreDistance);
}

TEST(OracleConfig, EveryKeyIsReadAndTheDumpParsesBack) {
  const GtTie t = parse("oracle: {match: centre_distance, iou: 0.5, distance: 1.5, same_class: true}\n");
  EXPECT_EQ(t.metric, MatchMetric::CentreDistance);
  EXPECT_DOUBLE_EQ(t.min_iou, 0.5);
  EXPECT_DOUBLE_EQ(t.max_distance, 1.5);
  EXPECT_TRUE(t.same_class);
  const std::string dump = format_oracle_config(t);
  EXPECT_EQ(dump, "oracle:\n  match: centre_distance\n  iou: 0.5\n  distance: 1.5\n  same_class: true\n");
  const GtTie back = parse(dump);
  EXPECT_EQ(back.metric, t.metric);
  EXPECT_EQ(back.min_iou, t.min_iou);
  EXPECT_EQ(back.max_distance, t.max_distance);
  EXPECT_EQ(back.same_class, t.same_class);
}

TEST(OracleConfig, BadValuesAndUnknownKeysAreOneLineErrors) {
  EXPECT_EQ(error_of("oracle: {match: hungarian}\n"),
            "o.yaml: oracle.match: expected iou_3d or centre_distance, got 'hungarian'");
  EXPECT_EQ(error_of("oracle: {iou: 0}\n"), "o.yaml: oracle.iou: must be in (0, 1]");
  EXPECT_EQ(error_of("oracle: {iou: 1.5}\n"), "o.yaml: oracle.iou: must be in (0, 1]");
  EXPECT_EQ(error_of("oracle: {distance: -1}\n"), "o.yaml: oracle.distance: must be in (0, 1e+06)");
  EXPECT_EQ(error_of("oracle: {same_class: maybe}\n").rfind("o.yaml: oracle.same_class: ", 0), 0u);
  EXPECT_EQ(error_of("oracle: {min_iou: 0.3}\n"), "o.yaml: oracle.min_iou: unknown key");
  EXPECT_EQ(error_of("oracle: [iou_3d]\n"), "o.yaml: oracle: expected a mapping");
}
