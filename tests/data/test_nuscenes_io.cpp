// nuScenes readers and writers: database tables, detection results, tracking submissions, box
// conventions and the "nuscenes" DatasetFormat — round trips and one-line errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "data/test_nuscenes_fixture.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/nuscenes_box.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_format.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "error_of.hpp"

namespace nova {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("nova_nus_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

using nova::testing::error_of;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(NuScenesBox, YawQuaternionRoundTrip) {
  for (double yaw = -3.1; yaw <= 3.14; yaw += 0.37) EXPECT_NEAR(quaternion_yaw(yaw_quaternion(yaw)), yaw, 1e-12);
  // Hand-worked: a quarter turn about +z is (cos 45°, 0, 0, sin 45°).
  const NuQuat q = yaw_quaternion(std::numbers::pi / 2);
  EXPECT_NEAR(q[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
  // Scale does not change the yaw.
  EXPECT_NEAR(quaternion_yaw({2 * q[0], 0, 0, 2 * q[3]}), std::numbers::pi / 2, 1e-12);
}

TEST(NuScenesBox, SizeOrderIsWidthLengthHeight) {
  const Box3D b = nuscenes_to_box3d({1, 2, 3}, {1.9, 4.5, 1.6}, yaw_quaternion(0.25));
  EXPECT_EQ(b.w, 1.9);
  EXPECT_EQ(b.l, 4.5);
  EXPECT_EQ(b.h, 1.6);
  EXPECT_EQ(b.x, 1);
  EXPECT_NEAR(b.yaw, 0.25, 1e-15);
  const NuScenesPose p = box3d_to_nuscenes(b);
  EXPECT_EQ(p.size, (NuVec3{1.9, 4.5, 1.6}));
  EXPECT_EQ(p.translation, (NuVec3{1, 2, 3}));
  EXPECT_NEAR(quaternion_yaw(p.rotation), 0.25, 1e-15);
}

TEST(NuScenesBox, PointInRotatedBox) {
  // A 6 m long (x), 2 m wide box turned by 90°: its length now runs along y.
  const NuQuat q = yaw_quaternion(std::numbers::pi / 2);
  EXPECT_TRUE(point_in_nuscenes_box({0.5, 2.9, 0}, {0, 0, 0}, {2, 6, 1}, q));
  EXPECT_FALSE(point_in_nuscenes_box({2.9, 0.5, 0}, {0, 0, 0}, {2, 6, 1}, q));
  EXPECT_FALSE(point_in_nuscenes_box({0, 0, 0.6}, {0, 0, 0}, {2, 6, 1}, q));
}

TEST(NuScenesDb, WriteReadRoundTripIsExact) {
  const fs::path dir = temp_dir("db");
  const NuScenesDatabase db = testing::make_tiny_nuscenes();
  write_nuscenes_database(dir.string(), "v1.0-mini", db);
  for (const char* t : {"scene", "sample", "sample_annotation", "instance", "category", "sample_data", "ego_pose",
                        "calibrated_sensor", "sensor", "attribute", "visibility", "log", "map"})
    EXPECT_TRUE(fs::exists(dir / "v1.0-mini" / (std::string(t) + ".json"))) << t;
  const NuScenesDatabase back = read_nuscenes_database(dir.string(), "v1.0-mini");
  ASSERT_EQ(back.sample_annotation.size(), db.sample_annotation.size());
  for (size_t i = 0; i < db.sample_annotation.size(); ++i) {
    EXPECT_EQ(back.sample_annotation[i].translation, db.sample_annotation[i].translation);
    EXPECT_EQ(back.sample_annotation[i].rotation, db.sample_annotation[i].rotation);
    EXPECT_EQ(back.sample_annotation[i].num_lidar_pts, db.sample_annotation[i].num_lidar_pts);
    EXPECT_EQ(back.sample_annotation[i].attribute_tokens, db.sample_annotation[i].attribute_tokens);
  }
  EXPECT_EQ(back.sample[3].timestamp, db.sample[3].timestamp);
  EXPECT_EQ(back.calibrated_sensor[1].camera_intrinsic, db.calibrated_sensor[1].camera_intrinsic);
  EXPECT_EQ(back.map[0].log_tokens, db.map[0].log_tokens);
  // Writing what was read gives byte-identical files.
  const fs::path dir2 = temp_dir("db2");
  write_nuscenes_database(dir2.string(), "v1.0-mini", back);
  for (const auto& e : fs::directory_iterator(dir / "v1.0-mini"))
    EXPECT_EQ(read_text_file(e.path().string()), read_text_file((dir2 / "v1.0-mini" / e.path().filename()).string()));
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

TEST(NuScenesDb, IndexFollowsLinksAndUsesLidarPose) {
  const NuScenesDatabase db = testing::make_tiny_nuscenes(4);
  const NuScenesIndex index(db, "mem");
  const NuScenesScene* s = index.find_scene_by_name("scene-0916");
  ASSERT_NE(s, nullptr);
  const auto samples = index.scene_samples(*s);
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_EQ(samples[2], "sample_1_2");
  EXPECT_EQ(index.lidar_top_pose("sample_1_2").translation, testing::lidar_ego(1, 2));
  EXPECT_EQ(index.sample_annotations("sample_1_2").size(), 7u);
  EXPECT_EQ(index.annotation_category(db.sample_annotation[index.sample_annotations("sample_1_2")[2]]),
            "human.pedestrian.adult");
  EXPECT_NE(error_of([&] { index.sample("nope"); }).find("sample.json: no record with token 'nope'"), std::string::npos);
}

TEST(NuScenesDb, MissingTableAndBadFieldsAreOneLineErrors) {
  const fs::path dir = temp_dir("dbbad");
  write_nuscenes_database(dir.string(), "v1.0-mini", testing::make_tiny_nuscenes(2));
  fs::remove(dir / "v1.0-mini" / "visibility.json");
  EXPECT_NE(error_of([&] { read_nuscenes_database(dir.string(), "v1.0-mini"); }).find("visibility.json: missing nuScenes table"),
            std::string::npos);
  write_nuscenes_database(dir.string(), "v1.0-mini", testing::make_tiny_nuscenes(2));
  write_text(dir / "v1.0-mini" / "sample.json", R"([{"token": "a", "timestamp": "x", "prev": "", "next": "", "scene_token": "s"}])");
  const std::string e = error_of([&] { read_nuscenes_database(dir.string(), "v1.0-mini"); });
  EXPECT_NE(e.find("sample.json: record 0: field 'timestamp': expected an integer"), std::string::npos) << e;
  write_text(dir / "v1.0-mini" / "sample.json", "[{\"token\": ");
  EXPECT_NE(error_of([&] { read_nuscenes_database(dir.string(), "v1.0-mini"); }).find("sample.json: malformed JSON"),
            std::string::npos);
  fs::remove_all(dir);
}

NuScenesResults some_detections() {
  NuScenesResults r;
  r.meta.use_camera = true;
  NuScenesBox b;
  b.sample_token = "s1";
  b.translation = {100.25, -3.5, 0.75};
  b.size = {1.9, 4.5, 1.6};
  b.rotation = yaw_quaternion(1.2);
  b.velocity = {std::nan(""), 0.5};
  b.name = "car";
  b.score = 0.123456789012345;
  b.attribute_name = "vehicle.moving";
  r.results["s1"] = {b};
  b.name = "barrier";
  b.attribute_name = "";
  r.results["s1"].push_back(b);
  r.results["s2"] = {};
  return r;
}

TEST(NuScenesResults, DetectionRoundTrip) {
  const fs::path dir = temp_dir("det");
  const NuScenesResults r = some_detections();
  write_nuscenes_detections((dir / "det.json").string(), r);
  const NuScenesResults back = read_nuscenes_detections((dir / "det.json").string());
  EXPECT_TRUE(back.meta.use_camera);
  ASSERT_EQ(back.results.size(), 2u);
  ASSERT_EQ(back.results.at("s1").size(), 2u);
  const auto& b = back.results.at("s1")[0];
  EXPECT_EQ(b.translation, r.results.at("s1")[0].translation);
  EXPECT_EQ(b.size, r.results.at("s1")[0].size);
  EXPECT_EQ(b.rotation, r.results.at("s1")[0].rotation);
  EXPECT_EQ(b.score, 0.123456789012345);
  EXPECT_TRUE(std::isnan(b.velocity[0]));  // NaN velocity travels as null
  EXPECT_EQ(b.velocity[1], 0.5);
  EXPECT_EQ(b.attribute_name, "vehicle.moving");
  EXPECT_EQ(back.results.at("s1")[1].name, "barrier");
  EXPECT_TRUE(back.results.at("s2").empty());
  fs::remove_all(dir);
}

TEST(NuScenesResults, TrackingRoundTripAndIntegerIds) {
  const fs::path dir = temp_dir("trk");
  NuScenesResults r = some_detections();
  r.results["s1"].pop_back();
  r.results["s1"][0].tracking_id = "17";
  write_nuscenes_tracking((dir / "t.json").string(), r);
  const NuScenesResults back = read_nuscenes_tracking((dir / "t.json").string());
  EXPECT_EQ(back.results.at("s1")[0].tracking_id, "17");
  EXPECT_EQ(back.results.at("s1")[0].name, "car");
  EXPECT_EQ(back.results.at("s1")[0].translation, r.results.at("s1")[0].translation);
  write_text(dir / "i.json",
             R"({"meta": {}, "results": {"s": [{"sample_token": "s", "translation": [1,2,3], "size": [1,2,3],
             "rotation": [1,0,0,0], "velocity": [0,0], "tracking_id": 5, "tracking_name": "bus", "tracking_score": 0.5}]}})");
  EXPECT_EQ(read_nuscenes_tracking((dir / "i.json").string()).results.at("s")[0].tracking_id, "5");
  fs::remove_all(dir);
}

// Each bad submission gives one line naming the file and the field.
TEST(NuScenesResults, BadSubmissionsNameFileAndField) {
  const fs::path dir = temp_dir("bad");
  const std::string path = (dir / "sub.json").string();
  auto with_box = [&](const std::string& box) {
    write_text(path, R"({"meta": {"use_lidar": true}, "results": {"tokA": [)" + box + "]}}");
    return error_of([&] { read_nuscenes_tracking(path); });
  };
  const std::string good_tail = R"("rotation": [1,0,0,0], "velocity": [0,0], "tracking_id": "1")";
  auto box = [&](const std::string& size, const std::string& name, const std::string& score) {
    return R"({"sample_token": "tokA", "translation": [1,2,3], "size": )" + size + ", " + good_tail +
           R"(, "tracking_name": ")" + name + R"(", "tracking_score": )" + score + "}";
  };
  EXPECT_EQ(with_box(box("[1,2,3]", "car", "0.5")), "");
  std::string e = with_box(box("[1,2,3]", "car", "NaN"));
  EXPECT_NE(e.find(path + ": results.tokA[0]: field 'tracking_score': not finite"), std::string::npos) << e;
  e = with_box(box("[1,2,3]", "forklift", "0.5"));
  EXPECT_NE(e.find(path + ": results.tokA[0]: field 'tracking_name': unknown class 'forklift'"), std::string::npos) << e;
  e = with_box(box("[1,0,3]", "car", "0.5"));
  EXPECT_NE(e.find(path + ": results.tokA[0]: field 'size': sizes must be positive"), std::string::npos) << e;
  e = with_box(box("[1,2]", "car", "0.5"));
  EXPECT_NE(e.find("field 'size': expected an array of 3 numbers"), std::string::npos) << e;
  write_text(path, R"({"meta": {}, "results": {"tokA": [{"sample_token": "tokB"}]}})");
  e = error_of([&] { read_nuscenes_tracking(path); });
  EXPECT_NE(e.find("field 'sample_token': 'tokB' differs from its key"), std::string::npos) << e;
  write_text(path, R"({"results": {}})");
  EXPECT_NE(error_of([&] { read_nuscenes_tracking(path); }).find(path + ": field 'meta': missing"), std::string::npos);
  write_text(path, R"({"meta": {}, "results": {"tokA": [}})");
  EXPECT_NE(error_of([&] { read_nuscenes_tracking(path); }).find(path + ": malformed JSON"), std::string::npos);
  std::string many;
  for (int i = 0; i < 501; ++i) many += (i ? "," : "") + box("[1,2,3]", "car", "0.5");
  e = with_box(many);
  EXPECT_NE(e.find("results.tokA: 501 boxes, at most 500 per sample"), std::string::npos) << e;
  for (const std::string& msg : {e}) EXPECT_EQ(msg.find('\n'), std::string::npos);
  fs::remove_all(dir);
}

TEST(NuScenesFormat, ReadsScenesFromDetectionsAndWritesSubmission) {
  const fs::path dir = temp_dir("fmt");
  const NuScenesDatabase db = testing::make_tiny_nuscenes(5);
  write_nuscenes_database(dir.string(), "v1.0-mini", db);
  // Detections for the two mini_val scenes (from the GT, named as a detector would).
  NuScenesResults dets = testing::perfect_submission(db, {"scene-0103", "scene-0916"});
  for (auto& [tok, boxes] : dets.results)
    for (auto& b : boxes) b.attribute_name = "";
  NuScenesBox ov = dets.results.at("sample_0_1").front();
  ov.name = "Stroller";
  dets.results.at("sample_0_1").push_back(ov);
  write_nuscenes_detections((dir / "dets.json").string(), dets);
  // The devkit-strict reader rejects the open-vocabulary name.
  EXPECT_NE(error_of([&] { read_nuscenes_detections((dir / "dets.json").string()); })
                .find("field 'detection_name': unknown class 'Stroller'"),
            std::string::npos);
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/nuscenes.yaml");
  auto fmt = make_dataset_format("nuscenes");
  DatasetReadOptions o;
  o.detector = "dets.json";  // relative to the data root
  const auto seqs = fmt->read(dir.string(), preset, o);
  ASSERT_EQ(seqs.size(), 2u);
  EXPECT_EQ(seqs[0].name, "scene-0103");
  EXPECT_EQ(seqs[0].num_frames, 5);
  ASSERT_TRUE(seqs[0].has_gt);
  // 4 tracking-class annotations per sample (2 cars in range + far car + bicycle; ped too): car A,
  // car B, ped, far car, bicycle → 5; the rack and the barrier are not tracking classes.
  EXPECT_EQ(seqs[0].gt[0].size(), 5u);
  EXPECT_EQ(seqs[0].gt[0][2].label, "pedestrian");
  EXPECT_EQ(seqs[0].gt[0][2].type, "human.pedestrian.adult");
  EXPECT_EQ(seqs[0].gt[3][0].track_id, seqs[0].gt[0][0].track_id);
  const auto& d = seqs[1].frames[2].detections[0];
  EXPECT_EQ(d.label, "car");
  // Open-vocabulary names are read as labels (the strict devkit list applies to submissions).
  EXPECT_EQ(seqs[0].frames[1].detections.back().raw_label, "Stroller");
  EXPECT_EQ(seqs[0].frames[1].detections.back().label, "stroller");
  EXPECT_EQ(d.box.l, 4.5);
  EXPECT_EQ(d.box.w, 1.9);
  // Also accepts DATAROOT/<version>, and a detector name for DATAROOT/detections/<name>.json.
  EXPECT_EQ(fmt->read((dir / "v1.0-mini").string(), preset, o).size(), 2u);
  fs::create_directories(dir / "detections");
  fs::copy_file(dir / "dets.json", dir / "detections" / "ovdet.json");
  o.detector = "ovdet";
  EXPECT_EQ(fmt->read(dir.string(), preset, o).size(), 2u);
  o.detector = "dets.json";

  // Write tracker-like results back: one object per frame.
  std::vector<SequenceResult> results;
  for (const auto& s : seqs) {
    SequenceResult r;
    r.name = s.name;
    r.frames.resize(s.num_frames);
    for (int t = 0; t < s.num_frames; ++t) r.frames[t].push_back({7, s.frames[t].detections[0]});
    results.push_back(r);
  }
  fmt->write_results((dir / "out").string(), dir.string(), results);
  const NuScenesResults sub = read_nuscenes_tracking((dir / "out" / kNuScenesSubmissionFile).string());
  EXPECT_EQ(sub.results.size(), 10u);  // every sample of both scenes
  const auto& b = sub.results.at("sample_0_3")[0];
  EXPECT_EQ(b.tracking_id, "7");
  EXPECT_EQ(b.name, "car");
  EXPECT_EQ(b.size, (NuVec3{1.9, 4.5, 1.6}));
  EXPECT_NEAR(quaternion_yaw(b.rotation), quaternion_yaw(db.sample_annotation[0].rotation), 1e-12);
  fs::remove_all(dir);
}

TEST(NuScenesFormat, IncompleteOrUnknownDetectionsAreErrors) {
  const fs::path dir = temp_dir("fmtbad");
  const NuScenesDatabase db = testing::make_tiny_nuscenes(3);
  write_nuscenes_database(dir.string(), "v1.0-mini", db);
  const DatasetPreset preset = load_preset(std::string(NOVA_SOURCE_DIR) + "/configs/nuscenes.yaml");
  auto fmt = make_dataset_format("nuscenes");
  DatasetReadOptions o;
  o.detector = (dir / "dets.json").string();
  NuScenesResults dets = testing::perfect_submission(db, {"scene-0103"});
  for (auto& [tok, boxes] : dets.results)
    for (auto& b : boxes) b.attribute_name = "";
  dets.results.erase("sample_0_1");
  write_nuscenes_detections(o.detector, dets);
  std::string e = error_of([&] { fmt->read(dir.string(), preset, o); });
  EXPECT_NE(e.find("sample 'sample_0_1' of scene 'scene-0103' is missing"), std::string::npos) << e;
  dets.results["sample_0_1"] = {};
  dets.results["bogus"] = {};
  write_nuscenes_detections(o.detector, dets);
  e = error_of([&] { fmt->read(dir.string(), preset, o); });
  EXPECT_NE(e.find("results.bogus: sample token not in"), std::string::npos) << e;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nova

namespace nova {
namespace {
namespace fs = std::filesystem;

// Result files are written member by member (NuScenesResultWriter), never as one JSON tree: the
// bytes equal what the tree json{{"meta", …}, {"results", …}}.dump() + "\n" gives, for both kinds,
// a NaN velocity (null) and shortest round-trip doubles included.
TEST(NuScenesResults, StreamedWriterWritesTheTreesBytes) {
  const fs::path dir = fs::temp_directory_path() / ("nova_nures_bytes_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  NuScenesResults r;
  r.meta.use_camera = true;
  for (const char* token : {"b-token", "a-token"}) {
    NuScenesBox b;
    b.sample_token = token;
    b.translation = {1.0 / 3.0, -2.5, 0.125};
    b.size = {1.9, 4.5, 1.6};
    b.rotation = {0.5, 0.5, 0.5, 0.5};
    b.velocity = {std::nan(""), 0.1};
    b.name = "car";
    b.score = 0.7;
    b.tracking_id = "t7";
    b.attribute_name = "vehicle.moving";
    r.results[token] = {b, b};
  }
  for (const bool tracking : {false, true}) {
    nlohmann::json results = nlohmann::json::object();
    for (const auto& [token, boxes] : r.results) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& b : boxes) {
        nlohmann::json o = {{"sample_token", b.sample_token},
                            {"translation", {b.translation[0], b.translation[1], b.translation[2]}},
                            {"size", {b.size[0], b.size[1], b.size[2]}},
                            {"rotation", {b.rotation[0], b.rotation[1], b.rotation[2], b.rotation[3]}},
                            {"velocity", {b.velocity[0], b.velocity[1]}}};
        if (tracking) {
          o["tracking_id"] = b.tracking_id;
          o["tracking_name"] = b.name;
          o["tracking_score"] = b.score;
        } else {
          o["detection_name"] = b.name;
          o["detection_score"] = b.score;
          o["attribute_name"] = b.attribute_name;
        }
        arr.push_back(o);
      }
      results[token] = arr;
    }
    const nlohmann::json meta = {{"use_camera", true}, {"use_lidar", true}, {"use_radar", false},
                                 {"use_map", false},   {"use_external", false}};
    const std::string expected = nlohmann::json{{"meta", meta}, {"results", results}}.dump() + "\n";
    const std::string path = (dir / (tracking ? "trk.json" : "det.json")).string();
    if (tracking) write_nuscenes_tracking(path, r);
    else write_nuscenes_detections(path, r);
    EXPECT_EQ(read_text_file(path), expected) << path;
    EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(::getpid())));
  }
  // A symlink at the path is refused, as every output is.
  fs::create_symlink(dir / "trk.json", dir / "link.json");
  EXPECT_THROW(write_nuscenes_tracking((dir / "link.json").string(), r), Error);
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nova
