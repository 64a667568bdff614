#pragma once
// PriorFusedScorer — a second scorer refining a prior one (ours, on top of docs/design.md §1.5).
//
// The prior (the kinematic AB3DMOT scorer, on the tracker's motion model) scores every gated pair
// and states the per-class match thresholds, so with weight = veto = 0 the fused tracker is the
// prior's tracker, bit for bit. The refiner (the
// language model) is asked only about the cells the prior would accept (p_prior >= the prior's
// threshold t for the track's class; with weight 0, only those with margin m <= veto_margin,
// m defined below), and changes them:
//   p_refiner <  veto and m <= veto_margin
//                      → the cell becomes infeasible (a clear "No" overrules weak geometry),
//                        and with suppress_vetoed the detection may not start a track either
//                        (PairScores::veto_birth);
//   otherwise          → the prior's margin above its threshold t, m = (p_prior − t) / (1 − t),
//                        becomes max(0, m − weight · (1 − p_refiner)), and p = t + m · (1 − t).
// Margins keep the weight independent of the prior's metric (GIoU maps to p in [0, 1], a 2 m
// distance gate to [0.96, 1]), and the floor keeps every accepted cell accepted: the refiner
// re-ranks the prior's candidates, and only its veto takes a match away. Cells the prior rejects
// stay as the prior scored them. Every p_refiner is also stated as the cell's confidence
// (PairScores::confidence), so the tracker can credit a match by it (tracker hit_credit: p_yes). Everything a refiner's p_yes adds to the
// motion prior is measured against the prior alone (docs/experiments/lm_tracking.md).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nova/track/pair_scorer.hpp"

namespace nova {

struct PriorFusion {
  double weight = 0;  // fraction of the prior's margin taken off per unit of (1 − p_refiner), >= 0
  double veto = 0;    // p_refiner below this makes the cell infeasible, in [0, 1]
  // The veto applies only where the prior's margin m = (p_prior − t) / (1 − t) is <= this, in
  // [0, 1]; 1 = everywhere. Where the prior is sure (boxes that overlap well) a "No" is more
  // often wrong than right (docs/experiments/lm_tracking.md), and with weight 0 those cells are not even
  // asked about, which saves the LM's time.
  double veto_margin = 1;
  // A detection vetoed by some track this frame and left unmatched starts no track. Without it
  // a vetoed true continuation restarts its object under a new id (an IDS); with it the object
  // waits a frame for its track (docs/experiments/lm_tracking.md).
  bool suppress_vetoed = false;
  // Ours: a cell inside the tracker's gate that the prior rejects is asked about too, and one the
  // refiner calls the same object with p_refiner >= rescue becomes feasible at the prior's
  // threshold (the lowest accepted score, so every cell the prior accepts outranks it). 0 = off
  // (the prior's rejections stand). For a jittery Novel box a metre beyond the prior's distance or
  // GIoU threshold, or a track coasting through the detector's misses, the geometry says no where
  // the history may still say yes.
  double rescue = 0;
  // Rescue only pairs whose bird's-eye-view centre distance from the track's prediction is at most
  // this [m]; 0 = every gated pair (where the tracker has no gate, e.g. the KITTI presets, every
  // pair of the class would otherwise be a rescue question).
  double rescue_distance = 0;
  // Per track class (label → value), in place of `veto` / `weight` for that class's tracks; e.g.
  // chosen per class out-of-fold by `nova crossval --choose veto=...`. Empty = the one value for
  // every class.
  std::map<std::string, double> class_veto, class_weight;
  double veto_for(const std::string& track_label) const {
    const auto it = class_veto.find(track_label);
    return it == class_veto.end() ? veto : it->second;
  }
  double weight_for(const std::string& track_label) const {
    const auto it = class_weight.find(track_label);
    return it == class_weight.end() ? weight : it->second;
  }
};
// "" when `f` is valid, else what is wrong with it, e.g. "veto: must be in [0, 1]" (callers say where).
std::string prior_fusion_error(const PriorFusion& f);

// One cell the refiner was asked about, as observers see it (valid during the call only).
struct RefinedCell {
  int frame = 0;
  const Track& track;           // the row's track (Track::predicted = the prior's prediction)
  int column = 0;               // the detection's column among the frame's scored detections
  const Detection& detection;
  double p_prior = 0, p_refiner = 0;
  bool vetoed = false;
  bool rescue_question = false;  // a cell the prior rejected (asked for a rescue), not one it accepted
  bool rescued = false;          // that rejection overturned (p_refiner >= rescue)
};
using RefinedCellObserver = std::function<void(const RefinedCell&)>;

// Per-run counts of what the refiner did (cells of the prior it was asked about, and changed).
struct PriorFusionStats {
  std::int64_t refined = 0;  // cells scored by the refiner
  std::int64_t vetoed = 0;   // of those, made infeasible
  std::int64_t rescue_asked = 0;  // cells the prior rejected that the refiner was asked about
  std::int64_t rescued = 0;       // of those, made feasible
  double vetoed_percent() const { return refined > 0 ? 100.0 * static_cast<double>(vetoed) / refined : 0.0; }
};

class PriorFusedScorer : public PairScorer {
 public:
  PriorFusedScorer(std::unique_ptr<PairScorer> prior, std::unique_ptr<PairScorer> refiner, PriorFusion fusion);

  std::string name() const override { return refiner_->name() + "+" + prior_->name(); }
  void begin_sequence(const std::string& sequence_name) override;
  void score(const ScoreRequest& request, PairScores& scores) override;
  std::optional<double> yes_threshold(const std::string& track_label) const override {
    return prior_->yes_threshold(track_label);
  }

  // "lm scored 1234 pairs the kinematic scorer accepted and vetoed 10 (0.8 %)" (with rescue:
  // ", and rescued 5 of 300 it rejected").
  std::string run_summary() const override;

  const PriorFusionStats& stats() const { return stats_; }

  // Called for every cell the refiner judged, after the veto decision (`nova track --pair-log`
  // attaches a PairLog, assoc/pair_log.hpp); none = no calls.
  void set_observer(RefinedCellObserver observer) { observer_ = std::move(observer); }
  PairScorer& refiner() { return *refiner_; }  // bench track times the refiner alone

 private:
  std::unique_ptr<PairScorer> prior_, refiner_;
  PriorFusion fusion_;
  PriorFusionStats stats_;
  GateMask refine_mask_;   // cells the refiner is asked about
  PairScores refined_;     // its p_yes
  std::vector<double> row_threshold_;  // the prior's threshold for each row's track class
  std::vector<double> row_veto_, row_weight_;  // the veto and weight for each row's track class
  RefinedCellObserver observer_;
};

}  // namespace nova
