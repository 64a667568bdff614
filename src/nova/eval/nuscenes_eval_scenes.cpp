#include "nova/eval/nuscenes_eval_scenes.hpp"

#include <cmath>
#include <filesystem>
#include <unordered_set>

#include "nova/core/error.hpp"
#include "nova/data/nuscenes_box.hpp"
#include "nova/data/nuscenes_format.hpp"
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

NuScenesEvalScenes::NuScenesEvalScenes(const NuScenesEvalOptions& o, const NuScenesTrackingConfig& cfg)
    : opt_(o), cfg_(cfg), vdir_((fs::path(o.dataroot) / o.version).string()) {
  check_nuscenes_split_version(o.eval_set, o.version);
  db_ = std::make_unique<NuScenesDatabase>(
      read_nuscenes_database(o.dataroot, o.version, {"scene", "sample", "instance", "category", "calibrated_sensor", "sensor"}));
  scan_nuscenes_sample_annotations(o.dataroot, o.version,
                                   [&](std::size_t record, const JsonSpan& span, const NuScenesSampleAnnotation& a) {
                                     auto& runs = annotations_[a.sample_token];
                                     if (!runs.empty() && runs.back().first_record + runs.back().count == record) {
                                       ++runs.back().count;
                                       runs.back().span.length = span.offset + span.length - runs.back().span.offset;
                                     } else {
                                       runs.push_back({record, 1, span});
                                     }
                                   });
  index_ = std::make_unique<NuScenesIndex>(*db_, vdir_);
  // The LIDAR_TOP key frame of each sample (channel via calibrated_sensor → sensor), then its pose.
  std::unordered_map<std::string, std::string> pose_token_of_sample;
  scan_nuscenes_sample_data(o.dataroot, o.version, [&](const NuScenesSampleData& sd) {
    if (!sd.is_key_frame) return;
    const auto& cs = index_->calibrated_sensor(sd.calibrated_sensor_token);
    if (index_->sensor(cs.sensor_token).channel == "LIDAR_TOP") pose_token_of_sample[sd.sample_token] = sd.ego_pose_token;
  });
  std::unordered_map<std::string, NuScenesEgoPose> pose_by_token;
  {
    std::unordered_set<std::string> wanted;
    for (const auto& [sample, pose] : pose_token_of_sample) wanted.insert(pose);
    std::size_t record = 0;
    scan_nuscenes_ego_poses(o.dataroot, o.version, [&](const NuScenesEgoPose& p) {
      // Only the poses used are kept (a full release has one per sample_data record, not per sample).
      if (wanted.count(p.token) && !pose_by_token.emplace(p.token, p).second)
        throw Error(vdir_ + "/ego_pose.json: record " + std::to_string(record) + ": duplicate token '" + p.token + "'");
      ++record;
    });
  }

  // "all" (nova's addition, e.g. for simulated sets): every scene of the database.
  std::vector<std::string> split_scenes = o.scenes;
  if (split_scenes.empty() && o.eval_set == "all")
    for (const auto& s : db_->scene) split_scenes.push_back(s.name);
  if (split_scenes.empty()) split_scenes = nuscenes_split_scenes(o.eval_set);
  if (o.results_path.empty()) throw Error("nuScenes evaluation: no results file given");
  submission_ = std::make_unique<NuScenesResultIndex>(o.results_path, NuScenesResultKind::Tracking);

  // The split's samples, and the submission must hold exactly those.
  std::unordered_set<std::string> split_samples;
  for (const auto& name : split_scenes) {
    const NuScenesScene* s = index_->find_scene_by_name(name);
    if (!s) throw Error(vdir_ + "/scene.json: no scene named '" + name + "' (split " + o.eval_set + ")");
    scenes_.push_back(s);
    for (const auto& tok : index_->scene_samples(*s)) split_samples.insert(tok);
  }
  const std::string* stray = nullptr;  // the first by token order, as a sorted reader would find it
  for (const auto& [tok, span] : submission_->samples())
    if (!split_samples.count(tok) && (!stray || tok < *stray)) stray = &tok;
  if (stray) throw Error(o.results_path + ": results." + *stray + ": sample is not in split '" + o.eval_set + "' of " + vdir_);
  for (const auto* s : scenes_)
    for (const auto& tok : index_->scene_samples(*s)) {
      if (!submission_->has(tok))
        throw Error(o.results_path + ": results: sample '" + tok + "' of scene '" + s->name + "' is missing");
      auto pose = pose_token_of_sample.find(tok);
      if (pose == pose_token_of_sample.end())
        throw Error(vdir_ + "/sample_data.json: sample '" + tok + "' has no LIDAR_TOP key frame");
      auto p = pose_by_token.find(pose->second);
      if (p == pose_by_token.end()) throw Error(vdir_ + "/ego_pose.json: no record with token '" + pose->second + "'");
      lidar_pose_.emplace(tok, p->second);
    }
  // Annotations of samples outside the split are never read again.
  for (auto it = annotations_.begin(); it != annotations_.end();)
    it = split_samples.count(it->first) ? std::next(it) : annotations_.erase(it);
}

NuTrackingScene NuScenesEvalScenes::scene(std::size_t i, NuScenesEvalResult& res) const {
  const NuScenesScene* s = scenes_.at(i);
  const NuScenesTrackingConfig& cfg = cfg_;
  NuTrackingScene ts;
  ts.name = s->name;
  res.scene_names.push_back(s->name);
  for (const auto& tok : index_->scene_samples(*s)) {
    ++res.num_samples;
    ts.timestamps.push_back(index_->sample(tok).timestamp);
    const NuScenesEgoPose& pose = lidar_pose_.at(tok);
    const NuVec3& ego = pose.translation;
    ts.ego_translation.push_back(pose.translation);
    ts.ego_yaw.push_back(quaternion_yaw(pose.rotation));
    std::vector<RackBox> racks;
    std::vector<GtBox> gt;
    std::vector<NuScenesSampleAnnotation> annotations;
    if (auto runs = annotations_.find(tok); runs != annotations_.end())
      for (const AnnotationRun& run : runs->second) {
        auto part = read_nuscenes_sample_annotations(opt_.dataroot, opt_.version, run.first_record, run.count, run.span);
        if (annotations.empty()) annotations = std::move(part);
        else annotations.insert(annotations.end(), part.begin(), part.end());
      }
    for (const NuScenesSampleAnnotation& a : annotations) {
      const std::string& category = index_->annotation_category(a);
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
    for (const NuScenesBox& b : submission_->boxes(tok)) {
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
  return ts;
}

}  // namespace nova
