// nova viz on nuScenes: the scene collected from the nuScenes evaluator's own best-MOTA pass
// (planted switch, miss, false positive, fragmentation), in the world frame around a moving ego.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "nova/core/error.hpp"
#include "nova/viz/nuscenes_scene.hpp"
#include "nova/viz/scene_viewer.hpp"

namespace nova {
namespace {

NuTrackingBox box(const std::string& id, double x, double y, double score) {
  NuTrackingBox b;
  b.tracking_id = id;
  b.name = "car";
  b.translation = {x, y, 0};
  b.size = {2, 4.5, 1.6};
  b.score = score;
  return b;
}

// Two cars driving east in front of an ego at (1000 + 5t, 2000). Car A is tracked by "1", then
// by "2" from sample 3 (an ID switch); car B is tracked, missed at sample 2 and tracked again (a
// fragmentation at the miss); track "9" is clutter.
std::vector<NuTrackingScene> planted() {
  NuTrackingScene s;
  s.name = "scene-a";
  for (int t = 0; t < 6; ++t) {
    s.timestamps.push_back(500000LL * t);
    s.ego_translation.push_back({1000.0 + 5 * t, 2000, 0});
    s.ego_yaw.push_back(0);
    const double x = 1010.0 + 5 * t;
    s.gt.push_back({box("instA", x, 2000, -1), box("instB", x, 2010, -1)});
    std::vector<NuTrackingBox> p = {box(t < 3 ? "1" : "2", x + 0.2, 2000, 0.9)};
    if (t != 2) p.push_back(box("5", x, 2010.3, 0.8));
    if (t == 4) p.push_back(box("9", x, 1980, 0.85));
    s.pred.push_back(p);
  }
  return {s};
}

TEST(NuScenesScene, EventsAreTheEvaluatorsOwn) {
  const Scene sc = collect_nuscenes_scene(planted(), "db", {});
  EXPECT_TRUE(sc.world_frame);
  ASSERT_EQ(sc.frames.size(), 6u);
  EXPECT_DOUBLE_EQ(sc.frames[3].ego_u, 1015);
  EXPECT_DOUBLE_EQ(sc.frames[3].ego_v, 2000);
  const auto car = std::find_if(sc.classes.begin(), sc.classes.end(), [](const auto& c) { return c.cls == "car"; });
  ASSERT_NE(car, sc.classes.end());
  EXPECT_EQ(car->ids, car->best.ids);
  EXPECT_EQ(car->fp, car->best.fp);
  EXPECT_EQ(car->fn, car->best.fn);
  EXPECT_EQ(car->frag, car->best.frag);
  int ids = 0, frag = 0, fp = 0, miss = 0;
  for (const auto& e : sc.events) {
    if (e.kind == SceneEventKind::IdSwitch) {
      ++ids;
      EXPECT_EQ(e.frame, 3);
      EXPECT_EQ(e.previous_track_id, 1);
      EXPECT_EQ(e.track_id, 2);
      EXPECT_DOUBLE_EQ(e.u, 1025);  // at GT A, in global coordinates
    }
    if (e.kind == SceneEventKind::Fragmentation) {
      ++frag;
      EXPECT_EQ(e.frame, 2);
    }
    if (e.kind == SceneEventKind::FalsePositive) {
      ++fp;
      EXPECT_EQ(e.track_id, 9);
    }
    if (e.kind == SceneEventKind::Miss) {
      ++miss;
      EXPECT_EQ(e.frame, 2);
    }
  }
  EXPECT_EQ(ids, 1);
  EXPECT_EQ(frag, 1);
  EXPECT_EQ(fp, 1);
  EXPECT_EQ(miss, 1);
  EXPECT_EQ(car->best.ids, 1);
  // Classes without GT: the devkit leaves their counts undefined.
  const auto bus = std::find_if(sc.classes.begin(), sc.classes.end(), [](const auto& c) { return c.cls == "bus"; });
  EXPECT_EQ(bus->best.fp, -1);
  const std::string json = scene_json(sc);
  EXPECT_NE(json.find("\"world\":true"), std::string::npos);
  EXPECT_NE(json.find("\"ego\":[1015.00,2000.00,0.000]"), std::string::npos);
  EXPECT_NE(json.find("\"fp\":null"), std::string::npos);
  // The SVG window follows the ego: the ego box is drawn at the same pixels in every frame.
  auto ego_path = [&](size_t i) {
    const std::string svg = render_frame_svg(sc, i);
    const size_t at = svg.find("class=\"ego\" d=\"");
    return svg.substr(at, svg.find('"', at + 15) - at);
  };
  EXPECT_EQ(ego_path(0), ego_path(5));
}

TEST(NuScenesScene, SceneAndFramesAreChecked) {
  EXPECT_THROW(collect_nuscenes_scene(planted(), "db", {"scene-b", -1, -1}), Error);
  EXPECT_THROW(collect_nuscenes_scene(planted(), "db", {"", 2, 6}), Error);
  EXPECT_EQ(collect_nuscenes_scene(planted(), "db", {"scene-a", 2, 3}).frames.size(), 2u);
}

}  // namespace
}  // namespace nova
