// Preset loading (data/preset.hpp): what a hostile or mistaken preset gets told (issue 14).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "error_of.hpp"
#include "nova/data/preset.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {
struct PresetDir {
  fs::path path = fs::temp_directory_path() / ("nova_test_preset_" + std::to_string(::getpid()));
  PresetDir() { fs::create_directories(path); }
  ~PresetDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
};
const char* kMinimal = "dataset: kitti\nclasses: [car, pedestrian]\n";
}  // namespace

TEST(Preset, AMinimalPresetLoads) {
  PresetDir d;
  const DatasetPreset p = load_preset(d.write("ok.yaml", kMinimal));
  EXPECT_EQ(p.dataset, "kitti");
  EXPECT_TRUE(p.split.is_known("car"));
}

// yaml-cpp keeps both entries of a repeated key and answers with the first one.
TEST(Preset, ADuplicateKeyIsAnErrorNamingItsLine) {
  PresetDir d;
  const std::string top = d.write("top.yaml", std::string(kMinimal) + "tracker: {max_age: 2}\ntracker: {max_age: 9}\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(top); }), top + ":4: duplicate key 'tracker'");
  const std::string nested =
      d.write("nested.yaml", std::string(kMinimal) + "tracker:\n  max_age: 2\n  min_hits: 1\n  max_age: 9\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(nested); }), nested + ":6: duplicate key 'tracker.max_age'");
}

TEST(Preset, ADirectoryOrAMissingFileIsNamed) {
  PresetDir d;
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(d.path.string()); }),
            d.path.string() + ": is a directory, expected a file (the preset)");
  const std::string missing = (d.path / "nope.yaml").string();
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(missing); }), missing + ": cannot open file (the preset)");
}
