#pragma once
// The nuScenes evaluation inputs as `nova eval --protocol nuscenes` and `nova viz --protocol
// nuscenes` take them (--gt DATAROOT, --version, --eval-set, --scenes, --results), so that the
// viewer evaluates exactly the split the evaluator does.
#include <string>
#include <vector>

#include "cli.hpp"
#include "nova/eval/nuscenes_protocol.hpp"

namespace nova::cli {

// --scenes: "@FILE" reads scene names (one or more a line, blank/comma separated); otherwise a
// comma-separated list. Throws nova::Error when it names no scene.
std::vector<std::string> parse_scene_list(const std::string& arg);

// --gt, --version, --eval-set, --scenes and --results of `args`.
NuScenesEvalOptions nuscenes_eval_options(const Args& args);

}  // namespace nova::cli
