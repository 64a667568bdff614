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

// Found by fuzz_preset: a key that is itself a list (YAML's `? [a, b]`) escaped the readers as
// yaml-cpp's bad-conversion exception and aborted the program.
TEST(Preset, AKeyThatIsNotAPlainNameIsAnErrorNamingItsLine) {
  nova::testing::ScratchDir d("preset");
  const std::string top = d.write("top.yaml", std::string(kMinimal) + "? [tracker, kinematic]\n: 1\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(top); }), top + ":3: a key is not a plain name");
  const std::string nested = d.write("nested.yaml", std::string(kMinimal) + "tracker:\n  ? {max_age: 2}\n  : 1\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(nested); }), nested + ":4: a key in 'tracker' is not a plain name");
}

TEST(Preset, ADirectoryOrAMissingFileIsNamed) {
  nova::testing::ScratchDir d("preset");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(d.path.string()); }),
            d.path.string() + ": is a directory, expected a file (the preset)");
  const std::string missing = (d.path / "nope.yaml").string();
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(missing); }), missing + ": cannot open file (the preset)");
}

TEST(Preset, ExtendsMergesMappingsReplacesValuesAndRemovesNulls) {
  nova::testing::ScratchDir d("preset_extends");
  fs::create_directories(d.path / "sub");
  d.write("parent.yaml", std::string(kMinimal) +
                             "tracker: {max_age: 2, min_hits: 3, classes: {car: {gate: 2}}}\n"
                             "lm: {threads: 1, kinematic_prior: {veto: 0.1}}\n");
  const std::string child = d.write("sub/child.yaml",
                                    "extends: ../parent.yaml\n"
                                    "classes: [car, cyclist]\n"
                                    "tracker: {max_age: 5, classes: {car: {min_hits: 1}}}\n"
                                    "lm: {kinematic_prior: ~}\n");
  const DatasetPreset p = load_preset(child);
  EXPECT_EQ(p.path, child);
  EXPECT_EQ(p.dataset, "kitti");                  // inherited
  EXPECT_TRUE(p.split.is_known("cyclist"));       // a list is replaced, not appended
  EXPECT_FALSE(p.split.is_known("pedestrian"));
  const YAML::Node t = p.section("tracker");
  EXPECT_EQ(t["max_age"].as<int>(), 5);           // the child's value
  EXPECT_EQ(t["min_hits"].as<int>(), 3);          // the parent's, merged key by key
  EXPECT_EQ(t["classes"]["car"]["gate"].as<int>(), 2);
  EXPECT_EQ(t["classes"]["car"]["min_hits"].as<int>(), 1);
  EXPECT_FALSE(p.section("lm")["kinematic_prior"]);  // `~` removes
  EXPECT_EQ(p.section("lm")["threads"].as<int>(), 1);
  EXPECT_FALSE(p.root["extends"]);
  // The parent is read as it is on disk: loading it alone is unaffected by the child.
  EXPECT_EQ(load_preset((d.path / "parent.yaml").string()).section("tracker")["max_age"].as<int>(), 2);
}

