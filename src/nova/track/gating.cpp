#include "nova/track/gating.hpp"

#include "nova/core/iou.hpp"

namespace nova {

void compute_gate_mask(std::span<const Track* const> tracks, std::span<const Detection> detections,
                       const TrackerConfig& config, GateMask& mask) {
  mask.rows = static_cast<int>(tracks.size());
  mask.cols = static_cast<int>(detections.size());
  mask.allowed.assign(tracks.size() * detections.size(), 0);
  for (std::size_t r = 0; r < tracks.size(); ++r) {
    const Track& t = *tracks[r];
    const auto& gate = config.for_class(t.label).gate;
    if (!is_valid_box(t.predicted)) continue;
    for (std::size_t c = 0; c < detections.size(); ++c) {
      const Detection& d = detections[c];
      if (!config.may_match(t.label, d.label)) continue;
      if (!is_valid_box(d.box)) continue;
      if (gate && centre_distance_3d(t.predicted, d.box) > *gate) continue;
      mask.allowed[r * detections.size() + c] = 1;
    }
  }
}

}  // namespace nova
