// Preset loading (data/preset.hpp): what a hostile or mistaken preset gets told (issue 14).
#include <gtest/gtest.h>

#include <filesystem>

#include "error_of.hpp"
#include "scratch_dir.hpp"
#include "nova/data/preset.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {
const char* kMinimal = "dataset: kitti\nclasses: [car, pedestrian]\n";
}  // namespace

TEST(Preset, AMinimalPresetLoads) {
  nova::testing::ScratchDir d("preset");
  const DatasetPreset p = load_preset(d.write("ok.yaml", kMinimal));
  EXPECT_EQ(p.dataset, "kitti");
  EXPECT_TRUE(p.split.is_known("car"));
}

// yaml-cpp keeps both entries of a repeated key and answers with the first one.
TEST(Preset, ADuplicateKeyIsAnErrorNamingItsLine) {
  nova::testing::ScratchDir d("preset");
  const std::string top = d.write("top.yaml", std::string(kMinimal) + "tracker: {max_age: 2}\ntracker: {max_age: 9}\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(top); }), top + ":4: duplicate key 'tracker'");
  const std::string nested =
      d.write("nested.yaml", std::string(kMinimal) + "tracker:\n  max_age: 2\n  min_hits: 1\n  max_age: 9\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(nested); }), nested + ":6: duplicate key 'tracker.max_age'");
}

TEST(Preset, ADirectoryOrAMissingFileIsNamed) {
  nova::testing::ScratchDir d("preset");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(d.path.string()); }),
            d.path.string() + ": is a directory, expected a file (the preset)");
  const std::string missing = (d.path / "nope.yaml").string();
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(missing); }), missing + ": cannot open file (the preset)");
}
