#pragma once
// One nuScenes tracking class evaluated over scenes handed in one at a time (issue 14: memory must
// not grow with the data). Equal to evaluating all scenes at once, to the bit: py-motmetrics keeps
// one accumulator per scene, so every pass over a scene depends only on that scene and the pass's
// score threshold, and the totals add up in scene order either way. What is global:
//   - the thresholds, interpolated from the unthresholded pass's match scores over all scenes —
//     kept as (score, count) runs: predictions carry their track's mean score, so a set holds
//     about one distinct score per track, not per match;
//   - MOTP, numpy's sum of every match distance of the class in event order over all scenes,
//     which needs only one 8192-value buffer to be reproduced (numpy_sum.hpp).
// So add() indexes the scene's boxes of the class, runs its unthresholded pass and its HOTA, and
// spills the indexed scene to a scratch file; finish() runs every distinct threshold scene by
// scene from that spill. In memory: one scene, one entry per distinct score, per threshold one
// 64 KiB sum buffer. A class in one scene only (the per-scene breakdown) never touches disk.
#include <memory>
#include <string>

#include "nova/data/scratch_file.hpp"
#include "nova/eval/hota.hpp"
#include "nova/eval/nuscenes_class_passes.hpp"
#include "nova/eval/nuscenes_tracking.hpp"
#include "nova/eval/score_runs.hpp"

namespace nova {

class NuClassEvaluationStream {
 public:
  // `scratch_dir`: where spills live (empty: the system temporary folder).
  NuClassEvaluationStream(std::string cls, const NuScenesTrackingConfig& config = tracking_nips_2019_config(),
                          std::string scratch_dir = "");
  // A scene ready for evaluation (filtered, scores averaged, interpolated); scenes in order.
  void add(const NuTrackingScene& scene);
  // After the last add(); once. Throws nova::Error for an id repeated within one sample of a
  // class that has GT (HOTA cannot evaluate it).
  NuClassResult finish();

 private:
  void keep(nuscenes_passes::ClassData scene);

  std::string cls_;
  NuScenesTrackingConfig cfg_;
  std::string scratch_dir_;
  long gt_boxes_ = 0, gt_tracks_ = 0;  // GT tracks counted per scene (a nuScenes instance lies in one scene)
  std::string duplicate_;              // the first repeated-id error, if any
  DescendingScoreRuns match_scores_;
  HotaAccumulator hota_;
  // The indexed scenes with any box of the class: the first held, from the second on spilled.
  std::unique_ptr<nuscenes_passes::ClassData> held_;
  std::unique_ptr<ScratchFile> spill_;
  long kept_ = 0;
};

}  // namespace nova
