#include "nova/eval/class_evaluation_stream.hpp"

namespace nova {

ClassEvaluationStream::ClassEvaluationStream(std::string cls, const ClearMotOptions& options, bool hota,
                                             bool per_sequence, const std::string& scratch_dir)
    : opt_(options), hota_(hota), per_sequence_(per_sequence), sweep_(options, scratch_dir) {
  ev_.cls = std::move(cls);
}

void ClassEvaluationStream::add(ClearMotSequence seq) {
  for (const auto& f : seq.frames) ev_.num_predictions += static_cast<long>(f.preds.size());
  ev_.num_predictions += static_cast<long>(seq.unevaluated.size());
  if (hota_) {
    // Before the evaluator runs: it rewrites scores and keeps matched flags.
    const std::vector<HotaFrame> frames = clear_mot_hota_sequence(seq, opt_.iou_threshold);
    hota_sum_.add(frames);
    if (per_sequence_) {
      HotaResult h = compute_hota({frames});
      h.hota_per_alpha.clear();
      h.tp_per_alpha.clear();
      h.fn_per_alpha.clear();
      h.fp_per_alpha.clear();
      ev_.per_sequence_hota.push_back(std::move(h));
    }
  }
  if (per_sequence_) {
    ClearMotResult r = ClearMotEvaluator({seq}, opt_).evaluate();
    r.curve.clear();
    r.curve.shrink_to_fit();
    ev_.per_sequence.push_back(std::move(r));
  }
  sweep_.add(std::move(seq));
}

ClassEvaluation ClassEvaluationStream::finish() {
  if (hota_) ev_.hota = hota_sum_.result();
  ev_.result = sweep_.finish();
  return std::move(ev_);
}

}  // namespace nova
