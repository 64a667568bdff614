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
  struct Sum {
    double total = 0;
    long count = 0;
  };
  std::map<std::pair<std::string, int>, Sum> sums;
  for (const auto& frame : result.frames)
    for (const auto& obj : frame) {
      Sum& s = sums[{obj.det.label, obj.track_id}];
      s.total += obj.det.score;
      ++s.count;
    }
  std::map<std::pair<std::string, int>, double> mean;
  for (const auto& [key, s] : sums) mean[key] = std::round(s.total / static_cast<double>(s.count) / step) * step;
  for (auto& frame : result.frames)
    for (auto& obj : frame) obj.det.score = mean[{obj.det.label, obj.track_id}];
}

}  // namespace nova
