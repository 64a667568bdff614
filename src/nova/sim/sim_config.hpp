#pragma once
// Knobs of the scene simulator (preset section `sim:`) and of the simulated open-vocabulary
// detector (preset section `detector:`). Every number the simulator uses comes from here, so a
// preset fully describes a synthetic dataset; unknown keys are errors.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/preset.hpp"

namespace nova::sim {

enum class MotionKind { Vehicle, Cyclist, Pedestrian };

// A weighted list of free-text labels, e.g. {car: 0.6, sedan: 0.2, vehicle: 0.1, SUV: 0.1}.
using LabelWeights = std::vector<std::pair<std::string, double>>;

// One kind of object the simulator places in scenes.
struct SimClass {
  std::string name;                 // ground-truth class, canonical (e.g. "car", "stroller")
  double weight = 1;                // relative frequency among spawned objects
  MotionKind motion = MotionKind::Vehicle;
  std::array<double, 3> size{4.5, 1.9, 1.6};      // mean l, w, h [m]
  std::array<double, 3> size_std{0.3, 0.1, 0.1};  // [m]
  double speed = 10, speed_std = 2;  // cruise speed [m/s]
  double parked_fraction = 0;        // vehicles parked at the curb / pedestrians standing [0,1]
  LabelWeights labels;               // what the detector calls it (default: its own name)
  std::string kitti_type;            // KITTI label_02 type ("Car", "Van", "DontCare"); "" = none
  std::string v2x_type;              // V2X-Seq-SPD "type" ("Car", "Bus", ...); "" = capitalised name
};

struct SceneConfig {
  int scenes = 10;
  uint64_t seed = 1;
  int frames = 40;                   // per scene
  double frame_rate_hz = 10;
  int objects_min = 40, objects_max = 60;  // objects placed per scene (uniform)
  int lanes_per_direction = 2;
  double lane_width = 3.5;           // [m]
  double sidewalk_width = 3.0;       // [m], beyond a 1 m curb strip where cars park
  double ego_speed_min = 5, ego_speed_max = 14;  // [m/s]
  double ego_stop_and_go_prob = 0.2;
  double intersection_prob = 0.6;    // a crossing road ahead of the ego
  double area_behind = 30, area_ahead = 70;       // spawn window around the ego's path [m]
  double max_range = 70;             // ground truth kept within this BEV range of the sensor [m]
  double sensor_height = 1.73;       // LiDAR above ground [m]
  // Behaviours (probabilities per moving object of the matching kind).
  double turn_prob = 0.3;            // vehicle turns at the intersection
  double lane_change_prob = 0.15;
  double stop_and_go_prob = 0.2;
  double crossing_prob = 0.3;        // pedestrian crosses the road
  // Identity-switch traps per scene.
  int parallel_pairs = 2;            // same-class vehicles side by side in adjacent lanes
  int crossing_pairs = 1;            // pedestrians walking into each other on one line
  double kitti_dontcare_range = 60;  // KITTI writer: objects farther than this → DontCare [m]
  std::vector<SimClass> classes;
};

// One value per class group (the preset's Base / Novel split, Unlisted = in neither list).
template <typename T>
struct PerGroup {
  T base{}, novel{}, unlisted{};
  const T& operator[](ClassGroup g) const {
    return g == ClassGroup::Base ? base : g == ClassGroup::Novel ? novel : unlisted;
  }
};

struct DetectorConfig {
  std::string name = "sim_ov";       // detector name (KITTI/V2X detection folder)
  std::vector<double> range_knots{0, 20, 40, 60, 80};  // [m], knots of the piecewise-linear curves
  // The defaults are the shape of an open-vocabulary detector on LiDAR+camera: recall and
  // precision fall with range; Novel classes are found less often, placed worse and scored lower.
  PerGroup<std::vector<double>> recall{{0.95, 0.92, 0.82, 0.62, 0.40},  // P(detect | fully visible) at each knot
                                       {0.70, 0.60, 0.45, 0.28, 0.15},
                                       {0.60, 0.50, 0.38, 0.22, 0.10}};
  PerGroup<std::vector<double>> center_sigma{{0.08, 0.15, 0.28, 0.45, 0.65},  // σ of centre noise per axis at each knot [m]
                                             {0.20, 0.35, 0.60, 0.90, 1.20},
                                             {0.25, 0.40, 0.70, 1.00, 1.30}};
  PerGroup<double> size_sigma{0.04, 0.10, 0.12};   // relative σ of l, w, h
  PerGroup<double> yaw_sigma{0.05, 0.15, 0.2};     // [rad]
  PerGroup<double> yaw_flip{0.02, 0.10, 0.12};     // P(yaw + π)
  // Score = score_max · sigmoid(N(score_mean, score_std) − score_range_slope · range): lower and
  // compressed (smaller score_max, smaller spread) for Novel classes.
  PerGroup<double> score_mean{1.5, -0.2, -0.4};
  PerGroup<double> score_std{0.8, 0.5, 0.5};
  PerGroup<double> score_max{0.98, 0.6, 0.55};
  double score_range_slope = 0.02;   // [1/m] on the logit
  double min_visible = 0.2;          // objects less visible than this are never detected
  double visibility_power = 1.0;     // recall × visible^power
  PerGroup<double> duplicate_prob{0.02, 0.08, 0.08};
  double duplicate_offset_sigma = 0.5;  // [m] per axis
  double duplicate_score_scale = 0.7;
  double false_positives_per_frame = 2.0;  // Poisson mean
  double fp_range_min = 5, fp_range_max = 60;  // [m]
  double fp_fov_deg = 360;           // FPs placed within ±fov/2 of straight ahead
  double fp_score_mean = -1.0, fp_score_std = 0.6, fp_score_max = 0.6;
  std::vector<std::pair<std::string, double>> fp_classes;  // sim classes FPs look like (sizes, labels)
};

struct SimConfig {
  SceneConfig scene;
  DetectorConfig detector;
};

// Reads `sim:` and `detector:` from a preset; throws nova::Error naming "path: section.key".
SimConfig load_sim_config(const DatasetPreset& preset);
// The settings as `sim:` and `detector:` sections (they parse back to the same settings).
std::string format_sim_config(const SimConfig& config);
// The keys' reference tables (Markdown), for `nova config keys`.
std::string sim_scene_reference();
std::string sim_detector_reference();

// The class table by name; nullptr when absent.
const SimClass* find_class(const SceneConfig& c, const std::string& name);

// Piecewise-linear interpolation of values at knots, clamped outside [knots.front(), knots.back()].
double interpolate(const std::vector<double>& knots, const std::vector<double>& values, double x);

std::string motion_name(MotionKind m);

}  // namespace nova::sim
