#pragma once
// The scenes of a nuScenes evaluation, built one at a time (nuscenes_protocol.hpp's steps before
// the class metrics): GT from the database's sample_annotations, predictions from the
// submission, both filtered like the devkit's filter_eval_boxes, prediction scores averaged per
// track, tracks interpolated. Everything is checked when opened — tables, submission, split, the
// submission's samples against the split's — so that bad input is one line of error before any
// scene is evaluated. In memory (issue 14): the scene, sample, instance, category and sensor
// tables, the byte spans of each sample's annotations and submission boxes, its LIDAR_TOP ego pose;
// one scene's boxes at a time.
#include <cstddef>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "nova/data/json_spans.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "nova/eval/nuscenes_protocol.hpp"
#include "nova/eval/nuscenes_tracking.hpp"

namespace nova {

class NuScenesEvalScenes {
 public:
  // Throws nova::Error (file and field named) on a bad database, submission or split.
  NuScenesEvalScenes(const NuScenesEvalOptions& options, const NuScenesTrackingConfig& config);
  std::size_t size() const { return scenes_.size(); }
  // Scene i, ready for NuClassEvaluationStream; adds its samples and box counts to `counts`.
  NuTrackingScene scene(std::size_t i, NuScenesEvalResult& counts) const;

 private:
  // Consecutive records of sample_annotation.json that belong to one sample (a table written
  // sample by sample has one run per sample).
  struct AnnotationRun {
    std::size_t first_record = 0, count = 0;
    JsonSpan span;  // from the first record's first byte to the last record's last
  };
  NuScenesEvalOptions opt_;
  NuScenesTrackingConfig cfg_;
  std::string vdir_;
  std::unique_ptr<NuScenesDatabase> db_;  // the small tables only
  std::unique_ptr<NuScenesIndex> index_;
  std::vector<const NuScenesScene*> scenes_;
  std::unordered_map<std::string, std::vector<AnnotationRun>> annotations_;  // sample token → its annotations
  std::unordered_map<std::string, NuScenesEgoPose> lidar_pose_;              // sample token → LIDAR_TOP ego pose
  std::unique_ptr<NuScenesResultIndex> submission_;
};

}  // namespace nova
