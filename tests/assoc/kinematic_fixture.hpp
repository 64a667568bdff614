#pragma once
// Hand-made scenes for the kinematic-scorer tests: detections and frames from detection_fixture.hpp
// (KITTI-sized boxes), the preset's KITTI affinities, and AB3DMOT-style tracker settings.
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nova/assoc/kinematic_config.hpp"
#include "nova/data/detection.hpp"
#include "nova/track/tracker_config.hpp"
#include "detection_fixture.hpp"  // det(), frame()

namespace nova::testing {

// configs/kitti.yaml's kinematic affinities (p thresholds: car 0.4, pedestrian 0.3, cyclist 0.96).
inline KinematicConfig kitti_like() {
  return parse_kinematic_config(YAML::Load(R"(
distance_scale: 50
classes:
  car: {metric: giou_3d, threshold: -0.2}
  pedestrian: {metric: giou_3d, threshold: -0.4}
  cyclist: {metric: dist_3d, threshold: 2}
)"),
                                "k.yaml");
}

// AB3DMOT-style tracker settings: per class, threshold after assignment, the kinematic scorer's
// motion model (constant velocity, reporting the Kalman state), as its factory sets it.
inline TrackerConfig ab3dmot_tracker() {
  TrackerConfig c;
  c.motion = kitti_like().motion;
  c.class_gate = true;
  c.rule = FeasibilityRule::ThresholdAfter;
  c.defaults.min_hits = 1;
  c.defaults.max_age = 2;
  return c;
}

}  // namespace nova::testing
