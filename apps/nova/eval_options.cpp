#include "eval_options.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>

#include "nova/core/error.hpp"
#include "nova/data/config_keys.hpp"

namespace nova::cli {

DatasetPreset preset_or_default(const std::string& path, const std::string& default_path, const ClassSplit& fallback,
                                const std::string& command) {
  if (std::filesystem::exists(path) || path != default_path) return load_preset(path);
  std::fprintf(stderr, "nova %s: note: %s not found; using the built-in class split\n", command.c_str(), path.c_str());
  DatasetPreset p;
  p.path = "(built-in)";
  p.split = fallback;
  return p;
}

ScoreSummation summation_of(const std::string& v) {
  if (v == "sequential") return ScoreSummation::Sequential;
  if (v == "compensated") return ScoreSummation::Compensated;
  throw Error("--score-sum must be sequential or compensated, not '" + v + "'");
}

namespace {
using E = KittiEvalOptions;

// `eval:` (docs/design.md §3). Table order is the order the keys are read in.
const ConfigKeys<E>& eval_keys() {
  constexpr int kAnyInt = std::numeric_limits<int>::max();
  static const ConfigKeys<E> keys = {
      number_key<E>("iou_threshold", [](E& e) -> double& { return e.iou_threshold; }, -kNoMax, kNoMax,
                    "3D IoU a match needs, all classes, in (0, 1]; `--iou` overrides"),
      number_key<E>("min_height_px", [](E& e) -> double& { return e.min_height; }, -kNoMax, kNoMax,
                    "unmatched predictions with a 2D box this short or shorter are ignored [px]"),
      int_key<E>("max_truncation", [](E& e) -> int& { return e.max_truncation; }, -kAnyInt - 1, kAnyInt,
                 "ground truth with larger truncation is ignored"),
      int_key<E>("max_occlusion", [](E& e) -> int& { return e.max_occlusion; }, -kAnyInt - 1, kAnyInt,
                 "ground truth with larger occlusion is ignored"),
  };
  return keys;
}
}  // namespace

void read_kitti_eval_section(const DatasetPreset& preset, KittiEvalOptions& opt) {
  const YAML::Node sec = preset.section("eval");
  if (!sec || sec.IsNull()) return;
  eval_keys().apply_block(sec, preset.path, "eval", opt);
}

std::string format_kitti_eval_section(const KittiEvalOptions& options) {
  return "eval:\n" + eval_keys().write(options, "  ");
}

std::string kitti_eval_section_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + eval_keys().reference_rows();
}

const ClassSplit& builtin_kitti_split() {
  static const ClassSplit split({"car", "pedestrian", "cyclist"},
                                {{"van", "car"}, {"truck", "car"}, {"tram", "car"}, {"person_sitting", "pedestrian"}},
                                {"car", "cyclist"}, {"pedestrian"});
  return split;
}

const ClassSplit& builtin_v2x_split() {
  static const ClassSplit split({"car", "van", "pedestrian", "motorcyclist", "bus", "truck", "cyclist", "tricyclist"},
                                {{"person_sitting", "pedestrian"}}, {"car", "van", "pedestrian", "motorcyclist"},
                                {"bus", "truck", "cyclist", "tricyclist"});
  return split;
}

}  // namespace nova::cli
