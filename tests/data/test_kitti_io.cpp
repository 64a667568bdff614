// KITTI readers: calibration, camera↔LiDAR conversion, labels, detections, seqmap, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/data/kitti_format.hpp"
#include "kitti_calib_fixture.hpp"
#include "kitti_split_fixture.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

const char* kCalib = nova::testing::kKittiCalib0000;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("nova_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& rel, const std::string& text) const {
    const fs::path p = path_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path path() const { return path_; }

 private:
  fs::path path_;
  static inline int counter_ = 0;
};

using nova::testing::kitti_split;

std::string expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected nova::Error";
  return "";
}

}  // namespace

TEST(KittiCalib, ParsesAndInverts) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  EXPECT_DOUBLE_EQ(calib.P2[0], 7.215377e+02);
  // velo_to_rect · rect_to_velo = identity.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += calib.velo_to_rect[i * 4 + k] * calib.rect_to_velo[k * 4 + j];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-12);
    }
}

TEST(KittiCalib, CameraLidarRoundTripAndAxes) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  // A car 13 m ahead, 4.5 m to the left, ry = −π/2 faces camera +z → LiDAR +x (yaw ≈ 0).
  CameraBox c{1.5, 1.8, 4.4, -4.5, 1.8, 13.4, -std::numbers::pi / 2};
  const Box3D b = camera_to_lidar(c, calib);
  EXPECT_NEAR(b.x, 13.4 + 0.27, 0.1);   // forward
  EXPECT_NEAR(b.y, 4.5, 0.1);           // left
  EXPECT_NEAR(b.z, -1.05, 0.25);  // box centre 1.05 m below the camera; LiDAR sits near camera height
  EXPECT_NEAR(std::fabs(b.yaw), 0.0, 0.03);
  const CameraBox back = lidar_to_camera(b, calib);
  EXPECT_NEAR(back.x, c.x, 1e-9);
  EXPECT_NEAR(back.y, c.y, 1e-9);
  EXPECT_NEAR(back.z, c.z, 1e-9);
  EXPECT_NEAR(std::remainder(back.ry - c.ry, 2 * std::numbers::pi), 0.0, 1e-9);
  EXPECT_EQ(back.l, c.l);
}

TEST(KittiCalib, MissingKeyIsNamed) {
  TempDir d;
  const auto p = d.write("calib.txt", "P2: 1 0 0 0 0 1 0 0 0 0 1 0\nR0_rect: 1 0 0 0 1 0 0 0 1\n");
  EXPECT_NE(expect_error([&] { read_kitti_calib(p); }).find("missing calibration key 'Tr_velo_to_cam'"),
            std::string::npos);
  const auto q = d.write("calib2.txt", "P2: 1 0 0\n");
  EXPECT_NE(expect_error([&] { read_kitti_calib(q); }).find("key 'P2': expected 12 values, got 3"), std::string::npos);
}

TEST(KittiCalib, ProjectionMatchesPinholeModel) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  CameraBox c{1.5, 1.6, 4.0, 0.0, 1.7, 20.0, 0.0};
  const Box2D b = project_to_image(c, calib);
  // Box spans roughly f·h/z = 721·1.5/20 ≈ 54 px vertically (near face a bit larger).
  EXPECT_GT(b.height(), 50);
  EXPECT_LT(b.height(), 70);
  EXPECT_LT(b.x1, 609.6);
  EXPECT_GT(b.x2, 609.6);
}

TEST(KittiLabels, ReadsRowsAndKeepsCameraValues) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  const auto p = d.write(
      "label.txt",
      "0 -1 DontCare -1 -1 -10.000000 219.31 188.49 245.50 218.56 -1000 -1000 -1000 -10 -1 -1 -1\n"
      "0 0 Van 0 0 -1.793451 296.744956 161.752147 455.226042 292.372804 2.000000 1.823255 4.433886 -4.552284 "
      "1.858523 13.410495 -2.115488\n"
      "2 1 Person_sitting 0 1 0.1 1 2 3 4 1.2 0.6 0.8 1 1.5 8 0.3\n");
  const auto gt = read_kitti_labels(p, calib, kitti_split(), 3);
  ASSERT_EQ(gt.size(), 3u);
  ASSERT_EQ(gt[0].size(), 2u);
  EXPECT_EQ(gt[0][0].type, "DontCare");
  EXPECT_EQ(gt[0][0].track_id, -1);
  EXPECT_EQ(gt[0][1].label, "car");  // Van → car alias
  EXPECT_DOUBLE_EQ(gt[0][1].cam_l, 4.433886);
  EXPECT_DOUBLE_EQ(gt[0][1].cam_ry, -2.115488);
  EXPECT_EQ(gt[2][0].label, "pedestrian");
  EXPECT_EQ(gt[2][0].occlusion, 1);
}

