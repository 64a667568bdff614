// The nuScenes protocol end to end on a tiny database written to disk (tests/data fixture):
// filters, interpolation, split checks, Base/Novel report, bad submissions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "data/test_nuscenes_fixture.hpp"
#include "nova/core/error.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "nova/data/preset.hpp"
#include "nova/eval/nuscenes_protocol.hpp"
#include "error_of.hpp"

namespace nova {
namespace {

using nova::testing::error_of;
namespace fs = std::filesystem;

class NuScenesProtocol : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nova_nusproto_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    db_ = testing::make_tiny_nuscenes(6);
    write_nuscenes_database(dir_.string(), "v1.0-mini", db_);
    options_.dataroot = dir_.string();
    options_.results_path = (dir_ / "sub.json").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const NuScenesResults& r) { write_nuscenes_tracking(options_.results_path, r); }
  const NuClassResult& cls(const NuScenesEvalResult& r, const std::string& name) {
    for (const auto& c : r.classes)
      if (c.name == name) return c;
    throw Error("no class " + name);
  }
  fs::path dir_;
  NuScenesDatabase db_;
  NuScenesEvalOptions options_;
};

TEST_F(NuScenesProtocol, PerfectSubmissionScoresOneAndFiltersLikeTheDevkit) {
  write(testing::perfect_submission(db_, {"scene-0103", "scene-0916"}));
  const NuScenesEvalResult r = evaluate_nuscenes(options_);
  ASSERT_EQ(r.classes.size(), 7u);
  EXPECT_EQ(r.scene_names, (std::vector<std::string>{"scene-0103", "scene-0916"}));
  EXPECT_EQ(r.num_samples, 12);
  // Per sample 5 tracking-class annotations; the far car (60 m) goes by distance, car B at t=2
  // (no points) by the points filter, the bicycle in the rack by the rack filter.
  EXPECT_EQ(r.gt_counts.total, 60);
  EXPECT_EQ(r.gt_counts.after_distance, 48);
  EXPECT_EQ(r.gt_counts.after_points, 46);
  EXPECT_EQ(r.gt_counts.after_bike_racks, 34);
  EXPECT_EQ(r.pred_counts.after_points, 48);  // predictions are never dropped for points
  EXPECT_EQ(r.pred_counts.after_bike_racks, 36);
  const auto& car = cls(r, "car");
  EXPECT_EQ(car.gt_boxes, 24);  // the dropped car B boxes come back by interpolation
  EXPECT_DOUBLE_EQ(car.amota, 1.0);
  EXPECT_NEAR(car.amotp, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(car.best.mota, 1.0);
  EXPECT_EQ(car.best.ids, 0);
  EXPECT_EQ(car.best.fp, 0);
  EXPECT_EQ(car.best.mt, 4);
  EXPECT_DOUBLE_EQ(car.hota.hota, 1.0);
  EXPECT_DOUBLE_EQ(cls(r, "pedestrian").amota, 1.0);
  EXPECT_EQ(cls(r, "bicycle").gt_boxes, 0);
  EXPECT_TRUE(std::isnan(cls(r, "bicycle").amota));
  EXPECT_TRUE(std::isnan(cls(r, "bus").amota));

  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/nuscenes.yaml");
  const EvalReport rep = nuscenes_report(r, preset.split);
  ASSERT_EQ(rep.classes.size(), 7u);
  EXPECT_EQ(rep.classes[0].name, "bicycle");
  bool saw_base = false;
  for (const auto& a : rep.aggregates)
    if (a.name == "Base") {
      saw_base = true;
      EXPECT_DOUBLE_EQ(a.value("AMOTA"), 1.0);  // car and pedestrian; trailer/bicycle have no GT (NaN, skipped)
      EXPECT_EQ(a.value("IDS"), 0);
      EXPECT_DOUBLE_EQ(a.value("HOTA"), 1.0);
    }
  EXPECT_TRUE(saw_base);
  // Per-scene breakdown: both scenes, car and pedestrian rows each.
  ASSERT_EQ(rep.sequences.size(), 2u);
  EXPECT_EQ(rep.sequences[1].sequence, "scene-0916");
  ASSERT_EQ(rep.sequences[1].rows.size(), 2u);
  EXPECT_EQ(rep.sequences[1].rows[0].name, "car");
  EXPECT_DOUBLE_EQ(rep.sequences[1].rows[0].value("AMOTA"), 1.0);
}

TEST_F(NuScenesProtocol, EmptySubmissionIsReportedCleanly) {
  NuScenesResults r = testing::perfect_submission(db_, {"scene-0103", "scene-0916"});
  for (auto& [tok, boxes] : r.results) boxes.clear();
  write(r);
  const NuScenesEvalResult res = evaluate_nuscenes(options_);
  EXPECT_EQ(cls(res, "car").amota, 0.0);
  EXPECT_EQ(cls(res, "car").amotp, 2.0);
  EXPECT_EQ(cls(res, "car").best.mota, 0.0);
  EXPECT_EQ(cls(res, "car").best.fn, 24);
  EXPECT_EQ(cls(res, "pedestrian").hota.hota, 0.0);
}

TEST_F(NuScenesProtocol, RelabellingOneTrackAddsOneIdSwitch) {
  NuScenesResults r = testing::perfect_submission(db_, {"scene-0103", "scene-0916"});
  for (int t = 3; t < 6; ++t)
    for (auto& b : r.results.at(testing::tok("sample", 0, t)))
      if (b.tracking_id == "inst_0_0_pred") b.tracking_id = "renamed";
  write(r);
  const NuScenesEvalResult res = evaluate_nuscenes(options_);
  EXPECT_EQ(cls(res, "car").best.ids, 1);
  EXPECT_EQ(cls(res, "pedestrian").best.ids, 0);
  EXPECT_LT(cls(res, "car").hota.assa, 1.0);
}

TEST_F(NuScenesProtocol, SubmissionMustHoldExactlyTheSplitSamples) {
  NuScenesResults r = testing::perfect_submission(db_, {"scene-0103", "scene-0916"});
  r.results.erase("sample_1_4");
  write(r);
  std::string e = error_of([&] { evaluate_nuscenes(options_); });
  EXPECT_NE(e.find(options_.results_path + ": results: sample 'sample_1_4' of scene 'scene-0916' is missing"),
            std::string::npos) << e;
  r = testing::perfect_submission(db_, {"scene-0103", "scene-0916", "scene-0061"});
  write(r);
  e = error_of([&] { evaluate_nuscenes(options_); });
  EXPECT_NE(e.find("results.sample_2_0: sample is not in split 'mini_val'"), std::string::npos) << e;
}

TEST_F(NuScenesProtocol, SplitsAndVersions) {
  write(testing::perfect_submission(db_, {"scene-0061"}));
  options_.eval_set = "mini_train";  // the fixture holds only one of the 8 mini_train scenes
  EXPECT_NE(error_of([&] { evaluate_nuscenes(options_); }).find("no scene named 'scene-0553'"), std::string::npos);
  options_.eval_set = "custom";
  options_.scenes = {"scene-0061"};
  EXPECT_DOUBLE_EQ(cls(evaluate_nuscenes(options_), "car").amota, 1.0);
  options_.scenes.clear();
  options_.eval_set = "all";  // every scene of the database: the submission lacks two of them
  EXPECT_NE(error_of([&] { evaluate_nuscenes(options_); }).find("of scene 'scene-0103' is missing"), std::string::npos);
  options_.eval_set = "val";
  EXPECT_NE(error_of([&] { evaluate_nuscenes(options_); }).find("not compatible with version 'v1.0-mini'"),
            std::string::npos);
}

}  // namespace
}  // namespace nova

