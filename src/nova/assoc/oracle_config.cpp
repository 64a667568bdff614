#include "nova/assoc/oracle_config.hpp"

#include "nova/data/config_keys.hpp"

namespace nova {
namespace {

const ConfigKeys<GtTie>& oracle_keys() {
  static const ConfigKeys<GtTie> keys = {
      enum_key<GtTie, MatchMetric>("match", [](GtTie& t) -> MatchMetric& { return t.metric; },
                                   {{"iou_3d", MatchMetric::Iou3d}, {"centre_distance", MatchMetric::CentreDistance}},
                                   "how a detection is tied to a GT box (default centre_distance on nuScenes)"),
      number_key<GtTie>("iou", [](GtTie& t) -> double& { return t.min_iou; },
                        NumberRange{.min = 0, .max = 1, .open_min = true}, "least 3D IoU of a tie, for iou_3d"),
      number_key<GtTie>("distance", [](GtTie& t) -> double& { return t.max_distance; },
                        NumberRange{.min = 0, .max = 1e6, .open_min = true, .open_max = true},
                        "largest centre distance of a tie, for centre_distance [m]"),
      bool_key<GtTie>("same_class", [](GtTie& t) -> bool& { return t.same_class; },
                      "tie only to GT of the detection's own label (false: a flipped label stays the object)"),
  };
  return keys;
}

}  // namespace

GtTie default_oracle_tie(const std::string& dataset) {
  GtTie tie;
  tie.same_class = false;
  if (dataset == "nuscenes") tie.metric = MatchMetric::CentreDistance;
  return tie;
}

GtTie parse_oracle_config(const DatasetPreset& preset) {
  GtTie tie = default_oracle_tie(preset.dataset);
  const YAML::Node sec = preset.section("oracle");
  if (!sec || sec.IsNull()) return tie;
  if (!sec.IsMap()) throw Error(preset.path + ": oracle: expected a mapping");
  check_known_keys(sec, preset.path, "oracle", oracle_keys().names());
  oracle_keys().apply(sec, preset.path, "oracle", tie);
  return tie;
}

std::string format_oracle_config(const GtTie& tie) { return "oracle:\n" + oracle_keys().write(tie, "  "); }

std::string oracle_config_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" +
         oracle_keys().reference_rows("", default_oracle_tie("kitti"));
}

}  // namespace nova
