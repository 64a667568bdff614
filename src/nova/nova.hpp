#pragma once
// nova's public C++ API in one include (installed by `cmake --install`, found by
// `find_package(nova)`, linked as nova::api; examples/online_tracker/ is a project to copy):
//   - OnlineTracker: a tracker built from a preset, fed one frame of detections at a time
//     (nova/api/online_tracker.hpp);
//   - the dataset readers and result writers (KITTI, nuScenes, V2X-Seq-SPD, JSON) behind
//     make_dataset_format (nova/data/dataset_format.hpp);
//   - presets and the data model (nova/data/preset.hpp, nova/data/detection.hpp).
#include "nova/api/online_tracker.hpp"
#include "nova/core/error.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/detection.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/tracking_result.hpp"
#include "nova/version.hpp"
