#pragma once
// Track-mean output scores (ours; `tracker.output_score: track_mean`).
//
// The KITTI / AB3DMOT protocol ranks whole tracks: it replaces every box's score by its track's
// mean before sweeping thresholds (docs/design.md §1.6). The reference re-averages those means on every
// threshold pass, in plain float summation (Python <= 3.11), so a mean can drift down by an ulp or
// more and drop its own track at the threshold taken from it. Tracker outputs that rank tracks
// identically then score differently: on the shared train sequences, scaling every kinematic score
// by 1 + 1e-12·u moved car sAMOTA between 86.45 and 87.52 and pedestrian between 2.37 and 44.52
// (docs/experiments/lm_tracking.md). Writing each track's mean, rounded to a dyadic step, into every row of
// the track makes the re-averaging exact, so the protocol sees what the tracker ranked, on any
// Python. This is an offline rewrite of a finished sequence: an online consumer wants
// `output_score: frame`, the score each frame reported.
#include "nova/data/tracking_result.hpp"

namespace nova {

// The step the means are rounded to: 1/64 prints exactly in the KITTI writer's 6 decimals, and
// n · (a multiple of 1/64 below 2^40) is exact in double for any track length n, so every
// re-averaging gives the same value back.
inline constexpr double kTrackMeanScoreStep = 1.0 / 64.0;

// Every box of a track (same track id and label) gets the mean of that track's reported scores
// over the sequence, rounded to the nearest multiple of `step` (> 0).
void write_track_mean_scores(SequenceResult& result, double step = kTrackMeanScoreStep);

}  // namespace nova
