#pragma once
// One nuScenes scene as `nova viz --protocol nuscenes` shows it: the boxes the devkit's tracking
// evaluation keeps (class range around the ego, GT with points, no bike-rack bicycles; holes
// filled by its interpolation), in the global frame seen from above (u = x east, v = y north;
// each sample centred on its LIDAR_TOP ego pose, so tails are in the world frame), with the
// verdicts and events of the evaluator's OWN best-MOTA pass per class (NuClassMatchLog).
// Frames are sample indices within the scene (2 Hz keyframes).
#include <string>
#include <vector>

#include "nova/eval/nuscenes_tracking.hpp"
#include "nova/viz/scene_events.hpp"

namespace nova {

// Runs evaluate_tracking_class with a match log for every tracking class over all `scenes` (as
// `nova eval --protocol nuscenes` evaluates them) and collects the requested scene (by name;
// empty = the first) and samples. `where` names the data in errors (unknown scene).
Scene collect_nuscenes_scene(const std::vector<NuTrackingScene>& scenes, const std::string& where,
                             const SceneRequest& request,
                             const NuScenesTrackingConfig& config = tracking_nips_2019_config());

}  // namespace nova
