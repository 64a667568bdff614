#pragma once
// The one rounding rule of track-mean output scores (`tracker.output_score: track_mean`), shared by
// the whole-sequence rewrite (track/track_mean_scores.hpp, which says why it exists) and the
// streamed sink (data/track_mean_score_sink.hpp), so both write the same bytes.
#include <cmath>

namespace nova {

// The step the means are rounded to: 1/64 prints exactly in the KITTI writer's 6 decimals, and
// n · (a multiple of 1/64 below 2^40) is exact in double for any track length n, so every
// re-averaging gives the same value back.
inline constexpr double kTrackMeanScoreStep = 1.0 / 64.0;

// The mean of `count` scores summing to `total` (summed in frame order), rounded to the nearest
// multiple of `step`.
inline double rounded_track_mean(double total, long count, double step) {
  return std::round(total / static_cast<double>(count) / step) * step;
}

}  // namespace nova
