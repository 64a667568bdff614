#pragma once
// evaluate_class_sequences (clear_mot_hota.hpp) with the sequences handed in one at a time, for
// evaluations whose memory must not grow with the data (issue 14): HOTA summed per sequence
// (HotaAccumulator), each sequence evaluated on its own when asked, and the sweep over all of
// them by ClearMotStream. Equal to evaluate_class_sequences to the bit, except that per-sequence
// results keep only what a report row shows: their curves and per-α HOTA vectors are left empty.
#include <string>

#include "nova/eval/clear_mot_hota.hpp"
#include "nova/eval/clear_mot_stream.hpp"

namespace nova {

class ClassEvaluationStream {
 public:
  ClassEvaluationStream(std::string cls, const ClearMotOptions& options, bool hota, bool per_sequence,
                        const std::string& scratch_dir = "");
  void add(ClearMotSequence sequence);
  // After the last add(); once.
  ClassEvaluation finish();

 private:
  ClassEvaluation ev_;
  ClearMotOptions opt_;
  bool hota_, per_sequence_;
  HotaAccumulator hota_sum_;
  ClearMotStream sweep_;
};

}  // namespace nova
