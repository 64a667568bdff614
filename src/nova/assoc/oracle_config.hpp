#pragma once
// The `oracle:` section: how `--scorer oracle` ties detections to ground-truth identities
// (track/gt_matching.hpp's GtTie), read by a key table (data/config_keys.hpp).
//
//   oracle:
//     match: iou_3d          # iou_3d | centre_distance (default: centre_distance for nuScenes)
//     iou: 0.25              # for iou_3d, in (0, 1]
//     distance: 2.0          # [m] for centre_distance
//     same_class: false      # true: a detection ties only to GT of its own label
#include <string>

#include "nova/data/preset.hpp"
#include "nova/track/gt_matching.hpp"

namespace nova {

// The oracle's defaults for this dataset: labels ignored (a flipped label stays the object);
// IoU ties, except centre distance on nuScenes (as its protocol matches).
GtTie default_oracle_tie(const std::string& dataset);
// Defaults, then the preset's `oracle:` keys. Errors: "path: oracle.key: message".
GtTie parse_oracle_config(const DatasetPreset& preset);
std::string format_oracle_config(const GtTie& tie);  // "oracle:\n  match: ...\n" (the dump)
std::string oracle_config_reference();               // Markdown table of the keys

}  // namespace nova
