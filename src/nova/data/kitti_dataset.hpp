#pragma once
// Readers and writers for data laid out like the KITTI tracking benchmark:
//   DIR/seqmap.txt                                   "<seq> empty <start> <n_frames>" per line
//   DIR/calib/<seq>.txt                              calibration
//   DIR/label_02/<seq>.txt                           ground truth (optional)
//   DIR/detections/<detector>/{Car,Pedestrian,Cyclist}/<seq>.txt   detector output (CSV)
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nova/core/parse.hpp"
#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/data/kitti_calib.hpp"

namespace nova {

struct SeqmapEntry {
  std::string name;
  int start_frame = 0;
  int num_frames = 0;  // as written in the 4th column
};

std::vector<SeqmapEntry> read_seqmap(const std::string& path);

// The KITTI object types a label file may hold.
bool is_kitti_type(const std::string& type);

// Ground truth of one sequence, grouped by frame (size >= num_frames; grows to the largest frame).
// Camera-frame values are kept in GtObject::cam_*; GtObject::box is in the LiDAR frame.
std::vector<std::vector<GtObject>> read_kitti_labels(const std::string& path, const KittiCalib& calib,
                                                     const ClassSplit& split, int num_frames);

// PointRCNN-style detections: "frame,type,x1,y1,x2,y2,score,h,w,l,x,y,z,ry,alpha",
// type 1 = Pedestrian, 2 = Car, 3 = Cyclist. Appends to frames (sized num_frames).
void read_kitti_detections(const std::string& path, const KittiCalib& calib, const ClassSplit& split,
                           std::vector<Frame>& frames);
// One row of such a file (ctx names its file and line); nullopt for an empty line.
std::optional<Detection> parse_kitti_detection(std::string_view line, const FieldContext& ctx, const KittiCalib& calib,
                                               const ClassSplit& split);

struct KittiDataset {
  std::string root;
  std::vector<SeqmapEntry> seqmap;
  std::map<std::string, KittiCalib> calib;  // by sequence name
  std::vector<Sequence> sequences;          // in seqmap order
};

struct KittiLoadOptions {
  std::string detector = "pointrcnn";  // folder under DIR/detections
  bool load_detections = true;
  bool load_labels = true;             // when label_02/ exists
  bool require_labels = false;         // error when label_02/<seq>.txt is missing
};

KittiDataset load_kitti_dataset(const std::string& root, const ClassSplit& split,
                                const KittiLoadOptions& options = {});

// load_kitti_dataset one sequence at a time (kitti_sequence_source.hpp reads through these).
// Errors about a sequence's files name ROOT/seqmap.txt and the sequence's line.
KittiCalib read_kitti_sequence_calib(const std::string& root, const SeqmapEntry& entry);
// The detection files of a sequence that exist, in the order Car, Pedestrian, Cyclist (at least one).
std::vector<std::string> kitti_detection_files(const std::string& root, const SeqmapEntry& entry, const std::string& detector);
// label_02/<seq>.txt when labels are to be read and it exists, else "" (an error when required).
std::string kitti_label_file(const std::string& root, const SeqmapEntry& entry, const KittiLoadOptions& options);
// The sequence as load_kitti_dataset holds it; `warn` prints the frames-past-the-seqmap warning.
Sequence read_kitti_sequence(const std::string& root, const SeqmapEntry& entry, const KittiCalib& calib,
                             const ClassSplit& split, const KittiLoadOptions& options, bool warn);
// "warning: <seq>: data has frames up to N but seqmap says M frames" on stderr when frames > M.
void warn_kitti_frames_past_seqmap(const SeqmapEntry& entry, int frames);

// One output row of a tracker in KITTI tracking result format (camera frame).
struct KittiResultRow {
  int frame = 0;
  int track_id = 0;
  std::string type;  // "Car", "Pedestrian", "Cyclist"
  double alpha = 0;
  Box2D box2d;
  CameraBox box;
  double score = 0;
};

// KITTI type name for a canonical label ("car" → "Car").
std::string kitti_type_name(const std::string& canonical_label);

// Formats rows as "frame id type 0 0 alpha x1 y1 x2 y2 h w l x y z ry score" lines.
std::string format_kitti_results(const std::vector<KittiResultRow>& rows);

}  // namespace nova
