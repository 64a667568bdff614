#include "nova/eval/clear_mot_hota.hpp"

#include <algorithm>
#include <unordered_map>

#include "nova/eval/clear_mot_assignment.hpp"

namespace nova {

std::vector<HotaFrame> clear_mot_hota_sequence(const ClearMotSequence& seq, double iou_threshold) {
  const double max_match_cost = 1.0 - iou_threshold;
  std::unordered_map<int, int> gt_ids, pred_ids;  // original id → dense id
  auto dense = [](std::unordered_map<int, int>& m, int id) { return m.emplace(id, static_cast<int>(m.size())).first->second; };
  std::vector<HotaFrame> frames;
  frames.reserve(seq.frames.size());
  for (const auto& fr : seq.frames) {
    const int n_g = static_cast<int>(fr.gt.size()), n_t = static_cast<int>(fr.preds.size());
    std::vector<double> cost(fr.iou.size(), 1e9);
    for (size_t i = 0; i < cost.size(); ++i)
      if (1.0 - fr.iou[i] <= max_match_cost) cost[i] = 1.0 - fr.iou[i];
    const std::vector<int> col = min_cost_assignment(cost, n_g, n_t);
    std::vector<int> gt_of_pred(n_t, -1);
    for (int i = 0; i < n_g; ++i)
      if (col[i] >= 0 && cost[static_cast<size_t>(i) * n_t + col[i]] < 1e9) gt_of_pred[col[i]] = i;
    std::vector<int> keep_gt, keep_pred;
    for (int i = 0; i < n_g; ++i)
      if (!fr.gt[i].ignored) keep_gt.push_back(i);
    for (int k = 0; k < n_t; ++k) {
      const int g = gt_of_pred[k];
      if (g >= 0 ? fr.gt[g].ignored : fr.preds[k].ignorable) continue;
      keep_pred.push_back(k);
    }
    HotaFrame h;
    for (int i : keep_gt) h.gt_ids.push_back(dense(gt_ids, fr.gt[i].track_id));
    for (int k : keep_pred) h.pred_ids.push_back(dense(pred_ids, fr.preds[k].track_id));
    h.similarity.reserve(keep_gt.size() * keep_pred.size());
    for (int i : keep_gt)
      for (int k : keep_pred) h.similarity.push_back(std::clamp(fr.iou[static_cast<size_t>(i) * n_t + k], 0.0, 1.0));
    frames.push_back(std::move(h));
  }
  return frames;
}

std::vector<std::vector<HotaFrame>> clear_mot_hota_frames(const std::vector<ClearMotSequence>& sequences,
                                                          double iou_threshold) {
  std::vector<std::vector<HotaFrame>> out;
  for (const auto& seq : sequences) out.push_back(clear_mot_hota_sequence(seq, iou_threshold));
  return out;
}

ClassEvaluation evaluate_class_sequences(std::string cls, std::vector<ClearMotSequence> seqs,
                                         const ClearMotOptions& copt, bool hota, bool per_sequence) {
  ClassEvaluation ev;
  ev.cls = std::move(cls);
  for (const auto& s : seqs) {
    for (const auto& f : s.frames) ev.num_predictions += static_cast<long>(f.preds.size());
    ev.num_predictions += static_cast<long>(s.unevaluated.size());
  }
  if (hota) {
    // Before the evaluator runs: it rewrites scores and keeps matched flags.
    const auto frames = clear_mot_hota_frames(seqs, copt.iou_threshold);
    ev.hota = compute_hota(frames);
    if (per_sequence)
      for (const auto& f : frames) ev.per_sequence_hota.push_back(compute_hota({f}));
  }
  if (per_sequence)
    for (const auto& s : seqs) ev.per_sequence.push_back(ClearMotEvaluator({s}, copt).evaluate());
  ev.result = ClearMotEvaluator(std::move(seqs), copt).evaluate();
  return ev;
}

}  // namespace nova
