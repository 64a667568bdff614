#include "nova/viz/nuscenes_scene.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

#include "nova/core/error.hpp"
#include "nova/data/nuscenes_results.hpp"

namespace nova {
namespace {

// nuScenes ids are strings (tracking_id, instance token); the viewer numbers boxes. Tracking ids
// that are all small non-negative integers (nova track writes them) keep their number; otherwise,
// like GT instance tokens, ids are numbered 1, 2, … in order of first appearance in the scene.
class IdNumbers {
 public:
  IdNumbers(const std::vector<std::vector<NuTrackingBox>>& frames) {
    numeric_ = true;
    for (const auto& f : frames)
      for (const auto& b : f) numeric_ = numeric_ && is_small_number(b.tracking_id);
    for (const auto& f : frames)
      for (const auto& b : f)
        ids_.try_emplace(b.tracking_id, numeric_ ? std::stoi(b.tracking_id) : static_cast<int>(ids_.size()) + 1);
  }
  int operator()(const std::string& id) const { return ids_.at(id); }

 private:
  static bool is_small_number(const std::string& s) {
    // Canonical only ("7", not "007"), so that two ids never share a number.
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos &&
           (s.size() == 1 || s[0] != '0');
  }
  bool numeric_ = false;
  std::unordered_map<std::string, int> ids_;
};

// A global-frame box seen from above: x east → u, y north → v; yaw about +z from +x = from +u.
BevBox nuscenes_bev(int id, const NuTrackingBox& b) {
  BevBox v;
  v.id = id;
  v.type = b.name;
  v.u = b.translation[0];
  v.v = b.translation[1];
  v.length = b.size[1];
  v.width = b.size[0];
  v.heading = b.yaw;
  v.score = b.score < 0 ? 0 : b.score;
  return v;
}

std::string scene_list(const std::vector<NuTrackingScene>& scenes) {
  std::string s;
  for (const auto& sc : scenes) {
    if (s.size() > 120) return s + ", …";
    s += (s.empty() ? "" : ", ") + sc.name;
  }
  return s;
}

std::string format_score(double score) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", score);
  return buf;
}

long count_or_unknown(double count) { return std::isnan(count) ? -1 : static_cast<long>(count); }

}  // namespace

