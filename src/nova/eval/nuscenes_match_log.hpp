#pragma once
// What the best-MOTA pass of the nuScenes tracking evaluator (nuscenes_tracking.hpp) decided for
// one class, box by box and event by event, for viewers that show *why* a number is what it is
// (nova viz --protocol nuscenes). Filled only on request (evaluate_tracking_class with a log);
// recording never changes a number.
#include <string>
#include <vector>

namespace nova {

enum class NuGtOutcome : char {
  Matched,   // a MATCH event (a true positive)
  Switched,  // a SWITCH event: matched, but to another hypothesis than before (an IDS, not a TP)
  Missed,    // a MISS event (a false negative)
};

enum class NuPredOutcome : char {
  Dropped,        // its track-mean score is below the pass's threshold: not evaluated
  Matched,        // matched in a MATCH or SWITCH event
  FalsePositive,  // kept but unmatched
};

// One sample of one scene; indices point into NuTrackingScene::gt[sample] / ::pred[sample], which
// hold every class's boxes (interpolated ones included). Only the logged class's boxes appear.
struct NuFrameMatches {
  std::vector<int> gt;              // the class's GT boxes
  std::vector<NuGtOutcome> gt_outcome;  // [gt]
  std::vector<int> gt_pred;         // [gt] → index into ::pred[sample] of its match, −1 = none
  std::vector<int> pred;            // the class's predicted boxes
  std::vector<NuPredOutcome> pred_outcome;  // [pred]
};

enum class NuTrackEventKind : char { IdSwitch, Fragmentation };

// One IDS (the SWITCH event's sample) or FRAG (the sample where a tracked object is first missed
// again, as py-motmetrics counts tracked → missed transitions between the first and last match).
struct NuTrackEvent {
  NuTrackEventKind kind = NuTrackEventKind::IdSwitch;
  int sample = 0;               // index into the scene's samples
  int gt = -1;                  // index into ::gt[sample]
  std::string track_id;         // IDS: the hypothesis now; FRAG: ""
  std::string previous_track_id;  // the hypothesis the object was last matched to
};

struct NuClassMatchLog {
  std::string cls;
  double threshold = 0;  // the pass's track-mean score threshold (NaN: no recall level reached, nothing kept)
  std::vector<std::vector<NuFrameMatches>> frames;  // [scene][sample]
  std::vector<std::vector<NuTrackEvent>> events;    // [scene], ordered by sample
};

}  // namespace nova
