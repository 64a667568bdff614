#include "eval_options.hpp"

#include <cstdio>
#include <filesystem>

#include "nova/core/error.hpp"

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

void read_kitti_eval_section(const DatasetPreset& preset, KittiEvalOptions& opt) {
  const YAML::Node sec = preset.section("eval");
  if (!sec || sec.IsNull()) return;
  check_known_keys(sec, preset.path, "eval", {"iou_threshold", "min_height_px", "max_truncation", "max_occlusion"});
  read_optional(sec, "iou_threshold", opt.iou_threshold, preset.path, "eval");
  read_optional(sec, "min_height_px", opt.min_height, preset.path, "eval");
  read_optional(sec, "max_truncation", opt.max_truncation, preset.path, "eval");
  read_optional(sec, "max_occlusion", opt.max_occlusion, preset.path, "eval");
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
