#include "nova/eval/nuscenes_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "nova/core/error.hpp"
#include "nova/eval/nuscenes_class_passes.hpp"
#include "nova/eval/nuscenes_class_stream.hpp"
#include "nova/eval/numpy_sum.hpp"

namespace nova {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const NuScenesTrackingConfig& tracking_nips_2019_config() {
  static const NuScenesTrackingConfig c = [] {
    NuScenesTrackingConfig k;
    k.class_range = {{"car", 50},        {"truck", 50},      {"bus", 50},    {"trailer", 50},
                     {"pedestrian", 40}, {"motorcycle", 40}, {"bicycle", 40}};
    return k;
  }();
  return c;
}

double devkit_center_distance(const NuVec3& a, const NuVec3& b) {
  const double xx = a[0] * a[0] + a[1] * a[1];
  const double yy = b[0] * b[0] + b[1] * b[1];
  const double dot = a[0] * b[0] + a[1] * b[1];
  double d = -2.0 * dot;
  d += xx;
  d += yy;
  return std::sqrt(std::max(d, 0.0));
}

double numpy_mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  // np.mean: numpy_sum.hpp's summation, divided by n.
  return numpy_sum(v.data(), v.size()) / static_cast<double>(v.size());
}

void average_track_scores(NuTrackingScene& scene) {
  std::unordered_map<std::string, std::vector<double>> scores;
  for (const auto& frame : scene.pred)
    for (const auto& b : frame) scores[b.tracking_id].push_back(b.score);
  std::unordered_map<std::string, double> mean;
  for (const auto& [id, s] : scores) mean[id] = numpy_mean(s);
  for (auto& frame : scene.pred)
    for (auto& b : frame) b.score = mean[b.tracking_id];
}

void interpolate_tracks(std::vector<std::vector<NuTrackingBox>>& frames, const std::vector<std::int64_t>& timestamps) {
  NOVA_ASSERT(frames.size() == timestamps.size());
  struct Track {
    std::vector<std::int64_t> times;
    std::vector<NuTrackingBox> boxes;
  };
  std::vector<Track> tracks;  // in order of first appearance, like a Python dict
  std::unordered_map<std::string, size_t> index;
  for (size_t t = 0; t < frames.size(); ++t)
    for (const auto& b : frames[t]) {
      auto [it, inserted] = index.try_emplace(b.tracking_id, tracks.size());
      if (inserted) tracks.emplace_back();
      tracks[it->second].times.push_back(timestamps[t]);
      tracks[it->second].boxes.push_back(b);
    }
  for (size_t t = 0; t < frames.size(); ++t) {
    const std::int64_t ts = timestamps[t];
    for (const auto& tr : tracks) {
      if (ts < tr.times.front() || ts > tr.times.back()) continue;
      if (std::find(tr.times.begin(), tr.times.end(), ts) != tr.times.end()) continue;
      const size_t right = static_cast<size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), ts) - tr.times.begin());
      const size_t left = right - 1;
      const double r = static_cast<double>(tr.times[right] - ts) / static_cast<double>(tr.times[right] - tr.times[left]);
      const NuTrackingBox& a = tr.boxes[left];
      const NuTrackingBox& b = tr.boxes[right];
      NuTrackingBox box;
      box.tracking_id = b.tracking_id;
      box.name = b.name;
      for (int k = 0; k < 3; ++k) box.translation[k] = (1.0 - r) * a.translation[k] + r * b.translation[k];
      box.score = (1.0 - r) * a.score + r * b.score;
      for (int k = 0; k < 3; ++k) box.size[k] = (1.0 - r) * a.size[k] + r * b.size[k];
      box.yaw = a.yaw + r * std::remainder(b.yaw - a.yaw, 2 * M_PI);
      box.interpolated = true;
      frames[t].push_back(std::move(box));
    }
  }
}

NuClassResult evaluate_tracking_class(const std::vector<NuTrackingScene>& scenes, const std::string& cls,
                                      const NuScenesTrackingConfig& cfg, NuClassMatchLog* best_log) {
  NuClassEvaluationStream stream(cls, cfg);
  for (const auto& s : scenes) stream.add(s);
  NuClassResult res = stream.finish();
  if (best_log) {
    *best_log = NuClassMatchLog{};
    best_log->cls = cls;
    best_log->threshold = kNaN;  // stays so for a class without GT: the devkit evaluates nothing
    if (res.gt_boxes == 0) return res;
    // The best pass again, logged. Without a reached recall level nothing is evaluated: every
    // prediction is dropped (an infinite threshold) and every GT box missed, as the worst values say.
    nuscenes_passes::ClassData data;
    std::string duplicate;  // already thrown by finish() if any
    for (const auto& s : scenes) nuscenes_passes::index_scene(s, cls, cfg, data, duplicate);
    const bool any = res.best_index >= 0 && !std::isnan(res.curve[res.best_index].confidence);
    const double thr = any ? res.curve[res.best_index].confidence : std::numeric_limits<double>::infinity();
    nuscenes_passes::accumulate(data, thr, best_log);
    if (!any) best_log->threshold = kNaN;
  }
  return res;
}

}  // namespace nova
