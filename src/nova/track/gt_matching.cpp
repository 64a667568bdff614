#include "nova/track/gt_matching.hpp"

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/track/assignment.hpp"

namespace nova {

MatchStats tie_frame_to_gt(std::vector<Detection>& dets, const std::vector<GtObject>& gt,
                           MatchMetric metric, double min_iou, double max_distance, bool same_class) {
  MatchStats stats;
  stats.detections = static_cast<long>(dets.size());
  for (auto& d : dets) d.gt_id = -1;
  std::vector<int> gt_rows;  // indices of GT boxes that can carry an identity
  for (size_t g = 0; g < gt.size(); ++g)
    if (gt[g].track_id >= 0 && !gt[g].label.empty()) gt_rows.push_back(static_cast<int>(g));
  stats.gt_boxes = static_cast<long>(gt_rows.size());
  if (dets.empty() || gt_rows.empty()) return stats;

  // One matrix for the frame; with same_class, cells of different classes are infeasible, which is
  // the same as one matching per class.
  CostMatrix m(static_cast<int>(dets.size()), static_cast<int>(gt_rows.size()));
  for (size_t i = 0; i < dets.size(); ++i) {
    for (size_t j = 0; j < gt_rows.size(); ++j) {
      const GtObject& g = gt[gt_rows[j]];
      if (same_class && g.label != dets[i].label) continue;
      if (metric == MatchMetric::Iou3d) {
        const double iou = iou_3d(dets[i].box, g.box);
        if (iou >= min_iou) m.at(static_cast<int>(i), static_cast<int>(j)) = 1.0 - iou;
      } else {
        const double d = centre_distance_bev(dets[i].box, g.box);
        if (d <= max_distance) m.at(static_cast<int>(i), static_cast<int>(j)) = d;
      }
    }
  }
  for (const auto& [r, c] : solve_hungarian(m)) {
    dets[r].gt_id = gt[gt_rows[c]].track_id;
    ++stats.matched;
  }
  return stats;
}

MatchStats tie_sequence_to_gt(Sequence& seq, MatchMetric metric, double min_iou, double max_distance,
                              bool same_class) {
  if (!seq.has_gt)
    throw Error("sequence " + seq.name + ": no ground truth (training needs labels, e.g. label_02/" + seq.name +
                ".txt)");
  MatchStats total;
  for (auto& f : seq.frames) {
    static const std::vector<GtObject> kNone;
    const auto& gt = f.index < static_cast<int>(seq.gt.size()) ? seq.gt[f.index] : kNone;
    const MatchStats s = tie_frame_to_gt(f.detections, gt, metric, min_iou, max_distance, same_class);
    total.detections += s.detections;
    total.matched += s.matched;
    total.gt_boxes += s.gt_boxes;
  }
  return total;
}

void tie_sequences_to_gt(std::vector<Sequence>& sequences, const GtTie& tie) {
  for (Sequence& seq : sequences) tie_sequence_to_gt(seq, tie.metric, tie.min_iou, tie.max_distance, tie.same_class);
}

}  // namespace nova
