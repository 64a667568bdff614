// The faithful AB3DMOT preset (configs/kitti_ab3dmot.yaml) against the improved kinematic preset
// (configs/kitti.yaml) on the shared KITTI train split (skipped when the data is absent): both
// above sAMOTA floors (KITTI protocol, 3D IoU 0.25), and the improved one at least as good per
// class. Numbers and the cross-validation behind them: docs/experiments/kinematic_tuning.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/eval/kitti_protocol.hpp"
#include "nova/track/tracker.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(NOVA_SHARED_DATA_DIR) + "/kitti-tracking-train";

// sAMOTA per class of the kinematic scorer with the preset's settings.
std::map<std::string, double> samota_of(const std::string& preset_file) {
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/" + preset_file);
  auto format = make_dataset_format("kitti");
  DatasetReadOptions ro;
  ro.load_labels = false;
  const auto seqs = format->read(kData, preset, ro);
  ScorerSetup setup = make_scorer("kinematic", ScorerContext{preset, {}});
  Tracker tracker(setup.tracker, *setup.scorer);
  std::vector<SequenceResult> results;
  for (const auto& s : seqs) results.push_back(tracker.run(s));
  EXPECT_EQ(tracker.run_stats().scorer_failures, 0);
  const fs::path out = fs::temp_directory_path() / ("nova_test_kitti_presets_" + fs::path(preset_file).stem().string());
  fs::remove_all(out);
  format->write_results(out.string(), kData, results);
  KittiEvalOptions eo;
  eo.per_sequence = false;
  eo.hota = false;
  std::map<std::string, double> samota;
  for (const auto& e : evaluate_kitti(load_kitti_eval_data(kData, out.string()), eo)) samota[e.cls] = e.result.samota;
  fs::remove_all(out);
  return samota;
}

}  // namespace

TEST(KittiPresets, ImprovedKinematicPresetBeatsTheFaithfulAb3dmotOnePerClass) {
  if (!fs::exists(kData + "/seqmap.txt")) GTEST_SKIP() << "no shared KITTI data at " << kData;
  const auto faithful = samota_of("kitti_ab3dmot.yaml");
  const auto improved = samota_of("kitti.yaml");
  // Faithful measured: Car 87.72, Pedestrian 57.16, Cyclist 53.00 sAMOTA; floors ~1.5 below.
  EXPECT_GT(faithful.at("car"), 0.86);
  EXPECT_GT(faithful.at("pedestrian"), 0.555);
  EXPECT_GT(faithful.at("cyclist"), 0.515);
  for (const char* c : {"car", "pedestrian", "cyclist"}) EXPECT_GE(improved.at(c), faithful.at(c)) << c;
  // Improved measured: Car 89.64, Pedestrian 69.20, Cyclist 67.45 (docs/experiments/kinematic_tuning.md).
  EXPECT_GT(improved.at("car"), 0.88);
  EXPECT_GT(improved.at("pedestrian"), 0.67);
  EXPECT_GT(improved.at("cyclist"), 0.65);
}
