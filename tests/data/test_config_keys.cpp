// The key makers of data/config_keys.hpp: what each reads, writes and reports, with the one error
// wording "path: where.key: message"; a mapping read by a table of its own (block_key).
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "error_of.hpp"
#include "nova/data/config_keys.hpp"

using namespace nova;

namespace {

struct Inner {
  std::array<double, 3> size{1, 2, 3};
  std::vector<double> curve{0.5};
  int lanes = 2;
};

struct Outer {
  double scale = 50;
  double dropout = 0;
  uint64_t seed = 1;
  long samples = 7;
  int any = 0;
  std::string name = "sim";
  std::vector<std::string> sequences;
  Inner inner;
};

const ConfigKeys<Inner>& inner_keys() {
  static const ConfigKeys<Inner> keys = {
      number_list_key<Inner>("size", [](Inner& i) -> auto& { return i.size; }, NumberRange{.min = 0.05}, "[l, w, h]"),
      number_list_key<Inner>("curve", [](Inner& i) -> auto& { return i.curve; }, NumberRange{.min = 0, .max = 1}, "p"),
      int_key<Inner>("lanes", [](Inner& i) -> int& { return i.lanes; }, 1, 6, "lanes each way"),
  };
  return keys;
}

const ConfigKeys<Outer>& outer_keys() {
  static const ConfigKeys<Outer> keys = {
      number_key<Outer>("scale", [](Outer& o) -> double& { return o.scale; }, NumberRange{.min = 0, .open_min = true}, "[m]"),
      number_key<Outer>("dropout", [](Outer& o) -> double& { return o.dropout; },
                        NumberRange{.min = 0, .max = 1, .open_max = true}, "p"),
      uint64_key<Outer>("seed", [](Outer& o) -> uint64_t& { return o.seed; }, "seed"),
      int_key<Outer>("samples", [](Outer& o) -> long& { return o.samples; }, 0, "count"),
      int_key<Outer>("any", [](Outer& o) -> int& { return o.any; }, std::numeric_limits<int>::min(),
                     std::numeric_limits<int>::max(), "any int"),
      string_key<Outer>("name", [](Outer& o) -> std::string& { return o.name; }, "string", "", "a name"),
      string_list_key<Outer>("sequences", [](Outer& o) -> std::vector<std::string>& { return o.sequences; }, "names"),
      block_key<Outer>("inner", [](Outer& o) -> Inner& { return o.inner; }, inner_keys(), "the inner block"),
  };
  return keys;
}

Outer read(const std::string& yaml) {
  Outer o;
  outer_keys().apply_block(YAML::Load(yaml), "p.yaml", "s", o);
  return o;
}

std::string error_of(const std::string& yaml) {
  return nova::testing::error_of([&] { read(yaml); });
}

}  // namespace

TEST(ConfigKeys, NumberRangesWordTheirBounds) {
  EXPECT_EQ((NumberRange{.min = 0, .max = 1}).text(), "in [0, 1]");
  EXPECT_EQ((NumberRange{.min = 0, .max = 1, .open_max = true}).text(), "in [0, 1)");
  EXPECT_EQ((NumberRange{.min = 0, .open_min = true}).text(), "> 0");
  EXPECT_EQ((NumberRange{.min = 0}).text(), ">= 0");
  EXPECT_EQ((NumberRange{.max = 5}).text(), "<= 5");
  EXPECT_EQ(NumberRange{}.text(), "");
  EXPECT_FALSE((NumberRange{.min = 0, .open_min = true}).contains(0));
  EXPECT_TRUE((NumberRange{.min = 0, .max = 1, .open_max = true}).contains(0));
  EXPECT_FALSE((NumberRange{.min = 0, .max = 1, .open_max = true}).contains(1));
}

TEST(ConfigKeys, EveryKeyRoundTripsThroughItsWrittenForm) {
  const Outer a = read(
      "{scale: 2.5, dropout: 0.25, seed: 18446744073709551615, samples: 9, any: -4, name: x, sequences: ['0001', b],"
      " inner: {size: [4, 5, 6], curve: [0, 0.5, 1], lanes: 3}}");
  EXPECT_EQ(a.seed, 18446744073709551615ull);
  EXPECT_EQ(a.inner.curve, (std::vector<double>{0, 0.5, 1}));
  const std::string written = outer_keys().write(a, "");
  EXPECT_EQ(written,
            "scale: 2.5\ndropout: 0.25\nseed: 18446744073709551615\nsamples: 9\nany: -4\nname: x\nsequences: [0001, b]\n"
            "inner: {size: [4, 5, 6], curve: [0, 0.5, 1], lanes: 3}\n");
  const Outer b = read(written);
  EXPECT_EQ(outer_keys().write(b, ""), written);
  EXPECT_EQ(b.sequences, (std::vector<std::string>{"0001", "b"}));
  EXPECT_EQ(b.inner.size, a.inner.size);
  EXPECT_EQ(b.inner.lanes, 3);
  // An empty string with no word for it is left out of the dump.
  Outer c;
  c.name.clear();
  EXPECT_EQ(outer_keys().write(c, "").find("name:"), std::string::npos);
}

