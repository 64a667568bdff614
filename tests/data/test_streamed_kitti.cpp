// A KITTI dataset read and written a sequence (and a frame) at a time (issue 14: memory flat in
// the size of the data): what the streaming readers and writers give equals the whole-set path —
// load_kitti_dataset, write_results — field for field and byte for byte.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "error_of.hpp"
#include "kitti_split_fixture.hpp"
#include "scratch_dir.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/data/kitti_format.hpp"
#include "nova/data/kitti_sequence_source.hpp"
#include "nova/data/line_reader.hpp"
#include "nova/data/scratch_file.hpp"
#include "kitti_calib_fixture.hpp"

using namespace nova;
namespace fs = std::filesystem;
using nova::testing::error_of;
using nova::testing::kitti_split;
using nova::testing::ScratchDir;

namespace {

void expect_same_detection(const Detection& a, const Detection& b, const std::string& where) {
  EXPECT_EQ(a.frame, b.frame) << where;
  EXPECT_EQ(a.box, b.box) << where;
  EXPECT_EQ(a.score, b.score) << where;
  EXPECT_EQ(a.label, b.label) << where;
  EXPECT_EQ(a.raw_label, b.raw_label) << where;
  EXPECT_EQ(a.box2d, b.box2d) << where;
  EXPECT_EQ(a.alpha, b.alpha) << where;
  EXPECT_EQ(a.gt_id, b.gt_id) << where;
}

void expect_same_frames(const std::vector<Frame>& a, const std::vector<Frame>& b, const std::string& seq) {
  ASSERT_EQ(a.size(), b.size()) << seq;
  for (size_t t = 0; t < a.size(); ++t) {
    EXPECT_EQ(a[t].index, b[t].index);
    ASSERT_EQ(a[t].detections.size(), b[t].detections.size()) << seq << " frame " << t;
    for (size_t k = 0; k < a[t].detections.size(); ++k)
      expect_same_detection(a[t].detections[k], b[t].detections[k], seq + " frame " + std::to_string(t));
  }
}

std::vector<Frame> all_frames(FrameReader& r) {
  std::vector<Frame> out;
  Frame f;
  while (r.next(f)) out.push_back(f);
  return out;
}

// Every sequence of `root` through open(): read(i) and frames(i) against load_kitti_dataset.
void expect_source_equals_whole_read(const std::string& root, const KittiLoadOptions& opt) {
  const KittiDataset whole = load_kitti_dataset(root, kitti_split(), opt);
  const auto source = open_kitti_sequences(root, kitti_split(), opt);
  ASSERT_EQ(source->size(), whole.sequences.size());
  for (size_t i = 0; i < source->size(); ++i) {
    const Sequence& w = whole.sequences[i];
    EXPECT_EQ(source->name(i), w.name);
    EXPECT_EQ(source->num_frames(i), static_cast<long>(w.frames.size()));
    const Sequence s = source->read(i);
    expect_same_frames(s.frames, w.frames, w.name);
    ASSERT_EQ(s.gt.size(), w.gt.size());
    EXPECT_EQ(s.has_gt, w.has_gt);
    for (size_t t = 0; t < s.gt.size(); ++t) {
      ASSERT_EQ(s.gt[t].size(), w.gt[t].size());
      for (size_t k = 0; k < s.gt[t].size(); ++k) EXPECT_EQ(s.gt[t][k].box, w.gt[t][k].box);
    }
    auto frames = source->frames(i);
    expect_same_frames(all_frames(*frames), w.frames, w.name + " (frame by frame)");
  }
}

const char* kDet = "%d,%d,10,20,110,220,%.2f,1.5,1.6,4.0,%.1f,1.6,20.0,0.1,0.2\n";

std::string det_row(int frame, int type, double score, double x) {
  char buf[160];
  std::snprintf(buf, sizeof buf, kDet, frame, type, score, x);
  return buf;
}

// Two sequences: "a" (3 frames in the seqmap, a Cyclist row at frame 4, Car and Pedestrian rows
// interleaved by frame), "b" whose Car file is out of frame order.
void write_small_dataset(const ScratchDir& d) {
  fs::create_directories(d.path / "calib");
  for (const char* s : {"a", "b"}) d.write("calib/" + std::string(s) + ".txt", nova::testing::kKittiCalib0000);
  d.write("seqmap.txt", "a empty 000000 000003\nb empty 000000 000002\n");
  const fs::path det = d.path / "detections" / "sim";
  for (const char* c : {"Car", "Pedestrian", "Cyclist"}) fs::create_directories(det / c);
  std::ofstream(det / "Car" / "a.txt") << det_row(0, 2, 0.9, 1) << det_row(0, 2, 0.8, 2) << "\n" << det_row(2, 2, 0.7, 3);
  std::ofstream(det / "Pedestrian" / "a.txt") << det_row(0, 1, 0.5, 4) << det_row(1, 1, 0.4, 5) << det_row(2, 1, 0.3, 6);
  std::ofstream(det / "Cyclist" / "a.txt") << det_row(1, 3, 0.6, 7) << det_row(4, 3, 0.2, 8);
  std::ofstream(det / "Car" / "b.txt") << det_row(1, 2, 0.9, 1) << det_row(0, 2, 0.8, 2) << det_row(1, 2, 0.7, 3);
}

}  // namespace

