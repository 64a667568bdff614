#pragma once
// The building blocks of one nuScenes tracking class's evaluation (nuscenes_tracking.hpp), shared
// by the whole-set evaluator and the scene-by-scene stream (nuscenes_class_stream.hpp): a class's
// boxes indexed once per scene, and one py-motmetrics accumulation pass at a score threshold.
// Internal to src/nova/eval.
#include <cstdint>
#include <string>
#include <vector>

#include "nova/data/scratch_file.hpp"
#include "nova/eval/hota.hpp"
#include "nova/eval/nuscenes_match_log.hpp"
#include "nova/eval/nuscenes_tracking.hpp"
#include "nova/eval/numpy_sum.hpp"

namespace nova::nuscenes_passes {

// One sample of one class: the GT object ids (unique over the scenes of one ClassData),
// hypothesis ids (unique within the scene), scores and the full GT × prediction BEV distance
// matrix (NaN at >= dist_th_tp).
struct ClassFrame {
  std::vector<int> oids, hids;
  std::vector<int> gt_index, pred_index;  // the boxes' indices in the scene's sample lists (match logs only)
  std::vector<double> scores;
  std::vector<double> dist;  // [n_gt × n_pred], row-major
};
struct ClassScene {
  std::vector<ClassFrame> frames;      // every sample, empty ones included
  std::vector<std::string> hyp_names;  // [hypothesis id] → tracking_id (match logs only)
  bool empty() const;                  // no GT and no prediction of the class in any sample
};
struct ClassData {
  std::vector<ClassScene> scenes;
  int num_objects = 0;
};

// Appends `scene`'s boxes of class `cls` to `data` (object ids continue from data.num_objects).
// `duplicate`: set, when still empty, to the error a repeated id within one sample gives (a GT
// instance or a tracking id, GT first), which HOTA cannot evaluate; the caller throws it when the
// class is evaluated at all.
void index_scene(const NuTrackingScene& scene, const std::string& cls, const NuScenesTrackingConfig& cfg, ClassData& data,
                 std::string& duplicate);

// A one-scene ClassData to and from a scratch file (without the match-log fields).
void spill_scene(const ClassData& data, ScratchFile& file);
ClassData unspill_scene(ScratchFile& file);

// The HOTA input of a one-scene ClassData (similarity max(0, 1 − d / dist_th_tp)).
std::vector<HotaFrame> hota_frames(const ClassData& data, const NuScenesTrackingConfig& cfg);

enum class EventType : unsigned char { Match, Switch, Miss };
struct ObjectEvent {
  long frame;
  EventType type;
};

// Everything one accumulation pass (py-motmetrics MOTAccumulator + merge) yields for one class.
struct Pass {
  long frames = 0, matches = 0, switches = 0, false_positives = 0, misses = 0;
  std::vector<double> distances;                  // D of MATCH and SWITCH events, in event order
  std::vector<std::vector<ObjectEvent>> objects;  // per GT object, in frame order
  std::vector<double> match_scores;               // scores of predictions in MATCH events (unthresholded pass)
};

// One pass over the scenes of `data`; `threshold` NaN = no score filtering (and collect match
// scores). With `log`, records every box's outcome and every IDS / FRAG (the counts are the same).
Pass accumulate(const ClassData& data, double threshold, NuClassMatchLog* log = nullptr);

// The sums of passes at one threshold over scenes added in order: what the metrics need.
class PassTotals {
 public:
  void add(const Pass& p);
  // The devkit's metric functions (tracking/metrics.py + py-motmetrics); once.
  NuThresholdMetrics metrics();

 private:
  long frames_ = 0, matches_ = 0, switches_ = 0, false_positives_ = 0, misses_ = 0;
  long mt_ = 0, ml_ = 0, frag_ = 0, matched_tracks_ = 0;
  double tid_ = 0, lgd_ = 0;  // [s] sums over matched tracks (multiples of 0.5: exact in any order)
  NumpySumStream distances_;  // D of MATCH and SWITCH events over the scenes, for MOTP
};

}  // namespace nova::nuscenes_passes
