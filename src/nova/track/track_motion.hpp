#pragma once
// TrackMotion — the one owner of the tracks' motion in the tracker loop (docs/design.md §2): a
// constant-velocity Kalman filter per track (kalman_box_filter.hpp) that predicts each live track's
// box before gating (Track::predicted, which every scorer reads), is updated with each match, and
// gives the box written for a track. Scorers never keep motion state of their own: the kinematic
// scorer's `kinematic:` section (noise, report) configures this model when that scorer runs
// (assoc/scorer_registry.cpp), a `tracker:` section's `motion:`/`report:` otherwise.
#include <map>
#include <string>
#include <vector>

#include "nova/core/box3d.hpp"
#include "nova/track/kalman_box_filter.hpp"
#include "nova/track/track.hpp"

namespace nova {

enum class MotionModel {
  None,              // Track::predicted = the last matched box (NOVA release)
  ConstantVelocity,  // Track::predicted = CV Kalman prediction (kalman_box_filter.hpp)
};
// The box written for a reported track.
enum class ReportedBox {
  Detection,  // the last matched detection's box (a lost track: the motion prediction, if any)
  State,      // the Kalman posterior when matched, its prediction when lost (AB3DMOT)
};

struct MotionConfig {
  MotionModel model = MotionModel::None;
  ReportedBox report = ReportedBox::Detection;  // State needs ConstantVelocity
  KalmanNoise noise;                            // the filters' diagonals
  std::map<std::string, KalmanNoise> class_noise;  // per class (by the label at birth), else `noise`
  const KalmanNoise& noise_for(const std::string& label) const;
};

const char* to_string(MotionModel m);
const char* to_string(ReportedBox b);

class TrackMotion {
 public:
  explicit TrackMotion(MotionConfig config) : config_(std::move(config)) {}

  const MotionConfig& config() const { return config_; }
  void clear() { filters_.clear(); }
  // A new track (its slot, birth box and class set): a filter at rest at the birth box.
  void start(const Track& track);
  // This frame's box for gating and scoring: the filter's prediction, or the last box.
  Box3D predict(const Track& track);
  // A match: the filter takes the detection's box (after AB3DMOT's orientation correction).
  void update(const Track& track, const Box3D& observed);
  // The box written for the track this frame (MotionConfig::report).
  Box3D reported_box(const Track& track) const;
  // The track's filter; only with ConstantVelocity.
  const KalmanBoxFilter& filter(const Track& track) const { return filters_[track.slot]; }

 private:
  bool moving() const { return config_.model == MotionModel::ConstantVelocity; }
  MotionConfig config_;
  std::vector<KalmanBoxFilter> filters_;  // by Track::slot
};

}  // namespace nova
