#include "nova/assoc/kinematic_scorer.hpp"

#include "nova/core/iou.hpp"

namespace nova {

KinematicScorer::KinematicScorer(KinematicConfig config) : config_(std::move(config)) {}

void KinematicScorer::score(const ScoreRequest& req, PairScores& scores) {
  for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r) {
    const Track& t = *req.tracks[r];
    const ClassAffinity& a = config_.for_class(t.label);
    for (int c = 0; c < static_cast<int>(req.detections.size()); ++c) {
      if (!req.gate->at(r, c)) continue;
      const Box3D& d = req.detections[c].box;
      double aff = 0;
      switch (a.metric) {
        case AffinityMetric::GIoU3D: aff = giou_3d(t.predicted, d); break;
        case AffinityMetric::IoU3D: aff = iou_3d(t.predicted, d); break;
        case AffinityMetric::Distance3D: aff = centre_distance_3d(t.predicted, d); break;
        case AffinityMetric::DistanceBev: aff = centre_distance_bev(t.predicted, d); break;
      }
      scores.set(r, c, static_cast<float>(config_.to_p(a.metric, aff)));
    }
  }
}

std::optional<double> KinematicScorer::yes_threshold(const std::string& label) const {
  return config_.threshold_p(label);
}

}  // namespace nova