TEST(Preset, ExtendsErrorsNameTheChain) {
  nova::testing::ScratchDir d("preset_extends_bad");
  const std::string a = d.write("a.yaml", "extends: b.yaml\n");
  const std::string b = d.write("b.yaml", "extends: a.yaml\n");
  EXPECT_NE(nova::testing::error_of([&] { load_preset(a); }).find("a cycle"), std::string::npos);
  const std::string orphan = d.write("orphan.yaml", "extends: none.yaml\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(orphan); }),
            orphan + ": extends: " + (d.path / "none.yaml").string() + ": cannot open file (the preset)");
  const std::string list = d.write("list.yaml", "extends: [a.yaml]\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(list); }), list + ": extends: expected the path of a preset");
  // A typo in the child is still an unknown key of the merged preset.
  d.write("ok.yaml", kMinimal);
  const std::string typo = d.write("typo.yaml", "extends: ok.yaml\ntrackr: {}\n");
  EXPECT_EQ(nova::testing::error_of([&] { load_preset(typo); }), typo + ": trackr: unknown key");
}

TEST(Preset, TheKittiVariantsExtendTheDefaultPreset) {
  // configs/kitti_nova_release.yaml and kitti_lm_motion_gated.yaml state only what differs.
  const std::string dir = std::string(NOVA_SOURCE_DIR) + "/configs/";
  const DatasetPreset kitti = load_preset(dir + "kitti.yaml");
  const DatasetPreset release = load_preset(dir + "kitti_nova_release.yaml");
  const DatasetPreset gated = load_preset(dir + "kitti_lm_motion_gated.yaml");
  EXPECT_EQ(release.split.classes(), kitti.split.classes());
  EXPECT_EQ(YAML::Dump(release.section("kinematic")), YAML::Dump(kitti.section("kinematic")));
  // Both keep the release's features and their model (models/nova-tiny-kitti): the geometry frame
  // and budget differ from configs/kitti.yaml's recipe, nothing else of train: does.
  YAML::Node gated_train = YAML::Clone(gated.section("train")), kitti_train = YAML::Clone(kitti.section("train"));
  EXPECT_EQ(gated_train["geometry_frame"].as<std::string>(), "absolute");
  EXPECT_EQ(kitti_train["geometry_frame"].as<std::string>(), "track_extrapolated");
  EXPECT_EQ(gated_train["scratch"]["epochs"].as<int>(), 1);
  EXPECT_EQ(kitti_train["scratch"]["epochs"].as<int>(), 4);
  for (YAML::Node* t : {&gated_train, &kitti_train}) {
    (*t).remove("geometry_frame");
    (*t)["scratch"].remove("epochs");
  }
  EXPECT_EQ(YAML::Dump(gated_train), YAML::Dump(kitti_train));
  EXPECT_EQ(YAML::Dump(release.section("train")), YAML::Dump(gated.section("train")));
  EXPECT_TRUE(kitti.section("lm")["kinematic_prior"]);
  EXPECT_FALSE(release.section("lm")["kinematic_prior"]);
  EXPECT_FALSE(gated.section("lm")["kinematic_prior"]);
  EXPECT_EQ(gated.section("lm")["tracker"]["motion"].as<std::string>(), "constant_velocity");
  EXPECT_EQ(release.section("lm")["model"].as<std::string>(), "models/nova-tiny-kitti");
  EXPECT_EQ(gated.section("lm")["model"].as<std::string>(), "models/nova-tiny-kitti");
  EXPECT_EQ(kitti.section("lm")["model"].as<std::string>(), "models/nova-tiny-kitti-extrapolated");
}

TEST(Preset, TheNuScenesVariantsExtendTheDefaultPreset) {
  // configs/nuscenes_nova_release.yaml takes back nova's additions (the release's tracker, the LM
  // alone); nuscenes_bundled_training.yaml only the bundled model's training-time lifecycle.
  const std::string dir = std::string(NOVA_SOURCE_DIR) + "/configs/";
  const DatasetPreset nu = load_preset(dir + "nuscenes.yaml");
  const DatasetPreset release = load_preset(dir + "nuscenes_nova_release.yaml");
  const DatasetPreset training = load_preset(dir + "nuscenes_bundled_training.yaml");
  EXPECT_EQ(release.split.classes(), nu.split.classes());
  EXPECT_TRUE(nu.section("lm")["kinematic_prior"]);
  EXPECT_FALSE(release.section("lm")["kinematic_prior"]);
  EXPECT_EQ(release.section("tracker")["track_class"].as<std::string>(), "last");
  EXPECT_EQ(nu.section("tracker")["track_class"].as<std::string>(), "vote");
  EXPECT_EQ(release.section("tracker")["max_age"].as<int>(), 3);
  EXPECT_EQ(release.section("tracker")["hit_bonus"].as<double>(), 0.0);
  EXPECT_EQ(release.section("train")["ratios"]["on_policy"].as<double>(), 0.0);
  EXPECT_EQ(nu.section("tracker")["max_age"].as<int>(), 12);
  EXPECT_EQ(training.section("tracker")["max_age"].as<int>(), 3);
  EXPECT_EQ(training.section("tracker")["classes"]["motorcycle"]["min_hits"].as<int>(), 2);
  EXPECT_EQ(YAML::Dump(training.section("train")), YAML::Dump(nu.section("train")));
  EXPECT_EQ(YAML::Dump(training.section("kinematic")), YAML::Dump(nu.section("kinematic")));
}

// The preset's own keys come from one table (preset.cpp): read, then the split built from them;
// a wrong type is a one-line error naming the key.
TEST(Preset, TheHeaderKeysAreReadAndBadOnesNamed) {
  nova::testing::ScratchDir d("preset_header");
  const DatasetPreset p = load_preset(d.write(
      "split.yaml", "dataset: kitti\nclasses: [car, pedestrian]\naliases: {van: car}\nbase: [car]\nnovel: [pedestrian]\n"));
  EXPECT_EQ(p.split.canonical("van"), "car");
  EXPECT_EQ(p.split.group("car"), ClassGroup::Base);
  EXPECT_EQ(p.split.group("pedestrian"), ClassGroup::Novel);
  const auto err = [&](const std::string& name, const std::string& body) {
    const std::string path = d.write(name, body);
    const std::string e = nova::testing::error_of([&] { load_preset(path); });
    return e.rfind(path, 0) == 0 ? name + e.substr(path.size()) : e;
  };
  EXPECT_EQ(err("a.yaml", "dataset: kitti\nclasses: car\n"), "a.yaml: classes: expected a list of strings");
  EXPECT_EQ(err("b.yaml", "dataset: kitti\nclasses: [car]\naliases: [van]\n"),
            "b.yaml: aliases: expected a mapping of label: class");
  EXPECT_EQ(err("c.yaml", "dataset: [kitti]\nclasses: [car]\n").rfind("c.yaml: dataset: ", 0), 0u);
  EXPECT_EQ(err("d.yaml", "classes: [car]\n"), "d.yaml: dataset: missing");
  EXPECT_EQ(err("e.yaml", "dataset: kitti\n"), "e.yaml: classes: missing or empty");
}
