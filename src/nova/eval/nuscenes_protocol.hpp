#pragma once
// The nuScenes tracking protocol end to end, as the devkit's TrackingEval does it:
//   GT: sample_annotations of the split's samples mapped to the 7 tracking classes
//       (instance token = track id); predictions: a tracking submission (validated on reading);
//   the submission must hold exactly the split's sample tokens;
//   filters, GT and predictions alike, in this order: ego xy-distance (LIDAR_TOP ego pose) <
//       class range; GT with lidar + radar points == 0 dropped; bicycles / motorcycles whose
//       centre lies in a static_object.bicycle_rack box dropped;
//   prediction scores → per-track means (per scene), then GT and predicted tracks interpolated;
//   then nuscenes_tracking.hpp per class, plus HOTA (similarity max(0, 1 − d / 2 m)).
// Unlike the devkit, a submission without any box is evaluated (every class scores its worst).
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/eval/nuscenes_tracking.hpp"
#include "nova/eval/report.hpp"

namespace nova {

struct NuScenesEvalOptions {
  std::string dataroot;             // folder holding <version>/
  std::string version = "v1.0-mini";
  std::string eval_set = "mini_val";  // a devkit split, or "all" = every scene of the database
  std::vector<std::string> scenes;  // explicit scene names; empty = the built-in list of eval_set
  std::string results_path;         // tracking submission JSON
  bool per_scene = true;            // also evaluate every scene on its own (report breakdown)
                                    // `nova eval` sets it only when a report file shows it
};

struct NuScenesBoxCounts {
  long total = 0, after_distance = 0, after_points = 0, after_bike_racks = 0;
};

struct NuScenesEvalResult {
  std::vector<NuClassResult> classes;  // the 7 tracking classes, sorted by name
  std::vector<std::string> scene_names;
  long num_samples = 0;
  NuScenesBoxCounts gt_counts, pred_counts;
  // Per scene: the classes with GT in that scene, evaluated on that scene alone (their curves and
  // per-α HOTA vectors left empty: a report row does not show them).
  std::vector<std::pair<std::string, std::vector<NuClassResult>>> per_scene;
};

// Throws nova::Error (file and field named) on a bad database, submission or split. Memory: one
// scene's boxes, the tables' small records and one byte span per annotation and sample.
NuScenesEvalResult evaluate_nuscenes(const NuScenesEvalOptions& options,
                                     const NuScenesTrackingConfig& config = tracking_nips_2019_config());

// Every scene ready for evaluate_tracking_class (filtered, scores averaged, interpolated), held
// at once (nova viz). evaluate_nuscenes builds the same scenes one at a time
// (nuscenes_eval_scenes.hpp) and evaluates them as a stream (nuscenes_class_stream.hpp).
std::vector<NuTrackingScene> load_nuscenes_tracking_scenes(const NuScenesEvalOptions& options,
                                                           const NuScenesTrackingConfig& config,
                                                           NuScenesEvalResult* counts = nullptr);

// Per-class rows (devkit metric order, then HOTA columns), Base/Novel/All aggregates from the
// split (counts summed, the rest averaged over classes where finite, as the devkit averages).
EvalReport nuscenes_report(const NuScenesEvalResult& result, const ClassSplit& split);

}  // namespace nova