TEST(LineReader, GivesTheLinesReadLinesGives) {
  ScratchDir d("line_reader");
  const std::string text = "a b\r\n\nlast line\r\nx\ry\n\r\nno newline\r";
  const std::string path = d.write("t.txt", text);
  LineReader r(path);
  std::vector<std::string> got;
  for (std::string line; r.next(line);) got.push_back(line);
  EXPECT_EQ(got, read_lines(path));
  EXPECT_EQ(r.line_number(), static_cast<long>(got.size()));
  const std::string nul = d.write("nul.txt", std::string("ok\nbad\0row\n", 11));
  EXPECT_EQ(error_of([&] {
              LineReader n(nul);
              for (std::string line; n.next(line);) {}
            }),
            error_of([&] { read_lines(nul); }));
  EXPECT_EQ(error_of([&] { LineReader x(d.path.string()); }), error_of([&] { read_lines(d.path.string()); }));
  EXPECT_EQ(error_of([&] { LineReader x((d.path / "absent").string()); }),
            error_of([&] { read_lines((d.path / "absent").string()); }));
}

TEST(ScratchFile, IsAQueueOfBytesThatLeavesNoFileBehind) {
  ScratchDir d("scratch_file");
  ScratchFile f(d.path.string());
  EXPECT_TRUE(fs::is_empty(d.path)) << "the scratch file has a name";
  // Writes and reads interleaved across the 64 KiB buffers.
  long next_read = 0;
  for (long i = 0; i < 100000; ++i) {
    f.put(i);
    if (i % 3 == 0) {
      ASSERT_EQ(f.get<long>(), next_read);
      ++next_read;
    }
  }
  while (!f.at_end()) ASSERT_EQ(f.get<long>(), next_read++);
  EXPECT_EQ(next_read, 100000);
  f.rewind();
  EXPECT_EQ(f.get<long>(), 0);
  f.rewrite();
  EXPECT_TRUE(f.at_end());
  f.put_string("after rewrite");
  EXPECT_EQ(f.get_string(), "after rewrite");
  EXPECT_NE(error_of([&] { f.get<int>(); }).find("ended early"), std::string::npos);
}

TEST(StreamedKitti, OpenReadsWhatLoadKittiDatasetReadsOnTheSharedData) {
  const fs::path kitti = fs::path(NOVA_SHARED_DATA_DIR) / "kitti-tracking-train";
  if (!fs::exists(kitti / "seqmap.txt")) GTEST_SKIP() << "no shared KITTI data";
  KittiLoadOptions opt;
  opt.load_labels = false;
  expect_source_equals_whole_read(kitti.string(), opt);
  opt.load_labels = true;
  expect_source_equals_whole_read(kitti.string(), opt);
}

TEST(StreamedKitti, FramesMergeTheClassFilesInTheWholeReadsOrder) {
  ScratchDir d("streamed_kitti");
  write_small_dataset(d);
  KittiLoadOptions opt;
  opt.detector = "sim";
  opt.load_labels = false;
  expect_source_equals_whole_read(d.path.string(), opt);
  const auto source = open_kitti_sequences(d.path.string(), kitti_split(), opt);
  EXPECT_EQ(source->num_frames(0), 5) << "a Cyclist row at frame 4 extends the sequence past the seqmap's 3 frames";
  auto frames = source->frames(0);
  Frame f;
  ASSERT_TRUE(frames->next(f));
  ASSERT_EQ(f.detections.size(), 3u);
  EXPECT_EQ(f.detections[2].raw_label, "Pedestrian") << "Car rows first, then Pedestrian";
}

