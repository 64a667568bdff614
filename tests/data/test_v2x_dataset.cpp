// V2X-Seq-SPD vehicle side: exact round trips of labels, detections and data_info.json, frame
// ordering by timestamp, and one-line errors naming file and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/v2x_dataset.hpp"
#include "source_matches_read.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

ClassSplit v2x_split() {
  return ClassSplit({"car", "van", "pedestrian", "motorcyclist", "bus", "truck", "cyclist", "tricyclist"},
                    {{"person_sitting", "pedestrian"}}, {"car", "van", "pedestrian", "motorcyclist"},
                    {"bus", "truck", "cyclist", "tricyclist"});
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / ("nova_v2x_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path / "vehicle-side" / "label" / "lidar");
    fs::create_directories(path / "vehicle-side" / "detections" / "det");
  }
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& rel, const std::string& text) const { write_file_atomic((path / rel).string(), text); }
};

// Two sequences; sequence "0001" has its frames listed out of time order.
void write_sample(const TempDir& d) {
  std::vector<V2xFrameInfo> info = {{"000010", "0001", 300, "label/lidar/000010.json", "loc"},
                                    {"000003", "0000", 100, "label/lidar/000003.json", "loc"},
                                    {"000009", "0001", 200, "label/lidar/000009.json", "loc"}};
  d.write("vehicle-side/data_info.json", format_v2x_data_info(info));
  GtObject g;
  g.type = "Car";
  g.track_id = 12;
  g.box = {10.125, -2.0 / 3.0, -0.7, 4.5, 1.9, 1.6, 0.1};
  g.box2d = {1, 2, 3, 4};
  g.occlusion = 1;
  for (const char* f : {"000003", "000009", "000010"}) {
    d.write(std::string("vehicle-side/label/lidar/") + f + ".json", format_v2x_labels({g}, f));
    Detection det;
    det.raw_label = std::string(f) == "000009" ? "Bus" : "car";
    det.box = g.box;
    det.box.x += 0.1;
    det.score = 0.75;
    d.write(std::string("vehicle-side/detections/det/") + f + ".json", format_v2x_detections({det}, f));
  }
}

