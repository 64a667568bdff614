#pragma once
// The AB3DMOT protocol on association-frame (LiDAR) boxes — the V2X-Seq-SPD protocol: per class,
// GT objects and predictions whose canonical label is that class, 3D IoU from nova::iou_3d,
// no image-based ignore rules (no DontCare, no 25 px rule, no truncation/occlusion ignores,
// no neighbouring classes), then the shared CLEAR-MOT core and HOTA.
#include <memory>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/data/tracking_result.hpp"
#include "nova/eval/class_evaluation_stream.hpp"
#include "nova/eval/clear_mot.hpp"
#include "nova/eval/clear_mot_hota.hpp"
#include "nova/eval/hota.hpp"
#include "nova/eval/report.hpp"

namespace nova {

struct LidarEvalOptions {
  double iou_threshold = 0.25;
  bool per_sequence = true;
  bool hota = true;
  ScoreSummation summation = ScoreSummation::Sequential;
};

// One ClearMotSequence per GT sequence; results are matched to GT sequences by name (a sequence
// without results has no predictions). GT objects with track_id < 0 are skipped. Prediction frames
// past the GT's frames only count in their track's mean score.
std::vector<ClearMotSequence> lidar_class_sequences(const std::vector<Sequence>& gt,
                                                    const std::vector<SequenceResult>& results,
                                                    const std::string& cls);
// The same for one GT sequence and its results (nullptr: no predictions).
ClearMotSequence lidar_class_sequence(const Sequence& gt, const SequenceResult* result, const std::string& cls);

using LidarClassEvaluation = ClassEvaluation;  // see clear_mot_hota.hpp

// The protocol over sequences handed in one at a time (issue 14): each class's sequence goes to
// a ClassEvaluationStream as it is added, so memory holds one sequence. Equal to
// evaluate_lidar_protocol on all of them (which is this stream), to the bit.
class LidarEvalStream {
 public:
  LidarEvalStream(const std::vector<std::string>& classes, const LidarEvalOptions& options,
                  const std::string& scratch_dir = "");
  ~LidarEvalStream();
  // One GT sequence and its results (nullptr: no predictions). Throws as evaluate_lidar_protocol.
  void add(const Sequence& gt, const SequenceResult* result);
  // After the last add(); once.
  std::vector<LidarClassEvaluation> finish();

 private:
  std::vector<std::string> classes_;
  std::vector<std::unique_ptr<ClassEvaluationStream>> streams_;  // per class
};

// Throws nova::Error when a result sequence repeats a track id within a frame of one class.
std::vector<LidarClassEvaluation> evaluate_lidar_protocol(const std::vector<Sequence>& gt,
                                                          const std::vector<SequenceResult>& results,
                                                          const std::vector<std::string>& classes,
                                                          const LidarEvalOptions& options);

// Rows named by the canonical label ("car"), Base/Novel/All from `split`, per-sequence rows, curves.
// Classes with neither ground truth nor predictions are left out (and named in the notes).
EvalReport lidar_protocol_report(const std::string& protocol, const std::vector<std::string>& sequence_names,
                                 const std::vector<LidarClassEvaluation>& evaluations, const ClassSplit& split,
                                 const LidarEvalOptions& options);

}  // namespace nova
