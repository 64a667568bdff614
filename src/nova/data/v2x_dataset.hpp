#pragma once
// V2X-Seq-SPD, vehicle side (DAIR-V2X-Seq sequential perception dataset), the parts a tracker
// needs. Folder layout (DIR is the dataset root holding vehicle-side/, or vehicle-side/ itself):
//   vehicle-side/data_info.json         array of frame records: "frame_id" ("000009"),
//                                       "sequence_id" ("0000"), "pointcloud_timestamp" (µs, string
//                                       or number), "label_lidar_std_path" ("label/lidar/000009.json"),
//                                       plus image/pointcloud/calib paths, "intersection_loc",
//                                       "start_frame_id", "end_frame_id", "num_frames" (kept as written).
//   vehicle-side/label/lidar/<frame_id>.json   array of objects:
//       {"token", "type": "Car", "track_id": "000012", "truncated_state": 0, "occluded_state": 0,
//        "alpha": 0, "2d_box": {"xmin","ymin","xmax","ymax"}, "3d_dimensions": {"h","w","l"},
//        "3d_location": {"x","y","z"}, "rotation": yaw}
//     3D boxes are centre-based in the vehicle LiDAR frame (x forward, y left, z up); rotation is
//     the yaw about LiDAR z [rad]. That is exactly nova's association frame.
//   vehicle-side/detections/<detector>/<frame_id>.json   (nova's convention: the dataset ships
//     no detections) the same objects with "score" added and no "track_id".
// Frames of a sequence are ordered by point-cloud timestamp, then frame_id; sequences by id.
// Results (nova track --dataset v2x): OUT/<sequence_id>/<frame_id>.json, the label objects with
// "track_id" and "score".
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/dataset_format.hpp"
#include "nova/data/detection.hpp"
#include "nova/data/tracking_result.hpp"

namespace nova {

// One data_info.json record (the fields nova uses; the rest are written with derived paths).
struct V2xFrameInfo {
  std::string frame_id;                    // "000009"
  std::string sequence_id;                 // "0000"
  long long pointcloud_timestamp = 0;      // [µs]
  std::string label_lidar_std_path;        // relative to vehicle-side/
  std::string intersection_loc;
};

struct V2xSequence {
  Sequence sequence;                       // name = sequence_id
  std::vector<V2xFrameInfo> frames;        // per frame, in sequence order
};

// data_info.json records, as written; errors name "data_info.json: [i].field".
std::vector<V2xFrameInfo> read_v2x_data_info(const std::string& path);
std::string format_v2x_data_info(const std::vector<V2xFrameInfo>& frames);

// One label or detection file. Detections need "score"; labels need "track_id": numeric text or
// a number is the id itself; other strings get ids 1000000, 1000001, ... by first appearance in
// `named_ids` (share one map across a sequence's frames).
std::vector<GtObject> read_v2x_labels(const std::string& path, const ClassSplit& split, int frame,
                                      std::map<std::string, int>& named_ids);
std::vector<Detection> read_v2x_detections(const std::string& path, const ClassSplit& split, int frame);
std::string format_v2x_labels(const std::vector<GtObject>& objects, const std::string& frame_id);
std::string format_v2x_detections(const std::vector<Detection>& detections, const std::string& frame_id);
std::string format_v2x_results(const std::vector<TrackedObject>& objects, const std::string& frame_id);

// Where vehicle-side/ is for a user-given DIR (DIR/vehicle-side or DIR itself).
std::string v2x_vehicle_side_dir(const std::string& dir);

// One sequence's files, found (every detection file must exist; labels where all exist, or an
// error with options.require_labels) but not read.
struct V2xSequenceFiles {
  std::string info_path;  // data_info.json, for messages
  std::string sequence_id;
  std::vector<V2xFrameInfo> frames;  // in sequence order
  std::vector<std::string> detection_paths, label_paths;  // per frame
  bool has_labels = false;
};
std::vector<V2xSequenceFiles> index_v2x_dataset(const std::string& dir, const DatasetReadOptions& options);
V2xSequence read_v2x_sequence(const V2xSequenceFiles& files, const ClassSplit& split);

// Reads every sequence (detections of `detector` when that folder exists or is required).
std::vector<V2xSequence> read_v2x_dataset(const std::string& dir, const ClassSplit& split,
                                          const DatasetReadOptions& options);

// The DatasetFormat "v2x".
std::unique_ptr<DatasetFormat> make_v2x_format();

}  // namespace nova
