#pragma once
// What one pass of the CLEAR-MOT evaluator (clear_mot.hpp) decided, box by box and event by
// event, for viewers that show *why* a number is what it is (nova viz). Filled only on request
// (ClearMotEvaluator::run / evaluate with a log); recording never changes a number.
#include <vector>

namespace nova {

enum class GtOutcome : char {
  Matched,  // a true positive
  Missed,   // a false negative
  Ignored,  // ignored ground truth (matched or not: neither TP nor FN)
};

enum class PredOutcome : char {
  Dropped,         // its track's mean score is below the pass's threshold: not evaluated
  Matched,         // a true positive
  MatchedIgnored,  // matched an ignored ground-truth box: neither TP nor FP
  FalsePositive,
  Ignored,  // unmatched but ignorable (DontCare region, too small, neighbouring class)
};

struct ClearMotFrameMatches {
  std::vector<GtOutcome> gt;      // [gt], as in ClearMotFrame::gt
  std::vector<int> gt_pred;       // [gt] → index into ClearMotFrame::preds of its match, −1 = none
  std::vector<PredOutcome> pred;  // [pred], as in ClearMotFrame::preds
};

enum class TrajectoryEventKind : char { IdSwitch, Fragmentation };

// One IDS or FRAG exactly where the reference's per-trajectory loop counts it.
struct TrajectoryEvent {
  TrajectoryEventKind kind = TrajectoryEventKind::IdSwitch;
  int frame = 0;                 // index into ClearMotSequence::frames
  int gt_track_id = 0;
  int track_id = -1;             // the tracker id matched at this frame
  int previous_track_id = -1;    // the tracker id the trajectory had before (IDS), −1 when unknown
};

struct ClearMotMatchLog {
  double threshold = 0;                                  // the pass's track-mean score threshold
  std::vector<std::vector<ClearMotFrameMatches>> frames;  // [sequence][frame]
  std::vector<std::vector<TrajectoryEvent>> events;      // [sequence], ordered by frame then kind
};

}  // namespace nova
