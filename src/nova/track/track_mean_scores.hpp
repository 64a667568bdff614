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
#include "nova/data/track_mean_rounding.hpp"  // kTrackMeanScoreStep, rounded_track_mean
#include "nova/data/tracking_result.hpp"

namespace nova {

// Every box of a track (same track id and label) gets the mean of that track's reported scores
// over the sequence, rounded to the nearest multiple of `step` (> 0).
void write_track_mean_scores(SequenceResult& result, double step = kTrackMeanScoreStep);

}  // namespace nova
