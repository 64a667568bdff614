// nova viz's scene: the events collected from the KITTI evaluator's own best-MOTA pass, and the
// HTML viewer / SVG frames written from them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <sstream>
#include <string>
#include <tuple>

#include "nova/core/error.hpp"
#include "nova/viz/scene_events.hpp"
#include "nova/viz/scene_viewer.hpp"
#include "scratch_dir.hpp"

namespace nova {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// "frame id type 0 0 alpha x1 y1 x2 y2 h w l x y z ry [score]", a 100 px tall image box (never
// ignored as too small), camera frame: x right, z forward.
std::string row(int frame, int id, const std::string& type, double x, double z, bool with_score) {
  std::ostringstream s;
  s << frame << " " << id << " " << type << " 0 0 0 300 150 400 250 1.5 1.6 4.0 " << x << " 1.5 " << z << " 0";
  if (with_score) s << " 1";
  return s.str() + "\n";
}

using Ev = std::tuple<SceneEventKind, int, int, int, int>;  // kind, frame, gt id, track id, previous track id

std::vector<Ev> events_of(const Scene& s) {
  std::vector<Ev> out;
  for (const auto& e : s.events) out.emplace_back(e.kind, e.frame, e.gt_id, e.track_id, e.previous_track_id);
  return out;
}

// A six-frame sequence: car GT 1 at z = 10 m over frames 0..4, tracked by track 1 (frames 0–2)
// and track 2 (frame 3), then lost at frame 4; track 9 at frame 1 where there is no car.
struct TinyKitti {
  testing::ScratchDir dir{"scene_viewer"};
  KittiEvalData data;
  TinyKitti() {
    std::filesystem::create_directories(dir.path / "gt" / "label_02");
    std::filesystem::create_directories(dir.path / "res");
    dir.write("gt/seqmap.txt", "0000 empty 000000 000005\n");
    std::string gt, res;
    for (int f = 0; f <= 4; ++f) gt += row(f, 1, "Car", 0, 10, false);
    gt += row(2, 5, "Truck", 8, 25, false);  // no evaluated class loads trucks
    for (int f = 0; f <= 2; ++f) res += row(f, 1, "Car", 0.1, 10, true);
    res += row(3, 2, "Car", 0.1, 10, true);   // the ID switch
    res += row(1, 9, "Car", -10, 30, true);   // the false positive
    dir.write("gt/label_02/0000.txt", gt);
    dir.write("res/0000.txt", res);
    data = load_kitti_eval_data((dir.path / "gt").string(), (dir.path / "res").string());
  }
};

TEST(SceneEvents, PlantedIdSwitchFalsePositiveAndMissAreExactlyTheEvents) {
  TinyKitti t;
  const Scene s = collect_kitti_scene(t.data, {}, {});
  EXPECT_EQ(s.sequence, "0000");
  ASSERT_EQ(s.frames.size(), 6u);  // the seqmap's frames 0..5, as the evaluator allocates them
  // The reference counts a switch as a fragmentation too, unless the next appearance is missed:
  // frame 4 misses, so the switch at frame 3 is an IDS alone.
  const std::vector<Ev> expected = {{SceneEventKind::FalsePositive, 1, -1, 9, -1},
                                    {SceneEventKind::IdSwitch, 3, 1, 2, 1},
                                    {SceneEventKind::Miss, 4, 1, -1, -1}};
  EXPECT_EQ(events_of(s), expected);
  // The events are the evaluator's own counts at its best-MOTA threshold.
  ASSERT_EQ(s.classes.size(), 3u);
  const SceneClassSummary& car = s.classes[0];
  EXPECT_EQ(car.cls, "car");
  EXPECT_EQ(car.best.ids, 1);
  EXPECT_EQ(car.best.fp, 1);
  EXPECT_EQ(car.best.fn, 1);
  EXPECT_EQ(car.best.frag, 0);
  EXPECT_EQ(car.ids, car.best.ids);
  EXPECT_EQ(car.fp, car.best.fp);
  EXPECT_EQ(car.fn, car.best.fn);
  // Verdicts and partners on the boxes.
  ASSERT_EQ(s.frames[1].tracks.size(), 2u);
  EXPECT_EQ(s.frames[1].tracks[0].verdict, BoxVerdict::Matched);
  EXPECT_EQ(s.frames[1].tracks[0].partner, 1);
  EXPECT_EQ(s.frames[1].tracks[1].verdict, BoxVerdict::FalsePositive);
  ASSERT_EQ(s.frames[2].gt.size(), 2u);
  EXPECT_EQ(s.frames[2].gt[0].partner, 1);
  EXPECT_EQ(s.frames[2].gt[1].verdict, BoxVerdict::NotEvaluated);  // the truck
  EXPECT_EQ(s.frames[4].gt[0].verdict, BoxVerdict::Missed);
  // BEV: camera x → u, z → v.
  EXPECT_DOUBLE_EQ(s.frames[1].tracks[1].u, -10);
  EXPECT_DOUBLE_EQ(s.frames[1].tracks[1].v, 30);
  EXPECT_DOUBLE_EQ(s.events[0].v, 30);  // the FP callout points at the FP box
}

TEST(SceneEvents, FragmentationAfterAMissAndClassSwitch) {
  testing::ScratchDir dir("scene_frag");
  std::filesystem::create_directories(dir.path / "gt" / "label_02");
  std::filesystem::create_directories(dir.path / "res");
  dir.write("gt/seqmap.txt", "0000 empty 000000 000003\n");
  std::string gt, res;
  for (int f = 0; f <= 3; ++f) gt += row(f, 1, "Car", 0, 10, false);
  res += row(0, 1, "Car", 0, 10, true);
  res += row(2, 1, "Car", 0, 10, true);
  res += row(3, 1, "Car", 0, 10, true);
  res += row(3, 4, "Pedestrian", 20, 40, true);
  res += row(2, 4, "Car", 20, 40, true);  // track 4: car at frame 2, pedestrian at frame 3
  dir.write("gt/label_02/0000.txt", gt);
  dir.write("res/0000.txt", res);
  const KittiEvalData data = load_kitti_eval_data((dir.path / "gt").string(), (dir.path / "res").string());
  const Scene s = collect_kitti_scene(data, {}, {});
  const std::vector<Ev> expected = {{SceneEventKind::Miss, 1, 1, -1, -1},
                                    {SceneEventKind::Fragmentation, 2, 1, 1, -1},
                                    {SceneEventKind::FalsePositive, 2, -1, 4, -1},
                                    {SceneEventKind::FalsePositive, 3, -1, 4, -1},
                                    {SceneEventKind::ClassSwitch, 3, -1, 4, -1}};
  EXPECT_EQ(events_of(s), expected);
  EXPECT_EQ(s.classes[0].best.frag, 1);
}

TEST(SceneEvents, FramesAndSequenceAreChecked) {
  TinyKitti t;
  SceneRequest r;
  r.first_frame = 2, r.last_frame = 4;
  const Scene s = collect_kitti_scene(t.data, {}, r);
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.frames.front().frame, 2);
  EXPECT_EQ(s.events.size(), 2u);  // the FP at frame 1 is not shown
  EXPECT_EQ(s.classes[0].fp, 0);
  EXPECT_EQ(s.classes[0].best.fp, 1);  // the protocol's count stays the whole sequence's
  r.last_frame = 6;
  EXPECT_THROW(collect_kitti_scene(t.data, {}, r), Error);
  SceneRequest bad;
  bad.sequence = "0042";
  try {
    collect_kitti_scene(t.data, {}, bad);
    FAIL() << "unknown sequence accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seqmap.txt: no sequence '0042' (sequences: 0000)"), std::string::npos) << e.what();
  }
}