TEST(ConfigKeys, ValuesAreOneLineErrorsNamingFileAndKey) {
  EXPECT_EQ(error_of("{scale: 0}"), "p.yaml: s.scale: must be > 0");
  EXPECT_EQ(error_of("{dropout: 1}"), "p.yaml: s.dropout: must be in [0, 1)");
  EXPECT_EQ(error_of("{seed: -1}"), "p.yaml: s.seed: expected an integer >= 0, got '-1'");
  EXPECT_EQ(error_of("{samples: -1}"), "p.yaml: s.samples: must be >= 0");
  EXPECT_EQ(error_of("{samples: 99999999999}"), "p.yaml: s.samples: must be <= 2147483647");
  EXPECT_EQ(error_of("{any: 99999999999}"), "p.yaml: s.any: must be <= 2147483647");
  EXPECT_EQ(error_of("{name: [x]}"), "p.yaml: s.name: expected a string");
  EXPECT_EQ(error_of("{sequences: x}"), "p.yaml: s.sequences: expected a list of strings");
  EXPECT_EQ(error_of("{sequences: [a, [b]]}"), "p.yaml: s.sequences[1]: expected a string");
  EXPECT_EQ(error_of("{inner: {lanes: 7}}"), "p.yaml: s.inner.lanes: must be in [1, 6]");
  EXPECT_EQ(error_of("{inner: {size: [1, 2]}}"), "p.yaml: s.inner.size: expected 3 values, got 2");
  EXPECT_EQ(error_of("{inner: {size: 3}}"), "p.yaml: s.inner.size: expected a list of 3 numbers");
  EXPECT_EQ(error_of("{inner: {size: [1, 2, 0.01]}}"), "p.yaml: s.inner.size[2]: must be >= 0.05");
  EXPECT_EQ(error_of("{inner: {curve: [0, .nan]}}"), "p.yaml: s.inner.curve[1]: must be finite");
  EXPECT_EQ(error_of("{inner: {curve: 1}}"), "p.yaml: s.inner.curve: expected a list of numbers");
  EXPECT_EQ(error_of("{inner: 3}"), "p.yaml: s.inner: expected a mapping");
}

TEST(ConfigKeys, UnknownKeysAreErrorsAtEveryLevel) {
  EXPECT_EQ(error_of("{scal: 1}"), "p.yaml: s.scal: unknown key");
  EXPECT_EQ(error_of("{inner: {lane: 1}}"), "p.yaml: s.inner.lane: unknown key");
}

TEST(ConfigKeys, ReferenceRowsShowTheGivenDefaultsAndABlocksKeys) {
  Outer defaults;
  defaults.inner.lanes = 4;
  EXPECT_EQ(outer_keys().reference_rows("", defaults),
            "| `scale` | number > 0 | `50` | [m] |\n"
            "| `dropout` | number in [0, 1) | `0` | p |\n"
            "| `seed` | integer >= 0 | `1` | seed |\n"
            "| `samples` | integer >= 0 | `7` | count |\n"
            "| `any` | integer | `0` | any int |\n"
            "| `name` | string | `sim` | a name |\n"
            "| `sequences` | list of strings | `[]` | names |\n"
            "| `inner` | mapping | (keys below) | the inner block |\n"
            "| `inner.size` | 3 numbers >= 0.05 | `[1, 2, 3]` | [l, w, h] |\n"
            "| `inner.curve` | list of numbers in [0, 1] | `[0.5]` | p |\n"
            "| `inner.lanes` | integer in [1, 6] | `4` | lanes each way |\n");
}

TEST(ConfigKeys, TypedValuesFollowTheFieldTypes) {
  const ConfigFields f = outer_keys().values(read("{seed: 5, samples: 3, sequences: [a]}"));
  ASSERT_EQ(f.size(), 8u);
  EXPECT_EQ(f[0].first, "scale");
  EXPECT_EQ(std::get<double>(f[0].second.v), 50);
  EXPECT_EQ(std::get<unsigned long long>(f[2].second.v), 5u);
  EXPECT_EQ(std::get<long long>(f[3].second.v), 3);
  EXPECT_EQ(std::get<std::string>(f[5].second.v), "sim");
  EXPECT_EQ(std::get<std::vector<std::string>>(f[6].second.v), std::vector<std::string>{"a"});
  const ConfigFields& inner = std::get<ConfigFields>(f[7].second.v);
  ASSERT_EQ(inner.size(), 3u);
  EXPECT_EQ(std::get<std::vector<double>>(inner[0].second.v), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(std::get<long long>(inner[2].second.v), 2);
}