TEST(KittiLabels, BadRowsNamePathAndLine) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  const std::string good = "0 0 Car 0 0 0 1 2 3 4 1.5 1.6 4 1 1.5 10 0\n";
  auto err = [&](const std::string& row) {
    const auto p = d.write("bad.txt", good + row);
    return expect_error([&] { read_kitti_labels(p, calib, kitti_split(), 1); });
  };
  EXPECT_NE(err("0 1 Car 0 0 0 1 2 3\n").find("bad.txt:2: expected 17 fields, got 9"), std::string::npos);
  EXPECT_NE(err("0 1 Car 0 0 0 1 2 3 4 1.5 nan 4 1 1.5 10 0\n").find("bad.txt:2: field 'w': not finite"),
            std::string::npos);
  EXPECT_NE(err("0 1 Car 0 0 0 1 2 3 4 1.5 abc 4 1 1.5 10 0\n").find("bad.txt:2: field 'w': not a number"),
            std::string::npos);
  EXPECT_NE(err("0 1 Car 0 0 0 1 2 3 4 1.5 -1.6 4 1 1.5 10 0\n").find("bad.txt:2: field 'h/w/l': non-positive"),
            std::string::npos);
  EXPECT_NE(err("0 1 Spaceship 0 0 0 1 2 3 4 1.5 1.6 4 1 1.5 10 0\n").find("unknown class name 'Spaceship'"),
            std::string::npos);
}

TEST(KittiDetections, ParsesPointRcnnRows) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  const auto p = d.write("det.txt",
                         "0,2,298.3125,165.1800,458.2292,293.4391,8.2981,1.9605,1.8137,4.7549,-4.5720,1.8435,"
                         "13.5308,-2.1125,-1.7867\n"
                         "3,1,10,20,30,80,-0.5,1.7,0.6,0.8,2,1.6,9,0.1,0.2\n");
  std::vector<Frame> frames(2);
  read_kitti_detections(p, calib, kitti_split(), frames);
  ASSERT_EQ(frames.size(), 4u);
  ASSERT_EQ(frames[0].detections.size(), 1u);
  const auto& det = frames[0].detections[0];
  EXPECT_EQ(det.label, "car");
  EXPECT_DOUBLE_EQ(det.score, 8.2981);
  ASSERT_TRUE(det.box2d.has_value());
  EXPECT_DOUBLE_EQ(det.box2d->y2, 293.4391);
  EXPECT_EQ(frames[3].detections[0].label, "pedestrian");
  EXPECT_EQ(frames[3].index, 3);
  // The LiDAR box converts back to the file's camera values.
  const CameraBox c = lidar_to_camera(det.box, calib);
  EXPECT_NEAR(c.x, -4.5720, 1e-9);
  EXPECT_NEAR(c.y, 1.8435, 1e-9);
  EXPECT_NEAR(c.z, 13.5308, 1e-9);
  EXPECT_NEAR(c.ry, -2.1125, 1e-9);
}

TEST(KittiDetections, BadRows) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  std::vector<Frame> frames;
  const auto p = d.write("det.txt", "0,7,1,2,3,4,0.5,1,1,1,0,0,5,0,0\n");
  EXPECT_NE(expect_error([&] { read_kitti_detections(p, calib, kitti_split(), frames); })
                .find("det.txt:1: field 'type': unknown class code 7"),
            std::string::npos);
  const auto q = d.write("det2.txt", "0,2,1,2,3,4,0.5,1,1\n");
  EXPECT_NE(expect_error([&] { read_kitti_detections(q, calib, kitti_split(), frames); })
                .find("det2.txt:1: expected 15 fields, got 9"),
            std::string::npos);
}

TEST(KittiDataset, SeqmapNamingMissingFileFails) {
  TempDir d;
  d.write("seqmap.txt", "0000 empty 000000 000003\n0001 empty 000000 000002\n");
  d.write("calib/0000.txt", kCalib);
  d.write("detections/pointrcnn/Car/0000.txt", "0,2,1,2,3,4,0.5,1.5,1.6,4,0,1.5,10,0,0\n");
  const std::string msg = expect_error([&] { load_kitti_dataset(d.path().string(), kitti_split()); });
  EXPECT_NE(msg.find("seqmap.txt:2: sequence 0001: missing file"), std::string::npos) << msg;
}

// A seqmap name becomes OUT/<name>.txt: "../escape" would write next to the output folder.
TEST(KittiDataset, SeqmapNameThatWouldLeaveTheOutputFolderFails) {
  TempDir d;
  d.write("seqmap.txt", "0000 empty 000000 000003\n../escape empty 000000 000002\n");
  d.write("calib/0000.txt", kCalib);
  const std::string msg = expect_error([&] { load_kitti_dataset(d.path().string(), kitti_split()); });
  EXPECT_NE(msg.find("seqmap.txt:2: sequence name '../escape': contains a path separator"), std::string::npos) << msg;
}

