#pragma once
// Settings of the kinematic (AB3DMOT-style) scorer, parsed from a preset's `kinematic:` section:
//
//   kinematic:
//     distance_scale: 50          # [m] p = 1 − d / scale for distance metrics (clipped to [0, 1])
//     report: state               # box of a matched track: Kalman state (AB3DMOT) or detection
//     noise: {p0: [10 x 10 values], q: [10 values], r: [7 values]}   # Kalman diagonals (optional)
//     default: {metric: giou_3d, threshold: -0.2}
//     classes:
//       car:        {metric: giou_3d, threshold: -0.2}   # GIoU3D ≥ −0.2
//       pedestrian: {metric: giou_3d, threshold: -0.4}
//       cyclist:    {metric: dist_3d, threshold: 2}      # centre distance ≤ 2 m
//       pedestrian: {metric: dist_bev, threshold: 1.5,   # bird's-eye-view centre distance [m]
//                    noise: {q: [...]}}                   # this class's Kalman diagonals
//     tracker: {...}              # overrides of the `tracker:` section for this scorer
//
// Affinity → p_yes (monotone, so Hungarian on 1 − p is Hungarian on the affinity):
//   giou_3d: p = (g + 1) / 2   iou_3d: p = iou   dist_3d, dist_bev: p = 1 − d / distance_scale.
// The class threshold is mapped the same way and reported through PairScorer::yes_threshold.
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "nova/track/track_motion.hpp"
#include "nova/track/tracker_config.hpp"

namespace nova {

enum class AffinityMetric { GIoU3D, IoU3D, Distance3D, DistanceBev };

struct ClassAffinity {
  AffinityMetric metric = AffinityMetric::GIoU3D;
  double threshold = -0.2;  // in the metric's own units (GIoU, IoU, or metres for distances)
};

struct KinematicConfig {
  double distance_scale = 50.0;  // [m]
  // The motion model this scorer's affinities are measured from: constant velocity always, with
  // the section's `noise:` (per class: classes.X.noise) and `report:` (state = AB3DMOT: the Kalman
  // posterior of a matched track; detection: its detection; a lost track: the prediction either
  // way). The tracker owns and runs it (track/track_motion.hpp); the scorer only reads
  // Track::predicted.
  MotionConfig motion{MotionModel::ConstantVelocity, ReportedBox::State, {}, {}};
  ClassAffinity defaults;
  std::map<std::string, ClassAffinity> classes;

  const ClassAffinity& for_class(const std::string& label) const;
  double to_p(AffinityMetric m, double affinity) const;   // affinity → p_yes
  double threshold_p(const std::string& label) const;      // class threshold as p_yes
};

// Parses the section without its `tracker:` sub-block (see apply_tracker_config for that).
KinematicConfig parse_kinematic_config(const YAML::Node& node, const std::string& path,
                                       const std::string& where = "kinematic");
// The effective settings as a `kinematic:` section (it parses back to the same settings).
std::string format_kinematic_config(const KinematicConfig& c);
// The keys' reference table (Markdown), for `nova config keys`.
std::string kinematic_config_reference();
const char* to_string(AffinityMetric m);

}  // namespace nova
