#pragma once
// The KITTI tracking protocol as AB3DMOT's scripts/KITTI/evaluate.py runs it (docs/design.md §1.6,
// Appendix A): per class (car, pedestrian, cyclist) the files' rows are loaded by the
// reference's lower-case substring rules (car ← car/van/dontcare, pedestrian ←
// pedestrian/person_sitting/dontcare, cyclist ← cyclist/dontcare), IoU is the camera-frame 3D
// IoU of the file's numbers, and the image-based ignore rules feed the shared CLEAR-MOT core.
//
// Inputs: GT_DIR/seqmap.txt ("<seq> empty <start> <end>") and GT_DIR/label_02/<seq>.txt;
// RESULTS_DIR/<seq>.txt in KITTI tracking result format. A missing result file counts as a
// sequence without predictions (the reference would refuse to evaluate the class) and is
// reported in the notes.
#include <memory>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/eval/class_evaluation_stream.hpp"
#include "nova/eval/clear_mot.hpp"
#include "nova/eval/clear_mot_stream.hpp"
#include "nova/eval/clear_mot_hota.hpp"
#include "nova/eval/hota.hpp"
#include "nova/eval/kitti_tracking_file.hpp"
#include "nova/eval/report.hpp"

namespace nova {

struct KittiEvalOptions {
  double iou_threshold = 0.25;  // 3D IoU a match needs
  double min_height = 25;       // [px] unmatched predictions this short or shorter are ignored
  int max_truncation = 0;       // GT with larger truncation are ignored
  int max_occlusion = 2;        // GT with larger occlusion are ignored
  bool per_sequence = true;     // also evaluate every sequence on its own
  bool hota = true;             // HOTA / DetA / AssA / LocA on the protocol's non-ignored boxes
  ScoreSummation summation = ScoreSummation::Sequential;  // the reference run under Python ≤ 3.11
};

struct KittiSequenceFiles {
  SeqmapEntry seqmap;
  std::string gt_path, results_path;
  std::vector<KittiTrackingRow> gt;       // every row of label_02/<seq>.txt
  std::vector<KittiTrackingRow> results;  // every row of the result file (empty when missing)
  bool results_missing = false;
  // Frames the reference allocates for the sequence (seqmap end − start + 1): the frames it
  // evaluates (unless GT rows lie past them) and the FAR denominator.
  int reference_frames() const { return seqmap.num_frames - seqmap.start_frame + 1; }
};

struct KittiEvalData {
  std::string gt_dir, results_dir;
  std::vector<KittiSequenceFiles> sequences;  // in seqmap order
  std::vector<std::string> notes;             // e.g. missing result files
};

// Reads and validates every file; throws nova::Error (path:line) on bad input, including a seqmap
// sequence without a label file and a results file repeating a track id within a frame.
KittiEvalData load_kitti_eval_data(const std::string& gt_dir, const std::string& results_dir);

// "car", "pedestrian", "cyclist": the classes evaluated, in report order.
const std::vector<std::string>& kitti_eval_classes();
// "Car", "Pedestrian", "Cyclist".
std::string kitti_class_display_name(const std::string& cls);

// The CLEAR-MOT input of one class: one sequence per seqmap entry (or only `only_sequence`).
// Throws nova::Error when a result file repeats (frame, track id) among the class's rows.
std::vector<ClearMotSequence> kitti_class_sequences(const KittiEvalData& data, const std::string& cls,
                                                    const KittiEvalOptions& options, int only_sequence = -1);

using KittiClassEvaluation = ClassEvaluation;  // see clear_mot_hota.hpp

std::vector<KittiClassEvaluation> evaluate_kitti(const KittiEvalData& data, const KittiEvalOptions& options);

// The reference's numbers depend on the Python version running it (ScoreSummation). Re-runs the
// sweep with the other summation and returns one note per class whose sAMOTA / AMOTA / AMOTP /
// MOTA would differ by more than 1e-6, e.g. "Car: sAMOTA 85.55 (sequential) vs 86.00 (compensated) …".
std::vector<std::string> kitti_summation_notes(const KittiEvalData& data, const std::vector<KittiClassEvaluation>& evaluations,
                                               const KittiEvalOptions& options);

// load_kitti_eval_data one sequence at a time (its read or missing result file noted in `notes`).
void check_kitti_eval_folders(const std::string& gt_dir, const std::string& results_dir);
KittiSequenceFiles read_kitti_eval_sequence(const std::string& gt_dir, const std::string& results_dir,
                                            const SeqmapEntry& entry, std::vector<std::string>& notes);
// kitti_class_sequences for one sequence.
ClearMotSequence kitti_class_sequence(const KittiSequenceFiles& files, const std::string& cls,
                                      const KittiEvalOptions& options);

// What kitti_report reads of the data besides the evaluations.
struct KittiReportInputs {
  std::string gt_dir, results_dir;
  std::size_t sequences = 0;                // in the seqmap
  std::vector<std::string> sequence_names;  // for per-sequence rows (may be empty without them)
  std::vector<std::string> notes;           // e.g. missing result files
};
KittiReportInputs kitti_report_inputs(const KittiEvalData& data);

struct KittiStreamedEvaluation {
  std::vector<KittiClassEvaluation> classes;  // evaluate_kitti's
  std::vector<std::string> summation_notes;   // kitti_summation_notes'
};

// The KITTI evaluation a sequence at a time, for data of any size (issue 14): each sequence's two
// files are read, turned into every class's CLEAR-MOT sequence, handed to that class's
// ClassEvaluationStream (and to a ClearMotStream in the other summation, for the notes) and
// freed. Equal, to the bit, to load_kitti_eval_data + evaluate_kitti + kitti_summation_notes
// (per-sequence results keep only what the report shows: class_evaluation_stream.hpp). Of the
// data it keeps what the report reads: folders, notes, the count, and names for per-sequence rows.
class KittiEvalStream {
 public:
  // Throws as load_kitti_eval_data does on a missing folder or seqmap.
  KittiEvalStream(const std::string& gt_dir, const std::string& results_dir, const KittiEvalOptions& options);
  ~KittiEvalStream();
  // Reads and checks every file, a sequence at a time: every input error comes from here.
  void read_all();
  // The recall sweeps and best-MOTA passes; once, after read_all().
  KittiStreamedEvaluation finish();
  const KittiReportInputs& report_inputs() const { return report_; }

 private:
  KittiEvalOptions opt_;
  KittiReportInputs report_;
  std::vector<std::unique_ptr<ClassEvaluationStream>> classes_;  // per kitti_eval_classes()
  std::vector<std::unique_ptr<ClearMotStream>> other_summation_;
};

// Per-class rows (Car, Pedestrian, Cyclist), Base/Novel/All aggregates from `split`, the
// per-sequence breakdown, curves and notes.
EvalReport kitti_report(const KittiEvalData& data, const std::vector<KittiClassEvaluation>& evaluations,
                        const ClassSplit& split, const KittiEvalOptions& options);
EvalReport kitti_report(const KittiReportInputs& data, const std::vector<KittiClassEvaluation>& evaluations,
                        const ClassSplit& split, const KittiEvalOptions& options);

}  // namespace nova