// Issue 14 finding 7: listed twice, a sequence was tracked and evaluated twice.
TEST(KittiDataset, ASequenceListedTwiceInTheSeqmapFails) {
  TempDir d;
  const std::string p = d.write("seqmap.txt", "0000 empty 000000 000003\n0001 empty 000000 000002\n0000 empty 000000 000003\n");
  EXPECT_EQ(expect_error([&] { read_seqmap(p); }), p + ":3: sequence '0000' is listed twice");
}

// Issue 14 finding 4: one row with frame 100000000 made `nova track` allocate > 3.2 GB.
TEST(KittiDetections, AFrameNumberBeyondTheBoundIsAnErrorNotAnAllocation) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  std::vector<Frame> frames;
  const auto p = d.write("det.txt", "100000000,2,1,2,3,4,0.5,1.5,1.6,4,0,1.5,10,0,0\n");
  EXPECT_EQ(expect_error([&] { read_kitti_detections(p, calib, kitti_split(), frames); }),
            p + ":1: field 'frame': 100000000 exceeds the largest supported frame index 1000000");
  EXPECT_TRUE(frames.empty());
  const std::string seqmap = d.write("seqmap.txt", "0000 empty 000000 10000000\n");
  EXPECT_EQ(expect_error([&] { read_seqmap(seqmap); }),
            seqmap + ":1: field 'num_frames': 10000000 exceeds the largest supported frame index 1000000");
}

// Issue 14 finding 7: a directory where a detection file should be was read as "no detections".
TEST(KittiDetections, ADirectoryInPlaceOfTheFileIsAnError) {
  TempDir d;
  const auto calib = read_kitti_calib(d.write("calib.txt", kCalib));
  std::vector<Frame> frames;
  fs::create_directories(d.path() / "det.txt");
  const std::string p = (d.path() / "det.txt").string();
  EXPECT_EQ(expect_error([&] { read_kitti_detections(p, calib, kitti_split(), frames); }),
            p + ": is a directory, expected a file");
}

TEST(KittiFormat, ResultNamesThatWouldLeaveTheOutputFolderWriteNothing) {
  TempDir d;
  d.write("data/calib/0000.txt", kCalib);
  SequenceResult good, bad;
  good.name = "0000";
  bad.name = "..";
  auto format = make_dataset_format("kitti");
  const std::string out = (d.path() / "out").string();
  const std::string msg = expect_error([&] { format->write_results(out, (d.path() / "data").string(), {good, bad}); });
  EXPECT_EQ(msg, "results: sequence name '..': not usable as a file name");
  EXPECT_FALSE(fs::exists(out));
}

TEST(KittiFormat, ResultsRoundTripThroughTheLabelReader) {
  TempDir d;
  const auto calib_path = d.write("data/calib/0000.txt", kCalib);
  const auto calib = read_kitti_calib(calib_path);
  SequenceResult res;
  res.name = "0000";
  res.frames.resize(2);
  Detection det;
  det.box = camera_to_lidar({1.5, 1.6, 4.0, 2.0, 1.7, 15.0, 0.4}, calib);
  det.label = "car";
  det.score = 3.25;
  res.frames[1].push_back({7, det});  // no 2D box → projected
  auto fmt = make_kitti_format();
  fmt->write_results((d.path() / "out").string(), (d.path() / "data").string(), {res});
  const auto gt = read_kitti_labels((d.path() / "out" / "0000.txt").string(), calib, kitti_split(), 2);
  ASSERT_EQ(gt[1].size(), 1u);
  EXPECT_EQ(gt[1][0].track_id, 7);
  EXPECT_EQ(gt[1][0].type, "Car");
  EXPECT_NEAR(gt[1][0].cam_z, 15.0, 1e-4);
  EXPECT_NEAR(gt[1][0].cam_ry, 0.4, 1e-6);
  EXPECT_GT(gt[1][0].box2d.height(), 25.0);
  EXPECT_NEAR(iou_3d(gt[1][0].box, det.box), 1.0, 1e-3);
}

TEST(KittiSharedData, LoadsTheTrainSplit) {
  const fs::path root = fs::path(NOVA_SHARED_DATA_DIR) / "kitti-tracking-train";
  if (!fs::exists(root / "seqmap.txt")) GTEST_SKIP() << "shared KITTI data not present at " << root;
  const auto ds = load_kitti_dataset(root.string(), kitti_split());
  ASSERT_EQ(ds.sequences.size(), 10u);
  size_t dets = 0, gts = 0;
  for (const auto& s : ds.sequences) {
    EXPECT_TRUE(s.has_gt);
    for (const auto& f : s.frames) dets += f.detections.size();
    for (const auto& g : s.gt) gts += g.size();
  }
  EXPECT_GT(dets, 10000u);
  EXPECT_GT(gts, 20000u);
  // Sequence 0000 frame 0: the first Van lies ~13.4 m ahead, ~4.5 m left of the sensor.
  const auto& van = ds.sequences[0].gt[0][2];
  EXPECT_EQ(van.type, "Van");
  EXPECT_NEAR(van.box.x, 13.4 + 0.27, 0.3);
  EXPECT_NEAR(van.box.y, 4.55, 0.3);
}