TEST(SceneViewer, HtmlIsSelfContainedAndEmbedsTheScene) {
  TinyKitti t;
  const Scene s = collect_kitti_scene(t.data, {}, {});
  const std::string html = render_scene_html(s);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "http://"), 0u);
  EXPECT_EQ(count(html, "https://"), 0u);
  EXPECT_EQ(count(html, " src="), 0u);  // no external script or image
  EXPECT_EQ(count(html, "<link"), 0u);  // no external style sheet
  EXPECT_EQ(count(html, "@DATA@"), 0u);
  const std::string open = "<script type=\"application/json\" id=\"nova-data\">";
  const size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const size_t b = html.find("</script>", a);
  const auto j = nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(j["sequence"], "0000");
  EXPECT_EQ(j["frames"].size(), 6u);
  EXPECT_EQ(j["frames"][1]["tr"].size(), 2u);
  ASSERT_EQ(j["events"].size(), 3u);
  EXPECT_EQ(j["events"][1]["k"], "ids");
  EXPECT_EQ(j["events"][1]["f"], 3);
  EXPECT_EQ(j["events"][1]["t"], "ID switch: GT 1 (car) track 1 -> 2");
  EXPECT_EQ(j["colours"]["gt"], gt_box_colour());
  EXPECT_EQ(j["colours"]["palette"].size(), track_palette().size());
}

