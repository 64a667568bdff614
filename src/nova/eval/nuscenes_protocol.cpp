#include "nova/eval/nuscenes_protocol.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "nova/core/error.hpp"
#include "nova/data/nuscenes_box.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_format.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "nova/eval/nuscenes_splits.hpp"

namespace nova {
namespace fs = std::filesystem;

namespace {

struct RackBox {
  NuVec3 translation, size;
  NuQuat rotation;
};

// The devkit's filter_eval_boxes for one sample: distance, points (GT only), bike racks.
template <typename Box, typename PointsFn>
std::vector<Box> filter_sample(std::vector<Box> boxes, const NuVec3& ego, const std::vector<RackBox>& racks,
                               const NuScenesTrackingConfig& cfg, PointsFn num_points, NuScenesBoxCounts& counts) {
  counts.total += static_cast<long>(boxes.size());
  std::vector<Box> kept;
  for (auto& b : boxes) {
    const double dx = b.translation[0] - ego[0], dy = b.translation[1] - ego[1];
    const double dist = std::sqrt(dx * dx + dy * dy);  // ego_translation[:2] norm
    if (dist < cfg.class_range.at(b.name)) kept.push_back(std::move(b));
  }
  counts.after_distance += static_cast<long>(kept.size());
  std::vector<Box> with_points;
  for (auto& b : kept)
    if (num_points(b) != 0) with_points.push_back(std::move(b));
  counts.after_points += static_cast<long>(with_points.size());
  std::vector<Box> out;
  for (auto& b : with_points) {
    bool in_rack = false;
    if (b.name == "bicycle" || b.name == "motorcycle")
      for (const auto& r : racks) in_rack = in_rack || point_in_nuscenes_box(b.translation, r.translation, r.size, r.rotation);
    if (!in_rack) out.push_back(std::move(b));
  }
  counts.after_bike_racks += static_cast<long>(out.size());
  return out;
}

struct GtBox {
  NuTrackingBox box;
  int num_pts = 0;  // lidar + radar points
};

}  // namespace

std::vector<NuTrackingScene> load_nuscenes_tracking_scenes(const NuScenesEvalOptions& o, const NuScenesTrackingConfig& cfg,
                                                           NuScenesEvalResult* info) {
  check_nuscenes_split_version(o.eval_set, o.version);
  const NuScenesDatabase db = read_nuscenes_database(o.dataroot, o.version);
  // "all" (nova's addition, e.g. for simulated sets): every scene of the database.
  std::vector<std::string> split_scenes = o.scenes;
  if (split_scenes.empty() && o.eval_set == "all")
    for (const auto& s : db.scene) split_scenes.push_back(s.name);
  if (split_scenes.empty()) split_scenes = nuscenes_split_scenes(o.eval_set);
  const std::string vdir = (fs::path(o.dataroot) / o.version).string();
  const NuScenesIndex index(db, vdir);
  if (o.results_path.empty()) throw Error("nuScenes evaluation: no results file given");
  const NuScenesResults sub = read_nuscenes_tracking(o.results_path);

  // The split's samples, and the submission must hold exactly those.
  std::vector<const NuScenesScene*> scenes;
  std::unordered_map<std::string, std::string> scene_of_sample;
  for (const auto& name : split_scenes) {
    const NuScenesScene* s = index.find_scene_by_name(name);
    if (!s) throw Error(vdir + "/scene.json: no scene named '" + name + "' (split " + o.eval_set + ")");
    scenes.push_back(s);
    for (const auto& tok : index.scene_samples(*s)) scene_of_sample[tok] = name;
  }
  for (const auto& [tok, boxes] : sub.results)
    if (!scene_of_sample.count(tok))
      throw Error(o.results_path + ": results." + tok + ": sample is not in split '" + o.eval_set + "' of " + vdir);
  for (const auto* s : scenes)
    for (const auto& tok : index.scene_samples(*s))
      if (!sub.results.count(tok))
        throw Error(o.results_path + ": results: sample '" + tok + "' of scene '" + s->name + "' is missing");

  NuScenesEvalResult local;
  NuScenesEvalResult& res = info ? *info : local;
  std::vector<NuTrackingScene> out;
  for (const auto* s : scenes) {
    NuTrackingScene ts;
    ts.name = s->name;
    res.scene_names.push_back(s->name);
    for (const auto& tok : index.scene_samples(*s)) {
      ++res.num_samples;
      ts.timestamps.push_back(index.sample(tok).timestamp);
      const NuScenesEgoPose& pose = index.lidar_top_pose(tok);
      const NuVec3& ego = pose.translation;
      ts.ego_translation.push_back(pose.translation);
      ts.ego_yaw.push_back(quaternion_yaw(pose.rotation));
      std::vector<RackBox> racks;
      std::vector<GtBox> gt;
      for (int ai : index.sample_annotations(tok)) {
        const NuScenesSampleAnnotation& a = db.sample_annotation[ai];
        const std::string& category = index.annotation_category(a);
        if (category == "static_object.bicycle_rack") racks.push_back({a.translation, a.size, a.rotation});
        const std::string name = nuscenes_tracking_name(category);
        if (name.empty()) continue;
        GtBox g;
        g.box.tracking_id = a.instance_token;
        g.box.name = name;
        g.box.translation = a.translation;
        g.box.score = -1;
        g.box.size = a.size;
        g.box.yaw = quaternion_yaw(a.rotation);
        g.num_pts = a.num_lidar_pts + a.num_radar_pts;
        gt.push_back(std::move(g));
      }
      struct GtView {
        std::string name;
        NuVec3 translation;
        GtBox g;
      };
      std::vector<GtView> gv;
      for (auto& g : gt) gv.push_back({g.box.name, g.box.translation, std::move(g)});
      gv = filter_sample(std::move(gv), ego, racks, cfg, [](const GtView& v) { return v.g.num_pts; }, res.gt_counts);
      std::vector<NuTrackingBox> gt_frame;
      for (auto& v : gv) gt_frame.push_back(std::move(v.g.box));
      ts.gt.push_back(std::move(gt_frame));

      std::vector<NuTrackingBox> pred;
      for (const NuScenesBox& b : sub.results.at(tok)) {
        NuTrackingBox p;
        p.tracking_id = b.tracking_id;
        p.name = b.name;
        p.translation = b.translation;
        p.score = b.score;
        p.size = b.size;
        p.yaw = quaternion_yaw(b.rotation);
        pred.push_back(std::move(p));
      }
      // Predictions carry no point count (−1), so the points filter never drops them.
      pred = filter_sample(std::move(pred), ego, racks, cfg, [](const NuTrackingBox&) { return -1; }, res.pred_counts);
      ts.pred.push_back(std::move(pred));
    }
    average_track_scores(ts);  // before interpolation, as the devkit does
    interpolate_tracks(ts.gt, ts.timestamps);
    interpolate_tracks(ts.pred, ts.timestamps);
    out.push_back(std::move(ts));
  }
  return out;
}

NuScenesEvalResult evaluate_nuscenes(const NuScenesEvalOptions& o, const NuScenesTrackingConfig& cfg) {
  NuScenesEvalResult res;
  const std::vector<NuTrackingScene> scenes = load_nuscenes_tracking_scenes(o, cfg, &res);
  for (const auto& name : nuscenes_tracking_names()) res.classes.push_back(evaluate_tracking_class(scenes, name, cfg));
  if (o.per_scene)
    for (const auto& s : scenes) {
      std::vector<NuClassResult> rows;
      for (const auto& name : nuscenes_tracking_names()) {
        NuClassResult c = evaluate_tracking_class({s}, name, cfg);
        if (c.gt_boxes > 0) rows.push_back(std::move(c));
      }
      res.per_scene.emplace_back(s.name, std::move(rows));
    }
  return res;
}

namespace {

MetricRow class_row(const NuClassResult& c) {
  const NuThresholdMetrics& b = c.best;
  MetricRow r;
  r.name = c.name;
  auto add = [&](const char* n, double v, MetricKind k) { r.metrics.push_back({n, v, k}); };
  // The devkit's label_metrics order (TRACKING_METRICS); "gt" is averaged over classes there.
  add("AMOTA", c.amota, MetricKind::Ratio);
  add("AMOTP", c.amotp, MetricKind::Value);
  add("RECALL", b.recall, MetricKind::Ratio);
  add("MOTAR", b.motar, MetricKind::Ratio);
  add("GT", b.gt, MetricKind::Value);
  add("MOTA", b.mota, MetricKind::Ratio);
  add("MOTP", b.motp, MetricKind::Value);
  add("MT", b.mt, MetricKind::Count);
  add("ML", b.ml, MetricKind::Count);
  add("FAF", b.faf, MetricKind::Value);
  add("TP", b.tp, MetricKind::Count);
  add("FP", b.fp, MetricKind::Count);
  add("FN", b.fn, MetricKind::Count);
  add("IDS", b.ids, MetricKind::Count);
  add("FRAG", b.frag, MetricKind::Count);
  add("TID", b.tid, MetricKind::Value);
  add("LGD", b.lgd, MetricKind::Value);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool has = c.gt_boxes > 0;
  add("HOTA", has ? c.hota.hota : nan, MetricKind::Ratio);
  add("DetA", has ? c.hota.deta : nan, MetricKind::Ratio);
  add("AssA", has ? c.hota.assa : nan, MetricKind::Ratio);
  add("LocA", has ? c.hota.loca : nan, MetricKind::Ratio);
  return r;
}

}  // namespace

EvalReport nuscenes_report(const NuScenesEvalResult& result, const ClassSplit& split) {
  EvalReport rep;
  rep.protocol = "nuscenes";
  rep.settings = {{"config", "tracking_nips_2019"},
                  {"dist_th_tp", "2.0 m (BEV centre distance)"},
                  {"recall_levels", "linspace(0.1, 1, 40)"},
                  {"hota_similarity", "max(0, 1 - d / 2 m)"},
                  {"scenes", std::to_string(result.scene_names.size())},
                  {"samples", std::to_string(result.num_samples)}};
  for (const auto& c : result.classes) rep.classes.push_back(class_row(c));
  rep.aggregates = split_aggregates(rep.classes, split);
  for (const auto& [scene, rows] : result.per_scene) {
    SequenceRows sr;
    sr.sequence = scene;
    for (const auto& c : rows) sr.rows.push_back(class_row(c));
    rep.sequences.push_back(std::move(sr));
  }
  for (const auto& c : result.classes) {
    if (c.gt_boxes == 0) continue;
    MetricCurve curve;
    curve.row = c.name;
    curve.x_name = "recall";
    std::vector<double> motar, mota, motp;
    for (auto it = c.curve.rbegin(); it != c.curve.rend(); ++it) {  // ascending recall
      curve.x.push_back(it->recall_hypo);
      motar.push_back(it->motar);
      mota.push_back(it->mota);
      motp.push_back(it->motp);
    }
    curve.series = {{"MOTAR", motar}, {"MOTA", mota}, {"MOTP", motp}};
    rep.curves.push_back(std::move(curve));
  }
  const auto& g = result.gt_counts;
  const auto& p = result.pred_counts;
  rep.notes.push_back("GT boxes: " + std::to_string(g.total) + " → distance " + std::to_string(g.after_distance) +
                      " → points " + std::to_string(g.after_points) + " → bike racks " + std::to_string(g.after_bike_racks));
  rep.notes.push_back("predicted boxes: " + std::to_string(p.total) + " → distance " + std::to_string(p.after_distance) +
                      " → bike racks " + std::to_string(p.after_bike_racks));
  if (p.total == 0) rep.notes.push_back("the submission holds no box: every class with GT scores its worst values");
  return rep;
}

}  // namespace nova