Scene collect_nuscenes_scene(const std::vector<NuTrackingScene>& scenes, const std::string& where,
                             const SceneRequest& req, const NuScenesTrackingConfig& cfg) {
  if (scenes.empty()) throw Error(where + ": the split holds no scenes");
  size_t si = 0;
  if (!req.sequence.empty()) {
    while (si < scenes.size() && scenes[si].name != req.sequence) ++si;
    if (si == scenes.size())
      throw Error(where + ": no scene '" + req.sequence.substr(0, 60) + "' in the split (scenes: " + scene_list(scenes) + ")");
  }
  const NuTrackingScene& s = scenes[si];
  Scene scene;
  scene.protocol = "nuscenes";
  scene.world_frame = true;
  scene.sequence = s.name;
  scene.frame_note = "nuScenes global frame seen from above: u = x (east), v = y (north), metres; frames are the "
                     "scene's samples; boxes as the evaluator keeps and interpolates them; GT numbered by instance";
  scene.sequence_frames = static_cast<int>(s.timestamps.size());
  const auto [first, last] = select_scene_frames(scene, req);

  const IdNumbers gt_ids(s.gt), track_ids(s.pred);
  const bool has_ego = s.ego_translation.size() == s.timestamps.size() && s.ego_yaw.size() == s.timestamps.size();
  std::vector<TrackAppearance> appearances;
  for (int f = 0; f < scene.sequence_frames; ++f)
    for (const auto& b : s.pred[f])
      if (!b.interpolated) appearances.push_back({f, track_ids(b.tracking_id), b.name, b.translation[0], b.translation[1]});
  for (int f = first; f <= last; ++f) {
    SceneFrame& sf = scene.frames[f - first];
    if (has_ego) {
      sf.ego_u = s.ego_translation[f][0];
      sf.ego_v = s.ego_translation[f][1];
      sf.ego_heading = s.ego_yaw[f];
    }
    // Index k of the evaluator's sample lists is box k here, so the match log's indices locate them.
    for (const auto& b : s.gt[f]) sf.gt.push_back(nuscenes_bev(gt_ids(b.tracking_id), b));
    for (const auto& b : s.pred[f]) sf.tracks.push_back(nuscenes_bev(track_ids(b.tracking_id), b));
  }

  for (const std::string& cls : nuscenes_tracking_names()) {
    NuClassMatchLog log;
    const NuClassResult r = evaluate_tracking_class(scenes, cls, cfg, &log);
    SceneClassSummary sum;
    sum.cls = cls;
    sum.threshold = log.threshold;
    sum.best.threshold = log.threshold;
    sum.best.tp = count_or_unknown(r.best.tp);
    sum.best.fp = count_or_unknown(r.best.fp);
    sum.best.fn = count_or_unknown(r.best.fn);
    sum.best.ids = count_or_unknown(r.best.ids);
    sum.best.frag = count_or_unknown(r.best.frag);
    sum.best.mota = r.best.mota;
    if (log.frames.size() == scenes.size()) {
      for (int f = first; f <= last; ++f) {
        SceneFrame& sf = scene.frames[f - first];
        const NuFrameMatches& m = log.frames[si][f];
        for (size_t i = 0; i < m.gt.size(); ++i) {
          BevBox& b = sf.gt[m.gt[i]];
          const NuTrackingBox& nb = s.gt[f][m.gt[i]];
          b.verdict = m.gt_outcome[i] == NuGtOutcome::Missed ? BoxVerdict::Missed : BoxVerdict::Matched;
          if (m.gt_pred[i] >= 0) {
            b.partner = sf.tracks[m.gt_pred[i]].id;
            sf.tracks[m.gt_pred[i]].partner = b.id;
          }
          if (m.gt_outcome[i] != NuGtOutcome::Missed) continue;
          ++sum.fn;
          scene.events.push_back({SceneEventKind::Miss, f, cls, b.id, -1, -1, b.u, b.v,
                                  "miss: GT " + std::to_string(b.id) + " (" + cls +
                                      (nb.interpolated ? ", interpolated" : "") + ")"});
        }
        for (size_t k = 0; k < m.pred.size(); ++k) {
          BevBox& b = sf.tracks[m.pred[k]];
          const NuTrackingBox& nb = s.pred[f][m.pred[k]];
          switch (m.pred_outcome[k]) {
            case NuPredOutcome::Dropped: b.verdict = BoxVerdict::Dropped; break;
            case NuPredOutcome::Matched: b.verdict = BoxVerdict::Matched; break;
            case NuPredOutcome::FalsePositive: b.verdict = BoxVerdict::FalsePositive; break;
          }
          if (m.pred_outcome[k] != NuPredOutcome::FalsePositive) continue;
          ++sum.fp;
          scene.events.push_back({SceneEventKind::FalsePositive, f, cls, -1, b.id, -1, b.u, b.v,
                                  "false positive: track " + std::to_string(b.id) + " (" + cls + ", score " +
                                      format_score(b.score) + (nb.interpolated ? ", interpolated" : "") + ")"});
        }
      }
      for (const NuTrackEvent& e : log.events[si]) {
        if (e.sample < first || e.sample > last) continue;
        const BevBox& b = scene.frames[e.sample - first].gt[e.gt];
        const std::string gt = "GT " + std::to_string(b.id) + " (" + cls + ")";
        const int prev = track_ids(e.previous_track_id);
        if (e.kind == NuTrackEventKind::IdSwitch) {
          ++sum.ids;
          const int now = track_ids(e.track_id);
          scene.events.push_back({SceneEventKind::IdSwitch, e.sample, cls, b.id, now, prev, b.u, b.v,
                                  "ID switch: " + gt + " track " + std::to_string(prev) + " -> " + std::to_string(now)});
        } else {
          // py-motmetrics counts a fragmentation where a tracked object is missed again.
          ++sum.frag;
          scene.events.push_back({SceneEventKind::Fragmentation, e.sample, cls, b.id, -1, prev, b.u, b.v,
                                  "fragmentation: " + gt + " lost by track " + std::to_string(prev) +
                                      " and tracked again later"});
        }
      }
    }
    scene.classes.push_back(std::move(sum));
  }
  // Boxes of a class without GT anywhere keep the verdict NotEvaluated: the devkit evaluates nothing.
  add_class_switches(scene, std::move(appearances), first, last);
  sort_scene_events(scene);
  return scene;
}

}  // namespace nova
