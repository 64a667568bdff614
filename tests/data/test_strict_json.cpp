// data/strict_json.hpp: nova's JSON readers refuse duplicate keys (nlohmann keeps the last one).
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "nova/data/strict_json.hpp"

using nova::parse_json_strict;

TEST(StrictJson, ParsesWellFormedJson) {
  const auto j = parse_json_strict(R"({"a": 1, "b": {"a": 2}, "c": [{"a": 3}, {"a": 4}]})", "f.json");
  EXPECT_EQ(j["a"], 1);
  EXPECT_EQ(j["b"]["a"], 2);  // the same key in different objects is fine
  EXPECT_EQ(j["c"][1]["a"], 4);
}

TEST(StrictJson, ADuplicateKeyAtAnyDepthIsAnError) {
  EXPECT_EQ(nova::testing::error_of([] { parse_json_strict(R"({"a": 1, "a": 2})", "f.json"); }),
            "f.json: duplicate key \"a\" in one JSON object");
  EXPECT_EQ(nova::testing::error_of([] { parse_json_strict(R"({"r": [{"t": 1}, {"t": 2, "t": 3}]})", "f.json"); }),
            "f.json: duplicate key \"t\" in one JSON object");
}

TEST(StrictJson, MalformedJsonNamesTheByte) {
  EXPECT_EQ(nova::testing::error_of([] { parse_json_strict(R"({"a": 1,)", "f.json"); }),
            "f.json: malformed JSON at byte 9");
}

// Found by fuzz_nuscenes_submission: a number beyond double escaped as nlohmann's out_of_range.
TEST(StrictJson, ANumberBeyondDoubleIsMalformedJsonNotAnEscapedException) {
  const std::string e = nova::testing::error_of([] { parse_json_strict(R"({"a": 1e999})", "f.json"); });
  EXPECT_EQ(e.rfind("f.json: malformed JSON", 0), 0u) << e;
}
