#pragma once
// The nuScenes tracking metrics of nuscenes-devkit (eval/tracking, config tracking_nips_2019;
// docs/design.md Appendix B), on tracks that are already filtered and interpolated (see
// nuscenes_protocol.hpp for loading them from a database and a submission).
//
// Per class:
//   1. an unthresholded pass collects the (track-mean) scores of matched predictions; recall
//      levels linspace(0.1, 1, 40) (rounded to 12 decimals) are interpolated into score
//      thresholds (numpy.interp over recall = rank / n_gt), levels above the reached recall stay
//      unachieved (NaN);
//   2. per distinct threshold one CLEAR-MOT pass as py-motmetrics' MOTAccumulator does it: per
//      frame (frames with neither GT nor prediction of the class are skipped), previous
//      GT→hypothesis pairs still < 2 m apart are kept, the rest is assigned by a minimum-cost
//      assignment on BEV centre distance (pairs ≥ 2 m forbidden); a match whose hypothesis
//      differs from the GT's previous one is a SWITCH (an IDS, not a TP);
//   3. AMOTA = mean of MOTAR over the 40 levels (unachieved → 0), AMOTP = mean of MOTP
//      (unachieved → 2 m); MOTA, MOTP, … reported at the first threshold with the highest MOTA.
// Arrays are indexed like the devkit's TrackingMetricData: index 0 is recall level 1.0, the last
// index recall level 0.1; unachieved levels come first.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nova/data/nuscenes_db.hpp"
#include "nova/eval/hota.hpp"
#include "nova/eval/nuscenes_match_log.hpp"

namespace nova {

struct NuTrackingBox {
  std::string tracking_id;  // GT: instance token; prediction: submission tracking_id
  std::string name;         // tracking class
  NuVec3 translation{};     // global [m]
  double score = -1;        // predictions: (track-mean) score; GT: −1
  // For viewers only (nova viz); no metric reads them.
  NuVec3 size{};            // w, l, h [m]
  double yaw = 0;           // [rad] heading about +z in the global frame
  bool interpolated = false;  // filled in by interpolate_tracks
};

// One scene: samples in time order, GT and predicted boxes per sample.
struct NuTrackingScene {
  std::string name;
  std::vector<std::int64_t> timestamps;          // [µs] per sample
  std::vector<std::vector<NuTrackingBox>> gt;    // [sample][box]
  std::vector<std::vector<NuTrackingBox>> pred;  // [sample][box]
  // LIDAR_TOP ego pose per sample, for viewers (empty when the scene was not read from a database).
  std::vector<NuVec3> ego_translation;  // [sample] global [m]
  std::vector<double> ego_yaw;          // [sample] [rad] about +z
};

struct NuScenesTrackingConfig {
  std::map<std::string, double> class_range;  // [m] ego-distance limit per class
  double dist_th_tp = 2.0;                    // [m] BEV centre-distance match threshold
  double min_recall = 0.1;
  int num_thresholds = 40;
  int max_boxes_per_sample = 500;
  // metric_worst of the config (amotp/motp 2 m, tid/lgd 20 s, faf 500, …).
  double worst_amota = 0, worst_amotp = 2, worst_motar = 0, worst_mota = 0, worst_motp = 2, worst_recall = 0,
         worst_mt = 0, worst_tp = 0, worst_faf = 500, worst_tid = 20, worst_lgd = 20;
};
const NuScenesTrackingConfig& tracking_nips_2019_config();

// The per-threshold metrics (one value per recall level; NaN where not computed).
struct NuThresholdMetrics {
  double confidence = 0, recall_hypo = 0;
  double recall = 0, motar = 0, gt = 0, mota = 0, motp = 0, faf = 0, tp = 0, mt = 0, ml = 0, fp = 0, fn = 0,
         ids = 0, frag = 0, tid = 0, lgd = 0;
};

struct NuClassResult {
  std::string name;
  long gt_boxes = 0;                      // GT boxes of the class (0 → every metric NaN)
  std::vector<NuThresholdMetrics> curve;  // num_thresholds entries, devkit order
  int best_index = -1;                    // −1 when no threshold has a MOTA
  NuThresholdMetrics best;                // curve[best_index] (NaN everywhere when −1)
  double amota = 0, amotp = 0;
  HotaResult hota;                        // similarity max(0, 1 − d / 2 m), all predictions
};

// Metrics of one class over all scenes (boxes of other classes are ignored). With `best_log`,
// also records what the best-MOTA pass decided box by box (nuscenes_match_log.hpp); the numbers
// are the same with or without it.
NuClassResult evaluate_tracking_class(const std::vector<NuTrackingScene>& scenes, const std::string& class_name,
                                      const NuScenesTrackingConfig& config = tracking_nips_2019_config(),
                                      NuClassMatchLog* best_log = nullptr);

// Replaces every prediction's score by the mean score of its tracking_id within the scene
// (summed as np.mean sums, numpy_sum.hpp).
void average_track_scores(NuTrackingScene& scene);

// Fills each track's holes between its first and last sample, as the devkit's
// interpolate_tracks does (weights reversed: r = (t1 − t)/(t1 − t0) is the weight of the box at
// t1); interpolated boxes are appended to their sample's list (size and yaw, which no metric
// reads, are interpolated too: size with the same weights, yaw along the shorter arc).
void interpolate_tracks(std::vector<std::vector<NuTrackingBox>>& frames, const std::vector<std::int64_t>& timestamps);

// BEV distances as sklearn's euclidean_distances computes them: sqrt(max(‖a‖² − 2a·b + ‖b‖², 0)).
double devkit_center_distance(const NuVec3& a, const NuVec3& b);

// numpy.mean: numpy_sum of all values, divided by n.
double numpy_mean(const std::vector<double>& v);

}  // namespace nova