TEST(SceneViewer, JsonCannotCloseItsScriptElement) {
  Scene s;
  s.protocol = "kitti";
  s.sequence = "x</script><script>alert(1)</script>";
  s.frames.resize(1);
  const std::string html = render_scene_html(s);
  EXPECT_EQ(count(html, "</script>"), 2u);  // the page's own two
  EXPECT_NE(html.find("x\\u003c/script\\u003e"), std::string::npos);
}

TEST(SceneViewer, SvgHasOneElementPerBoxAndACalloutPerEvent) {
  TinyKitti t;
  const Scene s = collect_kitti_scene(t.data, {}, {});
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const std::string svg = render_frame_svg(s, i);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_EQ(count(svg, "<path class=\"gt "), s.frames[i].gt.size()) << "frame " << i;
    EXPECT_EQ(count(svg, "<path class=\"track "), s.frames[i].tracks.size()) << "frame " << i;
    size_t events = 0;
    for (const auto& e : s.events) events += e.frame == s.frames[i].frame;
    EXPECT_EQ(count(svg, "<circle class=\"event "), events) << "frame " << i;
  }
  const std::string f1 = render_frame_svg(s, 1);
  EXPECT_NE(f1.find("stroke=\"" + track_colour(9) + "\""), std::string::npos);
  EXPECT_NE(f1.find("<circle class=\"event fp\""), std::string::npos);
  EXPECT_EQ(frame_svg_name(s, 3), "frames/0000_000003.svg");
  const auto files = scene_viewer_files(s);
  ASSERT_EQ(files.size(), 7u);
  EXPECT_EQ(files[0].first, "index.html");
  EXPECT_EQ(files[6].first, "frames/0000_000005.svg");
}

TEST(SceneViewer, PaletteStaysAwayFromGtAndEventColours) {
  auto rgb = [](const std::string& c) {
    return std::array<int, 3>{std::stoi(c.substr(1, 2), nullptr, 16), std::stoi(c.substr(3, 2), nullptr, 16),
                              std::stoi(c.substr(5, 2), nullptr, 16)};
  };
  std::vector<std::string> fixed = {gt_box_colour()};
  for (auto k : {SceneEventKind::IdSwitch, SceneEventKind::Fragmentation, SceneEventKind::FalsePositive,
                 SceneEventKind::Miss, SceneEventKind::ClassSwitch})
    fixed.push_back(event_colour(k));
  // The browser test counts pixels within ±12 per channel: no two colours may be that close.
  for (const auto& p : track_palette())
    for (const auto& f : fixed) {
      const auto a = rgb(p), b = rgb(f);
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a[k] - b[k]));
      EXPECT_GT(d, 24) << p << " vs " << f;
    }
}

TEST(SceneEvents, KeepsOnlySequencesWithResults) {
  testing::ScratchDir dir("scene_keep");
  std::filesystem::create_directories(dir.path / "gt" / "label_02");
  std::filesystem::create_directories(dir.path / "res");
  dir.write("gt/seqmap.txt", "0000 empty 000000 000002\n0001 empty 000000 000002\n");
  dir.write("gt/label_02/0000.txt", row(0, 1, "Car", 0, 10, false));
  dir.write("gt/label_02/0001.txt", row(0, 1, "Car", 0, 10, false));
  dir.write("res/0001.txt", row(0, 3, "Car", 0, 10, true));
  KittiEvalData data = load_kitti_eval_data((dir.path / "gt").string(), (dir.path / "res").string());
  KittiEvalData copy = data;
  EXPECT_THROW(keep_sequences_with_results(copy, "0000"), Error);
  EXPECT_NE(keep_sequences_with_results(data, "").find("no result file for 0000"), std::string::npos);
  ASSERT_EQ(data.sequences.size(), 1u);
  EXPECT_EQ(collect_kitti_scene(data, {}, {}).sequence, "0001");
}

}  // namespace
}  // namespace nova
