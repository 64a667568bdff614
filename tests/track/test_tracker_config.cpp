// `tracker:` preset section: parsing, per-class override layering, errors on bad keys and values.
#include <gtest/gtest.h>

#include "nova/core/error.hpp"
#include "nova/track/tracker_config.hpp"

using nova::TrackerConfig;

namespace {
TrackerConfig parse(const std::string& yaml) { return nova::parse_tracker_config(YAML::Load(yaml), "t.yaml"); }

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const nova::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TrackerConfig, DefaultsWhenAbsent) {
  const TrackerConfig c = nova::parse_tracker_config(YAML::Node(), "t.yaml");
  EXPECT_EQ(c.history_length, 3);
  EXPECT_EQ(c.defaults.min_hits, 1);
  EXPECT_EQ(c.defaults.max_age, 3);
  EXPECT_FALSE(c.defaults.gate.has_value());
  EXPECT_EQ(c.rule, nova::FeasibilityRule::YesThresholdBefore);
}

TEST(TrackerConfig, ParsesKittiReleaseSettings) {
  const TrackerConfig c = parse(R"(
history: 3
yes_threshold: 0.42
distance_weight: 0.1
detection_threshold: 0.1
birth_threshold: 0.1
gate: none
min_hits: 1
max_age: 3
emit_lost: true
lost_score: 0
classes:
  pedestrian: {detection_threshold: 0.06}
  car: {gate: 4, assignment: greedy}
)");
  EXPECT_DOUBLE_EQ(c.for_class("car").yes_threshold, 0.42);
  EXPECT_DOUBLE_EQ(c.for_class("pedestrian").detection_threshold, 0.06);
  EXPECT_DOUBLE_EQ(c.for_class("cyclist").detection_threshold, 0.1);  // defaults
  EXPECT_DOUBLE_EQ(*c.for_class("car").gate, 4.0);
  EXPECT_EQ(c.for_class("car").assignment, nova::AssignmentMethod::Greedy);
  EXPECT_EQ(c.for_class("pedestrian").assignment, nova::AssignmentMethod::Hungarian);
  EXPECT_TRUE(c.for_class("car").emit_lost);
  ASSERT_TRUE(c.for_class("pedestrian").lost_score.has_value());
  EXPECT_DOUBLE_EQ(*c.for_class("pedestrian").lost_score, 0.0);
  EXPECT_DOUBLE_EQ(c.distance_weight, 0.1);
}

TEST(TrackerConfig, LaterLayerTopLevelKeysOverrideEarlierClassKeys) {
  TrackerConfig c = parse("detection_threshold: 0.1\nclasses: {pedestrian: {detection_threshold: 0.06, min_hits: 2}}");
  nova::apply_tracker_config(YAML::Load("detection_threshold: none\nlost_score: kept\nclasses: {car: {min_hits: 3}}"),
                             "t.yaml", "kinematic.tracker", c);
  EXPECT_LT(c.for_class("pedestrian").detection_threshold, -1e100);  // none
  EXPECT_EQ(c.for_class("pedestrian").min_hits, 2);                  // untouched key kept
  EXPECT_EQ(c.for_class("car").min_hits, 3);
  EXPECT_FALSE(c.for_class("pedestrian").lost_score.has_value());
}

TEST(TrackerConfig, BadKeysAndValuesAreErrorsNamingTheKey) {
  EXPECT_EQ(error_of("max_agee: 3"), "t.yaml: tracker.max_agee: unknown key");
  EXPECT_EQ(error_of("classes: {car: {min_hit: 3}}"), "t.yaml: tracker.classes.car.min_hit: unknown key");
  EXPECT_NE(error_of("min_hits: 0").find("tracker.min_hits: must be >= 1"), std::string::npos);
  EXPECT_NE(error_of("max_age: -1").find("tracker.max_age"), std::string::npos);
  EXPECT_NE(error_of("gate: -2").find("tracker.gate"), std::string::npos);
  EXPECT_NE(error_of("yes_threshold: 1.5").find("tracker.yes_threshold"), std::string::npos);
  EXPECT_NE(error_of("yes_threshold: abc").find("expected a number"), std::string::npos);
  EXPECT_NE(error_of("assignment: auction").find("expected hungarian or greedy"), std::string::npos);
  EXPECT_NE(error_of("rule: maybe").find("tracker.rule"), std::string::npos);
  EXPECT_NE(error_of("emit_lost: perhaps").find("tracker.emit_lost"), std::string::npos);
  EXPECT_NE(error_of("classes: [car]").find("tracker.classes"), std::string::npos);
  EXPECT_NE(error_of("detection_threshold: .nan").find("must be finite"), std::string::npos);
}

TEST(TrackerConfig, FormatNamesEverySetting) {
  const std::string s = nova::format_tracker_config(parse("max_age: 7\nclasses: {car: {gate: 4}}"));
  EXPECT_NE(s.find("max_age: 7"), std::string::npos);
  EXPECT_NE(s.find("car:"), std::string::npos);
  EXPECT_NE(s.find("gate: 4"), std::string::npos);
  EXPECT_NE(s.find("rule: yes_threshold"), std::string::npos);
}

TEST(TrackerConfig, ReportedScoreAndConfirmationKeys) {
  const TrackerConfig c = parse("score: mean\nhit_bonus: 0.25\nhit_cap: 4\nclasses: {car: {confirm_score: 5, score: detection}}");
  EXPECT_EQ(c.for_class("pedestrian").score, nova::ReportedScore::Mean);
  EXPECT_EQ(c.for_class("car").score, nova::ReportedScore::Detection);
  EXPECT_DOUBLE_EQ(c.for_class("car").hit_bonus, 0.25);
  EXPECT_EQ(c.for_class("car").hit_cap, 4);
  ASSERT_TRUE(c.for_class("car").confirm_score.has_value());
  EXPECT_DOUBLE_EQ(*c.for_class("car").confirm_score, 5.0);
  EXPECT_FALSE(c.for_class("pedestrian").confirm_score.has_value());
  EXPECT_NE(error_of("score: median").find("tracker.score: expected detection or mean"), std::string::npos);
  EXPECT_NE(error_of("hit_bonus: -1").find("tracker.hit_bonus: must be >= 0"), std::string::npos);
  EXPECT_NE(error_of("hit_cap: 0").find("tracker.hit_cap: must be >= 1"), std::string::npos);
  EXPECT_EQ(c.for_class("car").hit_credit, nova::HitCredit::One);
  EXPECT_EQ(parse("hit_credit: p_yes").for_class("car").hit_credit, nova::HitCredit::PYes);
  EXPECT_NE(error_of("hit_credit: half").find("tracker.hit_credit: expected one or p_yes, got 'half'"), std::string::npos);
  EXPECT_NE(error_of("confirm_score: x").find("tracker.confirm_score"), std::string::npos);
  const std::string s = nova::format_tracker_config(c);
  EXPECT_NE(s.find("score: mean"), std::string::npos);
  EXPECT_NE(s.find("confirm_score: 5"), std::string::npos);
}

TEST(TrackerConfig, ReportStateNeedsTheMotionModel) {
  EXPECT_FALSE(parse("motion: constant_velocity").motion.report == nova::ReportedBox::State);
  EXPECT_TRUE(parse("motion: constant_velocity\nreport: state").motion.report == nova::ReportedBox::State);
  EXPECT_NE(error_of("report: state").find("tracker.report: state needs motion: constant_velocity"), std::string::npos);
  EXPECT_NE(error_of("motion: constant_velocity\nreport: posterior").find("expected detection or state"),
            std::string::npos);
}
