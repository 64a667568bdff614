// Bad input to the KITTI evaluator: one-line errors naming path:line and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "nova/core/error.hpp"
#include "nova/eval/kitti_protocol.hpp"
#include "nova/eval/kitti_tracking_file.hpp"

namespace nova {
namespace {
namespace fs = std::filesystem;

const char* kGood = "0 1 Car 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 2.5\n";

std::string error_of(const std::string& content, KittiFileKind kind = KittiFileKind::Results) {
  const fs::path p = fs::temp_directory_path() / ("nova_kitti_bad_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(p) << content;
  try {
    read_kitti_tracking_file(p.string(), kind);
  } catch (const Error& e) {
    fs::remove(p);
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_EQ(m.rfind(p.string(), 0), 0u) << m;  // starts with the path
    return m.substr(p.string().size());
  }
  fs::remove(p);
  return "no error";
}

TEST(KittiFiles, ReadsResultRows) {
  const fs::path p = fs::temp_directory_path() / ("nova_kitti_ok_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(p) << kGood << "\n"
                   << "3 -1 Car 0 0 0 0 0 10 10 1 1 1 0 0 0 0 1\n"  // id −1: skipped like the reference
                   << "4 2 pedestrian 0.7 1 0 0 0 10 10 1 1 1 0 0 0 0\n";
  const auto rows = read_kitti_tracking_file(p.string(), KittiFileKind::Results);
  fs::remove(p);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].type, "car");
  EXPECT_DOUBLE_EQ(rows[0].score, 2.5);
  EXPECT_DOUBLE_EQ(rows[0].box.z, 15);
  EXPECT_EQ(rows[1].type, "pedestrian");
  EXPECT_EQ(rows[1].truncation, 0);  // int(float("0.7"))
  EXPECT_DOUBLE_EQ(rows[1].score, -1);  // 17 fields: the reference's default score
  EXPECT_EQ(rows[1].line, 4);
}

TEST(KittiFiles, WrongColumnCount) {
  EXPECT_EQ(error_of(std::string(kGood) + "0 2 Car 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15\n"),
            ":2: expected 17 or 18 fields, got 16");
}

TEST(KittiFiles, NanScore) {
  EXPECT_EQ(error_of("0 1 Car 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 nan\n"),
            ":1: field 'score': not finite: 'nan'");
}

TEST(KittiFiles, NonNumericField) {
  EXPECT_EQ(error_of("0 1 Car 0 0 -1.5 300 150 4x0 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'x2': not a number: '4x0'");
}

TEST(KittiFiles, UnknownClass) {
  EXPECT_EQ(error_of("0 1 Bus 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'type': unknown class name 'Bus'");
}

TEST(KittiFiles, NonPositiveSize) {
  EXPECT_EQ(error_of("0 1 Car 0 0 -1.5 300 150 400 250 1.5 -1.6 4.0 0 1.5 15 0\n", KittiFileKind::GroundTruth),
            ":1: field 'h/w/l': non-positive box size");
}

TEST(KittiFiles, FractionalFrame) {
  EXPECT_EQ(error_of("0.5 1 Car 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'frame': not an integer: '0.5'");
}

// Found by fuzz_kitti_tracking_file: int(float(x)) of -1e128 was an undefined cast.
TEST(KittiFiles, TruncationOrOcclusionOutOfIntRange) {
  EXPECT_EQ(error_of("0 1 Car -1e128 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'truncated': out of range: '-1e128'");
  EXPECT_EQ(error_of("0 1 Car 0 1e300 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'occluded': out of range: '1e300'");
}

// Frames size the evaluator's frame list: bounded (core/parse.hpp kMaxFrameIndex).
TEST(KittiFiles, FrameBeyondTheBound) {
  EXPECT_EQ(error_of("100000000 1 Car 0 0 -1.5 300 150 400 250 1.5 1.6 4.0 0 1.5 15 0 1\n"),
            ":1: field 'frame': 100000000 exceeds the largest supported frame index 1000000");
}

TEST(KittiFiles, SeqmapNamingAMissingLabelFile) {
  const fs::path root = fs::temp_directory_path() / ("nova_kitti_missing_" + std::to_string(::getpid()));
  fs::create_directories(root / "label_02");
  fs::create_directories(root / "res");
  std::ofstream(root / "seqmap.txt") << "0000 empty 000000 000001\n0007 empty 000000 000003\n";
  std::ofstream(root / "label_02" / "0000.txt") << "";
  try {
    load_kitti_eval_data(root.string(), (root / "res").string());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (root / "seqmap.txt").string() + ":2: sequence 0007: missing file " +
                                         (root / "label_02" / "0007.txt").string());
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace nova
