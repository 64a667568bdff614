// KITTI protocol on small hand-made label/result files: the image-based ignore rules, the
// neighbouring-class rule, the 25 px rule, the IoU threshold edge, and the whole-protocol
// properties (perfect tracker, no predictions, missing result file).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <string>

#include "nova/core/error.hpp"
#include "nova/eval/kitti_protocol.hpp"

namespace nova {
namespace {
namespace fs = std::filesystem;

// A temporary KITTI-like folder: gt/seqmap.txt, gt/label_02/<seq>.txt, results/<seq>.txt.
struct KittiDirs {
  fs::path root;
  explicit KittiDirs(const std::string& name) {
    root = fs::temp_directory_path() / ("nova_kitti_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "gt" / "label_02");
    fs::create_directories(root / "results");
  }
  ~KittiDirs() { fs::remove_all(root); }
  std::string gt() const { return (root / "gt").string(); }
  std::string results() const { return (root / "results").string(); }
  void write(const fs::path& p, const std::string& text) const {
    std::ofstream(p) << text;
  }
  void seqmap(const std::string& text) const { write(root / "gt" / "seqmap.txt", text); }
  void labels(const std::string& seq, const std::string& text) const { write(root / "gt" / "label_02" / (seq + ".txt"), text); }
  void result(const std::string& seq, const std::string& text) const { write(root / "results" / (seq + ".txt"), text); }
};

struct Row {
  int frame = 0, id = 0;
  std::string type = "Car";
  int trunc = 0, occ = 0;
  double x1 = 300, y1 = 150, x2 = 400, y2 = 250;       // 2D box [px]
  double h = 1.5, w = 1.6, l = 4.0, x = 0, y = 1.5, z = 15, ry = 0;  // camera frame
  double score = 1.0;
  std::string gt() const { return line(false); }
  std::string res() const { return line(true); }
  std::string line(bool with_score) const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d %d %s %d %d 0 %.3f %.3f %.3f %.3f %.4f %.4f %.4f %.4f %.4f %.4f %.4f", frame, id,
                  type.c_str(), trunc, occ, x1, y1, x2, y2, h, w, l, x, y, z, ry);
    std::string s = buf;
    if (with_score) s += " " + std::to_string(score);
    return s + "\n";
  }
};

Row at(int frame, int id, double x, std::string type = "Car") {
  Row r;
  r.frame = frame, r.id = id, r.x = x, r.type = std::move(type);
  return r;
}

// The unfiltered pass for one class.
ClearMotRun first_pass(const KittiDirs& d, const std::string& cls, KittiEvalOptions opt = {}) {
  const KittiEvalData data = load_kitti_eval_data(d.gt(), d.results());
  ClearMotOptions co;
  co.iou_threshold = opt.iou_threshold;
  return ClearMotEvaluator(kitti_class_sequences(data, cls, opt), co).run();
}

TEST(KittiProtocol, PredictionInsideDontCareIsIgnored) {
  KittiDirs d("dontcare");
  d.seqmap("0000 empty 000000 000000\n");
  Row dc = at(0, -1, 0, "DontCare");
  dc.x1 = 600, dc.y1 = 150, dc.x2 = 700, dc.y2 = 250, dc.h = dc.w = dc.l = -1, dc.x = dc.y = dc.z = -1000, dc.ry = -10;
  d.labels("0000", at(0, 0, 0).gt() + dc.gt());
  Row hit = at(0, 1, 0);                       // the GT box itself: TP
  Row inside = at(0, 2, 10);                   // no GT, 2D box fully inside the DontCare box: ignored
  inside.x1 = 610, inside.y1 = 160, inside.x2 = 690, inside.y2 = 240;
  Row half = at(0, 3, -10);                    // exactly 50 % inside: not > 0.5 → FP
  half.x1 = 650, half.y1 = 150, half.x2 = 750, half.y2 = 250;
  Row outside = at(0, 4, 20);                  // elsewhere: FP
  outside.x1 = 100, outside.x2 = 200;
  d.result("0000", hit.res() + inside.res() + half.res() + outside.res());
  const ClearMotRun r = first_pass(d, "car");
  EXPECT_EQ(r.tp, 1);
  EXPECT_EQ(r.fp, 2);
  EXPECT_EQ(r.n_itr, 1);
  EXPECT_EQ(r.n_gt, 1);
}

TEST(KittiProtocol, VanNextToCarIsNeitherHitNorMiss) {
  KittiDirs d("van");
  d.seqmap("0000 empty 000000 000000\n");
  d.labels("0000", at(0, 0, -3).gt() + at(0, 1, 3, "Van").gt());
  // Car on the car (TP), Car on the van (match to an ignored GT), Van typed prediction alone
  // (unmatched neighbouring class → ignored).
  d.result("0000", at(0, 1, -3).res() + at(0, 2, 3).res() + at(0, 3, 12, "Van").res());
  const ClearMotRun r = first_pass(d, "car");
  EXPECT_EQ(r.tp, 2);   // the reference's TP count includes the ignored one
  EXPECT_EQ(r.itp, 1);
  EXPECT_EQ(r.fp, 0);
  EXPECT_EQ(r.fn, 0);
  EXPECT_EQ(r.n_gt, 1);
  EXPECT_EQ(r.n_itr, 1);
  EXPECT_DOUBLE_EQ(r.mota, 1.0);
  // The pedestrian class loads none of these rows.
  const ClearMotRun p = first_pass(d, "pedestrian");
  EXPECT_EQ(p.n_gt + p.n_igt, 0);
  EXPECT_EQ(p.n_tr, 0);
}

TEST(KittiProtocol, ShortUnmatchedPredictionsAreIgnored) {
  KittiDirs d("height");
  d.seqmap("0000 empty 000000 000000\n");
  d.labels("0000", at(0, 0, 0).gt());
  Row tiny_hit = at(0, 1, 0);  // matched: the 25 px rule does not apply
  tiny_hit.y2 = tiny_hit.y1 + 10;
  Row exactly25 = at(0, 2, 10);  // unmatched, height 25 ≤ 25 → ignored
  exactly25.y2 = exactly25.y1 + 25;
  Row taller = at(0, 3, -10);  // unmatched, 25.5 px → FP
  taller.y2 = taller.y1 + 25.5;
  d.result("0000", tiny_hit.res() + exactly25.res() + taller.res());
  const ClearMotRun r = first_pass(d, "car");
  EXPECT_EQ(r.tp, 1);
  EXPECT_EQ(r.n_itr, 1);
  EXPECT_EQ(r.fp, 1);
}

TEST(KittiProtocol, TruncatedAndOccludedGtAreIgnored) {
  KittiDirs d("trunc");
  d.seqmap("0000 empty 000000 000000\n");
  Row t = at(0, 0, -10), o3 = at(0, 1, 0), o2 = at(0, 2, 10);
  t.trunc = 1, o3.occ = 3, o2.occ = 2;
  d.labels("0000", t.gt() + o3.gt() + o2.gt());
  d.result("0000", "");
  const ClearMotRun r = first_pass(d, "car");
  EXPECT_EQ(r.n_gt, 1);  // only the occlusion-2 box counts
  EXPECT_EQ(r.fn, 1);
  EXPECT_EQ(r.ifn, 2);
}

TEST(KittiProtocol, IouExactlyAtTheThresholdMatches) {
  // Same size, ry = 0 (l along camera x), shifted 2.4 m along x: IoU = 1.6 / 6.4 = 0.25.
  KittiCameraBox a{1.5, 1.6, 4.0, 0, 1.5, 15, 0}, b = a;
  b.x = 2.4;
  const double iou = kitti_camera_iou_3d(a, b);
  EXPECT_NEAR(iou, 0.25, 1e-12);
  KittiDirs d("edge");
  d.seqmap("0000 empty 000000 000000\n");
  d.labels("0000", at(0, 0, 0).gt());
  d.result("0000", at(0, 1, 2.4).res());
  KittiEvalOptions opt;
  opt.iou_threshold = iou;
  EXPECT_EQ(first_pass(d, "car", opt).tp, 1);
  opt.iou_threshold = iou + 1e-9;
  const ClearMotRun r = first_pass(d, "car", opt);
  EXPECT_EQ(r.tp, 0);
  EXPECT_EQ(r.fn, 1);
  EXPECT_EQ(r.fp, 1);
}

TEST(KittiProtocol, CameraIouUsesVerticalOverlapAlongY) {
  // Boxes stacked along camera y (down): bottoms at 1.5 and 0.75, height 1.5 → 0.75 overlap.
  KittiCameraBox a{1.5, 1.6, 4.0, 0, 1.5, 15, 0}, b = a;
  b.y = 0.75;
  EXPECT_NEAR(kitti_camera_iou_3d(a, b), 0.75 / 2.25, 1e-12);  // 0.5 volume / (2 − 0.5)
  // A 90° rotation with l and w swapped is the same box.
  KittiCameraBox c = a;
  c.ry = std::numbers::pi / 2, c.l = a.w, c.w = a.l;
  EXPECT_NEAR(kitti_camera_iou_3d(a, c), 1.0, 1e-9);
}

// Three cars over 30 frames, a van and a DontCare region; results = GT with one score.
void write_scene(const KittiDirs& d, bool with_results) {
  d.seqmap("0000 empty 000000 000029\n0001 empty 000000 000004\n");
  std::string gt, res;
  for (int f = 0; f < 30; ++f)
    for (int k = 0; k < 3; ++k) {
      Row r = at(f, k, -8 + 8 * k);
      r.z = 15 + 0.3 * f;
      gt += r.gt();
      r.score = 3.0;
      res += r.res();
    }
  Row van = at(2, 7, 0, "Van");
  van.z = 40;
  gt += van.gt();
  d.labels("0000", gt);
  d.labels("0001", at(0, 0, 0).gt() + at(1, 0, 0).gt());
  if (with_results) {
    d.result("0000", res);
    Row a = at(0, 5, 0), b = at(1, 5, 0);
    a.score = b.score = 3.0;  // the same score everywhere: every sampled threshold keeps everything
    d.result("0001", a.res() + b.res());
  }
}

TEST(KittiProtocol, PerfectTrackerScoresOne) {
  KittiDirs d("perfect");
  write_scene(d, true);
  const auto evs = evaluate_kitti(load_kitti_eval_data(d.gt(), d.results()), {});
  const ClearMotResult& car = evs[0].result;
  EXPECT_EQ(evs[0].cls, "car");
  EXPECT_EQ(car.num_levels, 40);
  EXPECT_NEAR(car.samota, 1.0, 1e-12);
  EXPECT_NEAR(car.amota, 1.0, 1e-12);
  EXPECT_NEAR(car.amotp, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(car.best.mota, 1.0);
  EXPECT_EQ(car.best.ids, 0);
  EXPECT_EQ(car.best.fn, 0);
  EXPECT_EQ(car.best.n_gt, 92);
  ASSERT_EQ(evs[0].per_sequence.size(), 2u);
  EXPECT_DOUBLE_EQ(evs[0].per_sequence[1].best.mota, 1.0);
}

TEST(KittiProtocol, NoPredictionsScoreZeroAndMissingFilesAreNoted) {
  KittiDirs d("empty");
  write_scene(d, false);
  d.result("0000", "");  // 0001 has no file at all
  const KittiEvalData data = load_kitti_eval_data(d.gt(), d.results());
  ASSERT_EQ(data.notes.size(), 1u);
  EXPECT_NE(data.notes[0].find("0001"), std::string::npos);
  const auto evs = evaluate_kitti(data, {});
  EXPECT_DOUBLE_EQ(evs[0].result.samota, 0.0);
  EXPECT_DOUBLE_EQ(evs[0].result.best.mota, 0.0);
  EXPECT_EQ(evs[0].result.best.fn, 92);
  const EvalReport rep = kitti_report(data, evs, ClassSplit({"car", "pedestrian", "cyclist"}, {}, {"car", "cyclist"}, {"pedestrian"}), {});
  ASSERT_EQ(rep.classes.size(), 3u);
  EXPECT_EQ(rep.aggregates.size(), 3u);
  EXPECT_EQ(rep.aggregates[0].name, "Base");
  EXPECT_EQ(rep.sequences.size(), 2u);
}

TEST(KittiProtocol, DriftingTrackMeanIsNotedAndExactMeansDoNotDrift) {
  // One car tracked perfectly for 30 frames. Scored 0.7 in every row, its mean drifts down under
  // the reference's sequential re-averaging and the track is dropped at its own threshold; the
  // note says so and names the fix. Scored 45/64 (what tracker.output_score: track_mean writes),
  // both summations agree. (One constant-score track samples 29 of the 40 recall levels: 72.5 %.)
  for (const double score : {0.7, 0.703125}) {
    KittiDirs d(score == 0.7 ? "drift" : "exact");
    d.seqmap("0000 empty 000000 000029\n");
    std::string gt, res;
    for (int f = 0; f < 30; ++f) {
      gt += at(f, 0, 0).gt();
      Row r = at(f, 5, 0);
      r.score = score;
      res += r.res();
    }
    d.labels("0000", gt);
    d.result("0000", res);
    const KittiEvalData data = load_kitti_eval_data(d.gt(), d.results());
    const auto evs = evaluate_kitti(data, {});
    const auto notes = kitti_summation_notes(data, evs, {});
    if (score == 0.7) {
      EXPECT_NEAR(evs[0].result.samota, 0.0, 1e-12);  // every sampled threshold is the drifting mean
      ASSERT_EQ(notes.size(), 1u);
      EXPECT_NE(notes[0].find("Car: sAMOTA 0.00"), std::string::npos) << notes[0];
      EXPECT_NE(notes[0].find("vs 72.50"), std::string::npos) << notes[0];  // compensated: kept
      EXPECT_NE(notes[0].find("output_score: track_mean"), std::string::npos) << notes[0];
    } else {
      EXPECT_NEAR(evs[0].result.samota, 0.725, 1e-12);
      EXPECT_TRUE(notes.empty()) << notes[0];
    }
  }
}

TEST(KittiProtocol, TrackIdRepeatedInAFrameIsAnError) {
  KittiDirs d("dup");
  d.seqmap("0000 empty 000000 000000\n");
  d.labels("0000", at(0, 0, 0).gt());
  d.result("0000", at(0, 4, 0).res() + at(0, 4, 10).res());
  const KittiEvalData data = load_kitti_eval_data(d.gt(), d.results());
  try {
    kitti_class_sequences(data, "car", {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0000.txt:2: track id 4 occurs twice in frame 0 (also line 1)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nova
