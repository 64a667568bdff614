#include "nova/track/track_mean_scores.hpp"

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "nova/core/error.hpp"

namespace nova {

void write_track_mean_scores(SequenceResult& result, double step) {
  if (!(step > 0) || !std::isfinite(step)) throw Error("write_track_mean_scores: step must be > 0");
  // The protocol groups boxes per class file and track id, so a label change would be two tracks.
  struct TrackScores {
    double total = 0;
    long count = 0;
    double mean = 0;
  };
  std::map<std::pair<std::string, int>, TrackScores> tracks;
  for (const auto& frame : result.frames)
    for (const auto& obj : frame) {
      TrackScores& t = tracks[{obj.det.label, obj.track_id}];
      t.total += obj.det.score;
      ++t.count;
    }
  for (auto& [_, t] : tracks) t.mean = rounded_track_mean(t.total, t.count, step);
  for (auto& frame : result.frames)
    for (auto& obj : frame) obj.det.score = tracks[{obj.det.label, obj.track_id}].mean;
}

}  // namespace nova
