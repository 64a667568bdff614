#pragma once
// PairLog — the CSV of every (track, detection) pair the LM judged on the kinematic prior
// (`nova track --pair-log FILE`; scripts/pair_log_vs_gt.py labels it with ground truth). An
// observer attached to a PriorFusedScorer, so the scorer itself keeps no log:
//
//   nova::PairLog log;
//   fused.set_observer(log.observer());
//   for (seq : sequences) { log.begin_sequence(seq.name); tracker.run(seq); }
//   write_file_atomic(path, nova::PairLog::header() + log.rows());
//
// Columns: sequence,frame,track_id,detection,label,p_prior,p_refiner,vetoed,track_x,track_y,det_x,det_y,
// question,rescued (detection = the column among the frame's scored detections; track_* = the
// prior's predicted centre, det_* = the detection's centre [m]; question = veto for a pair the
// prior accepted, rescue for one it rejected inside the gate; rescued = 1 when that rejection was
// overturned).
#include <string>

#include "nova/assoc/prior_fused_scorer.hpp"

namespace nova {

class PairLog {
 public:
  static const char* header();
  // Rows are tagged with the sequence given last; the observer refers to this PairLog.
  void begin_sequence(std::string name) { sequence_ = std::move(name); }
  RefinedCellObserver observer();
  const std::string& rows() const { return rows_; }

 private:
  std::string sequence_;
  std::string rows_;
};

}  // namespace nova
