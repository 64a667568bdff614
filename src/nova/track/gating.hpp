#pragma once
// Gating (docs/design.md §1.5 step 1): which (track, detection) pairs may be scored at all.
// A pair survives when (class gate off, or the labels are equal) and the 3D centre distance
// between the track's predicted box and the detection is within the track class's gate.
// Detections with a non-finite or degenerate box never survive (gate failures are data).
#include <span>

#include "nova/track/pair_scorer.hpp"
#include "nova/track/tracker_config.hpp"

namespace nova {

void compute_gate_mask(std::span<const Track* const> tracks, std::span<const Detection> detections,
                       const TrackerConfig& config, GateMask& mask);

}  // namespace nova