TEST(StreamedKitti, BadInputAnywhereIsReportedWhenOpening) {
  ScratchDir d("streamed_kitti_bad");
  write_small_dataset(d);
  const std::string bad = (d.path / "detections" / "sim" / "Car" / "b.txt").string();
  std::ofstream(bad, std::ios::app) << "1,2,10,20,110,220,nan,1.5,1.6,4.0,1,1.6,20.0,0.1,0.2\n";
  KittiLoadOptions opt;
  opt.detector = "sim";
  const std::string expected = error_of([&] { load_kitti_dataset(d.path.string(), kitti_split(), opt); });
  EXPECT_NE(expected.find("b.txt:4: field 'score': not finite"), std::string::npos) << expected;
  EXPECT_EQ(error_of([&] { open_kitti_sequences(d.path.string(), kitti_split(), opt); }), expected);
}

TEST(StreamedKitti, TheResultSinkWritesWhatWriteResultsWritesAndOnlyAtCommit) {
  ScratchDir d("streamed_kitti_sink");
  write_small_dataset(d);
  std::vector<SequenceResult> results(2);
  for (int s = 0; s < 2; ++s) {
    results[s].name = s == 0 ? "a" : "b";
    results[s].frames.resize(4 + s);
    for (size_t t = 0; t < results[s].frames.size(); ++t)
      for (int k = 0; k < static_cast<int>(t % 3); ++k) {
        TrackedObject o;
        o.track_id = k + 1;
        o.det.label = k == 0 ? "car" : "pedestrian";
        o.det.box = {10.0 + t, 1.0 * k, -1, 4, 1.6, 1.5, 0.1 * t};
        o.det.score = 0.25 * k + 0.01 * t;
        if (k == 1) o.det.box2d = Box2D{1, 2, 30, 40};
        o.det.alpha = 0.3;
        results[s].frames[t].push_back(o);
      }
  }
  auto format = make_dataset_format("kitti");
  const fs::path whole = d.path / "whole", streamed = d.path / "streamed";
  format->write_results(whole.string(), d.path.string(), results);
  {
    auto sink = format->result_sink(streamed.string(), d.path.string());
    for (const auto& r : results) {
      sink->begin_sequence(r.name);
      for (const auto& f : r.frames) sink->add_frame(f);
      sink->end_sequence();
      EXPECT_FALSE(fs::exists(streamed)) << "results appeared before commit";
    }
    sink->commit();
  }
  for (const char* s : {"a.txt", "b.txt"}) {
    const std::string expect = read_text_file((whole / s).string());
    EXPECT_FALSE(expect.empty());
    EXPECT_EQ(read_text_file((streamed / s).string()), expect) << s;
    const KittiCalib calib = read_kitti_calib((d.path / "calib" / s).string());
    EXPECT_EQ(expect, format_kitti_results(to_kitti_rows(results[s[0] == 'a' ? 0 : 1], calib)));
  }
  {  // abandoned without commit: nothing appears, nothing is left beside OUT
    auto sink = format->result_sink((d.path / "abandoned").string(), d.path.string());
    sink->write(results[0]);
  }
  for (const auto& e : fs::directory_iterator(d.path))
    EXPECT_EQ(e.path().filename().string().find("abandoned"), std::string::npos) << e.path();
}

TEST(StreamedKitti, SequencesAreSelectedByNameInTheDatasetsOrder) {
  ScratchDir d("streamed_kitti_select");
  write_small_dataset(d);
  KittiLoadOptions opt;
  opt.detector = "sim";
  const auto source = open_kitti_sequences(d.path.string(), kitti_split(), opt);
  EXPECT_EQ(select_sequence_indices(*source, {"b", "a"}, "--sequences"), (std::vector<size_t>{0, 1}));
  EXPECT_EQ(error_of([&] { select_sequence_indices(*source, {"a", "zz"}, "--sequences"); }),
            "--sequences: sequence 'zz' is not in the dataset");
}
