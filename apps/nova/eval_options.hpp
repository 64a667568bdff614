#pragma once
// Evaluation settings shared by `nova eval` (eval_kitti.cpp) and `nova viz` (cmd_viz.cpp), so that
// the viewer's matching is the evaluator's under the same preset and flags.
#include <string>

#include "cli.hpp"
#include "nova/data/preset.hpp"
#include "nova/eval/kitti_protocol.hpp"

namespace nova::cli {

// The preset at `path` (--config); the built-in `fallback` split when `path` is the default and
// absent (a run from outside the source tree), with a note on stderr naming `command`.
DatasetPreset preset_or_default(const std::string& path, const std::string& default_path, const ClassSplit& fallback,
                                const std::string& command);

// --score-sum: "sequential" or "compensated".
ScoreSummation summation_of(const std::string& value);

// The preset's optional `eval:` section (docs/design.md §3: unknown keys are errors).
void read_kitti_eval_section(const DatasetPreset& preset, KittiEvalOptions& options);
// The options' `eval:` keys as a preset section (it reads back to the same options).
std::string format_kitti_eval_section(const KittiEvalOptions& options);
// The keys' reference table (Markdown), for `nova config keys`.
std::string kitti_eval_section_reference();

// The KITTI / V2X-Seq-SPD classes and Base/Novel splits when no preset is found.
const ClassSplit& builtin_kitti_split();
const ClassSplit& builtin_v2x_split();

}  // namespace nova::cli