namespace nova {
namespace {

// The evaluation reads a scene's annotations back from byte-span runs of consecutive records of
// one sample: a table whose records are not grouped by sample (each its own run, read one by one)
// and one whose samples are interleaved give the same numbers as the table in sample order.
TEST_F(NuScenesProtocol, AnnotationOrderInTheTableChangesNothing) {
  auto noisy = testing::perfect_submission(db_, {"scene-0103", "scene-0916"});
  for (auto& [token, boxes] : noisy.results)
    for (size_t k = 0; k < boxes.size(); ++k) boxes[k].translation[0] += 0.3 * static_cast<double>(k % 3);
  write(noisy);
  const NuScenesEvalResult ordered = evaluate_nuscenes(options_);
  for (int variant = 0; variant < 2; ++variant) {
    NuScenesDatabase db = db_;
    auto& anns = db.sample_annotation;
    if (variant == 0) std::reverse(anns.begin(), anns.end());  // every sample's run broken up
    else std::stable_partition(anns.begin(), anns.end(), [&](const NuScenesSampleAnnotation& a) {
      return std::hash<std::string>{}(a.token) % 2 == 0;  // two runs per sample, interleaved
    });
    write_nuscenes_database(dir_.string(), "v1.0-mini", db);
    const NuScenesEvalResult r = evaluate_nuscenes(options_);
    EXPECT_EQ(r.gt_counts.after_bike_racks, ordered.gt_counts.after_bike_racks) << variant;
    for (size_t c = 0; c < r.classes.size(); ++c) {
      const auto& a = r.classes[c];
      const auto& b = ordered.classes[c];
      EXPECT_EQ(a.gt_boxes, b.gt_boxes) << a.name;
      if (a.gt_boxes == 0) continue;
      EXPECT_EQ(a.amota, b.amota) << a.name << " variant " << variant;
      EXPECT_EQ(a.best.motp, b.best.motp) << a.name;
      EXPECT_EQ(a.best.ids, b.best.ids) << a.name;
      EXPECT_EQ(a.hota.hota, b.hota.hota) << a.name;
    }
  }
}

}  // namespace
}  // namespace nova
