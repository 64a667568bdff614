#include "nova/track/track_motion.hpp"

namespace nova {

const KalmanNoise& MotionConfig::noise_for(const std::string& label) const {
  auto it = class_noise.find(label);
  return it == class_noise.end() ? noise : it->second;
}

const char* to_string(MotionModel m) { return m == MotionModel::None ? "none" : "constant_velocity"; }
const char* to_string(ReportedBox b) { return b == ReportedBox::State ? "state" : "detection"; }

void TrackMotion::start(const Track& track) {
  if (!moving()) return;
  if (filters_.size() <= track.slot) filters_.resize(track.slot + 1);
  filters_[track.slot] = KalmanBoxFilter(track.last.box, config_.noise_for(track.label));
}

Box3D TrackMotion::predict(const Track& track) {
  if (!moving()) return track.last.box;
  KalmanBoxFilter& f = filters_[track.slot];
  f.predict();
  return f.box();
}

void TrackMotion::update(const Track& track, const Box3D& observed) {
  if (!moving()) return;
  KalmanBoxFilter& f = filters_[track.slot];
  Box3D z = observed;
  correct_orientation(f.yaw(), z.yaw);
  f.update(z);
}

Box3D TrackMotion::reported_box(const Track& track) const {
  if (!moving()) return track.last.box;
  // A lost track's last detection is stale; the motion state has moved on with the object.
  if (config_.report == ReportedBox::Detection && track.misses == 0) return track.last.box;
  return filters_[track.slot].box();
}

}  // namespace nova
