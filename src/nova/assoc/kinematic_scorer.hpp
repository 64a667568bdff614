#pragma once
// KinematicScorer — the AB3DMOT-style baseline as a PairScorer: a pair's p_yes is the class's
// affinity (3D GIoU, 3D IoU or centre distance) between the track's predicted box
// (Track::predicted, from the tracker's constant-velocity motion model, track/track_motion.hpp)
// and the detection, mapped to [0, 1] (kinematic_config.hpp). Per-class thresholds are returned
// through yes_threshold(). Its factory (assoc/scorer_registry.cpp) hands the tracker the motion
// model of the `kinematic:` section; with the tracker's threshold_after rule, min_hits / max_age
// per class and warm-up output this is AB3DMOT's KITTI tracker.
#include "nova/assoc/kinematic_config.hpp"
#include "nova/track/pair_scorer.hpp"

namespace nova {

class KinematicScorer : public PairScorer {
 public:
  explicit KinematicScorer(KinematicConfig config);

  std::string name() const override { return "kinematic"; }
  void score(const ScoreRequest& request, PairScores& scores) override;
  std::optional<double> yes_threshold(const std::string& track_label) const override;

  const KinematicConfig& config() const { return config_; }

 private:
  KinematicConfig config_;
};

}  // namespace nova
