// nova's JSON sequence format: exact round trips and one-line errors naming file and field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/json_sequence.hpp"
#include "source_matches_read.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

ClassSplit split() { return ClassSplit({"car", "pedestrian"}, {{"sedan", "car"}}, {"car"}, {"pedestrian"}); }

JsonSequenceFile sample() {
  JsonSequenceFile f;
  f.frame_rate_hz = 12.5;
  Sequence& s = f.sequence;
  s.name = "scene-0042";
  s.num_frames = 2;
  s.frames.resize(2);
  s.gt.resize(2);
  s.has_gt = true;
  for (int t = 0; t < 2; ++t) s.frames[t].index = t;
  Detection d;
  d.frame = 0;
  d.box = {0.1, -1e-17, 2.0 / 3.0, 4.2, 1.8, 1.5, -3.141592653589793};
  d.box.z = -0.0;  // the sign of zero survives too
  d.score = 0.123456789012345678;
  d.raw_label = "Sedan";
  d.label = "car";
  d.gt_id = 7;
  d.box2d = Box2D{1.5, 2.25, 100.125, 80.0};
  s.frames[0].detections.push_back(d);
  Detection e = d;
  e.raw_label = "baby \"stroller\"\t\\ \x01";  // escapes survive the round trip
  e.label = "stroller";
  e.gt_id = -1;
  e.box2d.reset();
  e.box.x = 1e300;
  s.frames[0].detections.push_back(e);
  GtObject g;
  g.frame = 1;
  g.track_id = 7;
  g.type = "car";
  g.label = "car";
  g.box = {12.345678901234567, 3.0, -0.8, 4.5, 1.9, 1.6, 0.5};
  g.occlusion = 2;
  g.truncation = 0.25;
  s.gt[1].push_back(g);
  f.ego_poses = {{0, 0, 0}, {1.0 / 3.0, 0.5, 0.01}};
  return f;
}

fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("nova_json_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& text) {
  const fs::path p = temp_file("bad.json", text);
  try {
    read_json_sequence(p.string(), split());
  } catch (const Error& e) {
    fs::remove(p);
    return e.what();
  }
  fs::remove(p);
  return "(no error)";
}

}  // namespace

TEST(JsonSequence, RoundTripIsExact) {
  const JsonSequenceFile f = sample();
  const fs::path p = temp_file("rt.json", format_json_sequence(f));
  const JsonSequenceFile r = read_json_sequence(p.string(), split());
  fs::remove(p);
  EXPECT_EQ(r.sequence.name, "scene-0042");
  EXPECT_EQ(r.frame_rate_hz, 12.5);
  ASSERT_EQ(r.sequence.frames.size(), 2u);
  ASSERT_EQ(r.sequence.frames[0].detections.size(), 2u);
  const Detection& d = r.sequence.frames[0].detections[0];
  EXPECT_EQ(d.box, f.sequence.frames[0].detections[0].box);
  EXPECT_TRUE(std::signbit(d.box.z));
  EXPECT_EQ(d.score, 0.123456789012345678);
  EXPECT_EQ(d.raw_label, "Sedan");
  EXPECT_EQ(d.label, "car");  // canonicalised through the alias
  EXPECT_EQ(d.gt_id, 7);
  ASSERT_TRUE(d.box2d.has_value());
  EXPECT_EQ(*d.box2d, (Box2D{1.5, 2.25, 100.125, 80.0}));
  const Detection& e = r.sequence.frames[0].detections[1];
  EXPECT_EQ(e.box.x, 1e300);
  EXPECT_EQ(e.raw_label, "baby \"stroller\"\t\\ \x01");
  EXPECT_EQ(e.gt_id, -1);
  EXPECT_FALSE(e.box2d.has_value());
  ASSERT_TRUE(r.sequence.has_gt);
  ASSERT_EQ(r.sequence.gt[1].size(), 1u);
  EXPECT_EQ(r.sequence.gt[1][0].box, f.sequence.gt[1][0].box);
  EXPECT_EQ(r.sequence.gt[1][0].occlusion, 2);
  EXPECT_EQ(r.sequence.gt[1][0].truncation, 0.25);
  EXPECT_EQ(r.ego_poses, f.ego_poses);
  // Writing what was read gives the same bytes.
  EXPECT_EQ(format_json_sequence(r), format_json_sequence(f));
}

TEST(JsonSequence, ResultsRoundTrip) {
  SequenceResult res;
  res.name = "scene-0001";
  res.frames.resize(3);
  TrackedObject o;
  o.track_id = 4;
  o.det.box = {1.0 / 7.0, 2, 3, 4, 5, 6, 0.7};
  o.det.score = 0.9;
  o.det.label = "car";
  res.frames[2].push_back(o);
  const fs::path p = temp_file("res.json", format_json_results(res));
  const SequenceResult r = read_json_results(p.string(), split());
  fs::remove(p);
  ASSERT_EQ(r.frames.size(), 3u);
  ASSERT_EQ(r.frames[2].size(), 1u);
  EXPECT_EQ(r.frames[2][0].track_id, 4);
  EXPECT_EQ(r.frames[2][0].det.box, o.det.box);
  EXPECT_EQ(r.frames[2][0].det.label, "car");
}

