#pragma once
// The CLEAR-MOT protocol (clear_mot.hpp) over sequences handed in one at a time, for evaluations
// whose memory must not grow with the data (issue 14). Equal to ClearMotEvaluator::evaluate on
// all of them, to the bit: every pass of one sequence depends only on that sequence (its own
// track means and matched-ever flags) and the pass's threshold, and the totals are summed in
// sequence order either way. What is global is the thresholds, taken from the unfiltered pass's
// TP scores over all sequences, and the best-MOTA threshold, known only after the whole sweep.
// So:
//   add(sequence)  runs the sequence's unfiltered pass, keeps its TP scores as (score, count)
//                  runs and spills the sequence's state to a scratch file (IoU kept only where a
//                  match is possible);
//   finish()       sweeps every threshold sequence by sequence from that spill, spilling again,
//                  then runs the best-MOTA pass from the second spill.
// In memory: one sequence, one entry per distinct TP score, one total per threshold.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nova/data/scratch_file.hpp"
#include "nova/eval/clear_mot.hpp"
#include "nova/eval/score_runs.hpp"

namespace nova {

class ClearMotStream {
 public:
  // `scratch_dir`: where the spill lives (empty: the system temporary folder).
  explicit ClearMotStream(ClearMotOptions options = {}, const std::string& scratch_dir = "");
  void add(ClearMotSequence sequence);
  // After the last add(); once.
  ClearMotResult finish();

 private:
  ClearMotOptions opt_;
  std::string scratch_dir_;
  std::unique_ptr<ScratchFile> spill_;
  long sequences_ = 0;
  ClearMotPassTotals first_;
  DescendingScoreRuns tp_scores_;  // TP scores of the unfiltered pass
  std::vector<double> scratch_scores_;
};

}  // namespace nova