std::string read_error(const TempDir& d) {
  DatasetReadOptions o;
  o.detector = "det";
  try {
    read_v2x_dataset(d.path.string(), v2x_split(), o);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(V2xDataset, RoundTripAndFrameOrder) {
  TempDir d("rt");
  write_sample(d);
  DatasetReadOptions o;
  o.detector = "det";
  const auto seqs = read_v2x_dataset(d.path.string(), v2x_split(), o);
  ASSERT_EQ(seqs.size(), 2u);
  EXPECT_EQ(seqs[0].sequence.name, "0000");
  EXPECT_EQ(seqs[1].sequence.name, "0001");
  ASSERT_EQ(seqs[1].frames.size(), 2u);
  EXPECT_EQ(seqs[1].frames[0].frame_id, "000009");  // timestamp 200 before 300
  EXPECT_EQ(seqs[1].frames[1].frame_id, "000010");
  const Sequence& s = seqs[1].sequence;
  ASSERT_TRUE(s.has_gt);
  ASSERT_EQ(s.gt[0].size(), 1u);
  const GtObject& g = s.gt[0][0];
  EXPECT_EQ(g.track_id, 12);
  EXPECT_EQ(g.type, "Car");
  EXPECT_EQ(g.label, "car");
  EXPECT_EQ(g.box, (Box3D{10.125, -2.0 / 3.0, -0.7, 4.5, 1.9, 1.6, 0.1}));
  EXPECT_EQ(g.box2d, (Box2D{1, 2, 3, 4}));
  EXPECT_EQ(g.occlusion, 1);
  ASSERT_EQ(s.frames[0].detections.size(), 1u);
  EXPECT_EQ(s.frames[0].detections[0].raw_label, "Bus");
  EXPECT_EQ(s.frames[0].detections[0].label, "bus");
  EXPECT_EQ(s.frames[0].detections[0].score, 0.75);
  EXPECT_EQ(s.frames[0].detections[0].box.x, 10.125 + 0.1);
  // data_info.json itself round-trips (and is accepted from vehicle-side/ directly).
  const auto info = read_v2x_data_info((d.path / "vehicle-side" / "data_info.json").string());
  ASSERT_EQ(info.size(), 3u);
  EXPECT_EQ(info[0].frame_id, "000010");
  EXPECT_EQ(info[0].pointcloud_timestamp, 300);
  EXPECT_EQ(v2x_vehicle_side_dir((d.path / "vehicle-side").string()), (d.path / "vehicle-side").string());
}

TEST(V2xDataset, AcceptsStringNumbersAndNamedTrackIds) {
  TempDir d("str");
  write_sample(d);
  d.write("vehicle-side/label/lidar/000003.json",
          R"([{"type":"Pedestrian","track_id":"abc","3d_dimensions":{"h":"1.7","w":0.6,"l":0.7},)"
          R"("3d_location":{"x":"5.5","y":1,"z":-1},"rotation":"0.25"}])");
  DatasetReadOptions o;
  o.detector = "det";
  const auto seqs = read_v2x_dataset(d.path.string(), v2x_split(), o);
  const GtObject& g = seqs[0].sequence.gt[0][0];
  EXPECT_EQ(g.box.h, 1.7);
  EXPECT_EQ(g.box.x, 5.5);
  EXPECT_EQ(g.box.yaw, 0.25);
  EXPECT_EQ(g.track_id, 1000000);
}

TEST(V2xDataset, ResultsAreWrittenPerFrame) {
  TempDir d("res");
  write_sample(d);
  SequenceResult r;
  r.name = "0001";
  r.frames.resize(2);
  TrackedObject o;
  o.track_id = 3;
  o.det.box = {1, 2, 3, 4, 5, 6, 0.5};
  o.det.score = 0.5;
  o.det.label = "car";
  r.frames[1].push_back(o);
  make_dataset_format("v2x")->write_results((d.path / "out").string(), d.path.string(), {r});
  const std::string text = read_text_file((d.path / "out" / "0001" / "000010.json").string());
  EXPECT_NE(text.find(R"("track_id":"000003")"), std::string::npos);
  EXPECT_EQ(read_text_file((d.path / "out" / "0001" / "000009.json").string()), "[]\n");
}

TEST(V2xDataset, ErrorsNameFileAndField) {
  {
    TempDir d("e1");
    write_sample(d);
    d.write("vehicle-side/label/lidar/000009.json",
            R"([{"type":"Car","track_id":"1","3d_dimensions":{"w":1,"l":2},"3d_location":{"x":0,"y":0,"z":0},"rotation":0}])");
    const std::string e = read_error(d);
    EXPECT_NE(e.find("000009.json: [0].3d_dimensions.h: missing"), std::string::npos) << e;
  }
  {
    TempDir d("e2");
    write_sample(d);
    d.write("vehicle-side/detections/det/000003.json",
            R"([{"type":"Car","3d_dimensions":{"h":1,"w":1,"l":2},"3d_location":{"x":"abc","y":0,"z":0},"rotation":0,"score":1}])");
    const std::string e = read_error(d);
    EXPECT_NE(e.find("000003.json: [0].3d_location.x: expected a number, got 'abc'"), std::string::npos) << e;
  }
  {
    TempDir d("e3");
    write_sample(d);
    d.write("vehicle-side/detections/det/000003.json",
            R"([{"type":"Car","3d_dimensions":{"h":1,"w":1,"l":2},"3d_location":{"x":1,"y":0,"z":0},"rotation":0}])");
    EXPECT_NE(read_error(d).find("[0].score: missing"), std::string::npos);
  }
  {
    TempDir d("e4");
    write_sample(d);
    fs::remove(d.path / "vehicle-side" / "detections" / "det" / "000010.json");
    EXPECT_NE(read_error(d).find("frame 000010: missing detection file"), std::string::npos);
  }
  {
    TempDir d("e5");
    write_sample(d);
    d.write("vehicle-side/data_info.json", R"([{"frame_id":"000003","sequence_id":"0000","pointcloud_timestamp":"12x"}])");
    EXPECT_NE(read_error(d).find("data_info.json: [0].pointcloud_timestamp: expected an integer timestamp"),
              std::string::npos);
  }
  {
    TempDir d("e6");
    const std::string e = read_error(d);
    EXPECT_NE(e.find("no vehicle-side/data_info.json"), std::string::npos) << e;
  }
  {
    TempDir d("e7");
    write_sample(d);
    DatasetReadOptions o;
    o.detector = "pointrcnn";
    try {
      read_v2x_dataset(d.path.string(), v2x_split(), o);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("(detectors present: det)"), std::string::npos) << e.what();
    }
  }
}

// The dataset a sequence at a time (DatasetFormat::open, result_sink; issue 14): the source hands
// out what read() reads, and the sink writes the bytes write_results writes, only at commit.
TEST(V2xDataset, StreamedSourceAndSinkEqualTheWholeSetPath) {
  TempDir d("stream");
  write_sample(d);
  DatasetPreset preset;
  preset.split = v2x_split();
  DatasetReadOptions o;
  o.detector = "det";
  auto format = make_dataset_format("v2x");
  const auto whole = format->read(d.path.string(), preset, o);
  auto source = format->open(d.path.string(), preset, o);
  nova::testing::expect_source_matches_read(*source, whole);

  std::vector<SequenceResult> results(2);
  results[0].name = "0000";
  results[0].frames.resize(1);
  results[1].name = "0001";
  results[1].frames.resize(1);  // one frame short: the last gets an empty file, as write_results does
  TrackedObject obj;
  obj.track_id = 7;
  obj.det.box = {1, 2, 3, 4, 5, 6, 0.5};
  obj.det.score = 0.25;
  obj.det.label = "car";
  results[0].frames[0].push_back(obj);
  results[1].frames[0].push_back(obj);
  format->write_results((d.path / "whole").string(), d.path.string(), results);
  {
    auto sink = format->result_sink((d.path / "streamed").string(), d.path.string());
    for (const auto& r : results) sink->write(r);
    EXPECT_FALSE(fs::exists(d.path / "streamed" / "0000"));  // nothing appears before commit
    sink->commit();
  }
  for (const char* rel : {"0000/000003.json", "0001/000009.json", "0001/000010.json"})
    EXPECT_EQ(read_text_file((d.path / "streamed" / rel).string()), read_text_file((d.path / "whole" / rel).string())) << rel;
  EXPECT_EQ(read_text_file((d.path / "streamed" / "0001" / "000010.json").string()), "[]\n");

  // More result frames than the sequence has is an error naming data_info.json.
  auto sink = format->result_sink((d.path / "bad").string(), d.path.string());
  sink->begin_sequence("0000");
  sink->add_frame({obj});
  std::string error;
  try {
    sink->add_frame({obj});
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("data_info.json: sequence 0000 has 1 frames"), std::string::npos) << error;
}