TEST(JsonSequence, ErrorsNameFileAndField) {
  const std::string ok_head = R"({"format":"nova.sequence","version":1,"name":"s","frame_rate_hz":10,"num_frames":1,)";
  EXPECT_NE(error_of(ok_head + R"("frames":[{"index":0,"detections":[{"box":[1,2,3,4,5,6],"score":1,"label":"car"}]}]})")
                .find("frames[0].detections[0].box: expected 7 numbers"),
            std::string::npos);
  EXPECT_NE(error_of(ok_head + R"("frames":[{"index":0,"detections":[{"box":[1,2,3,4,5,6,7],"label":"car"}]}]})")
                .find("frames[0].detections[0].score: missing"),
            std::string::npos);
  EXPECT_NE(error_of(ok_head + R"("frames":[{"index":0,"detections":[{"box":[1,2,3,-4,5,6,7],"score":1,"label":"car"}]}]})")
                .find("non-positive box size"),
            std::string::npos);
  EXPECT_NE(error_of(ok_head + R"("frames":[{"index":0,"detections":[{"box":[1,"x",3,4,5,6,7],"score":1,"label":"car"}]}]})")
                .find("frames[0].detections[0].box[1]: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of(ok_head + R"("frames":[]})").find("num_frames: 1 but 'frames' holds 0"), std::string::npos);
  EXPECT_NE(error_of(ok_head + R"("frames":[{"index":0,"detections":[],"gt":[{"track_id":1,"type":"car"}]}]})")
                .find("frames[0].gt[0].box: missing"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format":"nova.results","version":1})").find("format: expected 'nova.sequence'"), std::string::npos);
  EXPECT_NE(error_of(R"({"format":"nova.sequence","version":2})").find("version: unsupported version 2"), std::string::npos);
  EXPECT_NE(error_of("{not json").find("malformed JSON"), std::string::npos);
  const std::string e = error_of("[]");
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_NE(e.find("nova_json_"), std::string::npos);  // names the file
}

TEST(JsonSequence, DatasetFormatReadsIndexAndRejectsMissingFiles) {
  const fs::path dir = fs::temp_directory_path() / ("nova_json_ds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  JsonSequenceFile f = sample();
  write_file_atomic((dir / "scene-0042.json").string(), format_json_sequence(f));
  write_file_atomic((dir / "index.json").string(), format_json_index({"scene-0042"}));
  DatasetPreset preset;
  preset.split = split();
  auto fmt = make_dataset_format("json");
  DatasetReadOptions o;
  auto seqs = fmt->read(dir.string(), preset, o);
  ASSERT_EQ(seqs.size(), 1u);
  EXPECT_EQ(seqs[0].frames[0].detections.size(), 2u);
  o.load_labels = false;
  EXPECT_FALSE(fmt->read(dir.string(), preset, o)[0].has_gt);
  write_file_atomic((dir / "index.json").string(), format_json_index({"scene-0042", "scene-0043"}));
  try {
    fmt->read(dir.string(), preset, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("index.json: sequences: missing file"), std::string::npos) << e.what();
  }
  // Results are written per sequence, atomically.
  SequenceResult r;
  r.name = "scene-0042";
  r.frames.resize(2);
  fmt->write_results((dir / "out").string(), dir.string(), {r});
  EXPECT_TRUE(fs::exists(dir / "out" / "scene-0042.json"));
  fs::remove_all(dir);
}

// The dataset a sequence at a time (DatasetFormat::open, result_sink; issue 14): the source hands
// out what read() reads, a bad file is an error when the source is opened, and the sink writes
// the bytes write_results writes, only at commit.
TEST(JsonSequence, StreamedSourceAndSinkEqualTheWholeSetPath) {
  const fs::path dir = fs::temp_directory_path() / ("nova_json_stream_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  JsonSequenceFile a = sample(), b = sample();
  b.sequence.name = "scene-0043";
  b.sequence.frames[0].detections.pop_back();
  write_file_atomic((dir / "scene-0042.json").string(), format_json_sequence(a));
  write_file_atomic((dir / "scene-0043.json").string(), format_json_sequence(b));
  write_file_atomic((dir / "index.json").string(), format_json_index({"scene-0043", "scene-0042"}));
  DatasetPreset preset;
  preset.split = split();
  auto fmt = make_dataset_format("json");
  const DatasetReadOptions o;
  const auto whole = fmt->read(dir.string(), preset, o);
  auto source = fmt->open(dir.string(), preset, o);
  nova::testing::expect_source_matches_read(*source, whole);

  std::vector<SequenceResult> results(2);
  TrackedObject obj;
  obj.track_id = 4;
  obj.det.box = {1, 2, 3, 4, 5, 6, 0.5};
  obj.det.score = 0.375;
  obj.det.label = "car";
  for (int i = 0; i < 2; ++i) {
    results[i].name = whole[i].name;
    results[i].frames.resize(2);
    results[i].frames[i].push_back(obj);
  }
  fmt->write_results((dir / "whole").string(), dir.string(), results);
  {
    auto sink = fmt->result_sink((dir / "streamed").string(), dir.string());
    for (const auto& r : results) sink->write(r);
    EXPECT_FALSE(fs::exists(dir / "streamed"));  // nothing appears before commit
    sink->commit();
  }
  for (const char* f : {"scene-0042.json", "scene-0043.json"})
    EXPECT_EQ(read_text_file((dir / "streamed" / f).string()), read_text_file((dir / "whole" / f).string())) << f;

  // A malformed sequence file is an error when the source is opened, naming the file.
  write_file_atomic((dir / "scene-0042.json").string(), "{\"format\": \"nova.sequence\"");
  std::string error;
  try {
    fmt->open(dir.string(), preset, o);
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("scene-0042.json"), std::string::npos) << error;
  fs::remove_all(dir);
}
