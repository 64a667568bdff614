#pragma once
// nuScenes result files, global frame, keyed by sample token:
//   detection results  {"meta": {...}, "results": {token: [{sample_token, translation, size (w,l,h),
//                       rotation (w,x,y,z), velocity (vx,vy), detection_name, detection_score,
//                       attribute_name}]}}
//   tracking submission {"meta": {...}, "results": {token: [{sample_token, translation, size,
//                       rotation, velocity, tracking_id, tracking_name, tracking_score}]}}
// Readers validate like the devkit (EvalBoxes.deserialize + load_prediction): a "meta" object,
// every box's sample_token equal to its key, 3/3/4/2-vectors with finite values (velocity may be
// NaN, written as null), positive sizes, finite scores, known class names, ≤ 500 boxes per
// sample. Errors name the file and field: "sub.json: results.<token>[3]: field 'size': ...".
#include <array>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "nova/data/json_spans.hpp"
#include "nova/data/nuscenes_db.hpp"

namespace nova {

struct NuScenesBox {
  std::string sample_token;
  NuVec3 translation{};
  NuVec3 size{};  // w, l, h [m]
  NuQuat rotation{1, 0, 0, 0};
  std::array<double, 2> velocity{0, 0};  // [m/s]; NaN allowed (unknown)
  std::string name;                      // detection_name or tracking_name
  double score = 0;                      // detection_score or tracking_score
  std::string attribute_name;            // detection results only ("" = none)
  std::string tracking_id;               // tracking submissions only
};

struct NuScenesMeta {
  bool use_camera = false, use_lidar = true, use_radar = false, use_map = false, use_external = false;
};

struct NuScenesResults {
  NuScenesMeta meta;
  std::map<std::string, std::vector<NuScenesBox>> results;  // sample token → boxes
};

// The devkit's class lists.
const std::vector<std::string>& nuscenes_detection_names();  // 10 detection classes
const std::vector<std::string>& nuscenes_tracking_names();   // 7 tracking classes
const std::vector<std::string>& nuscenes_attribute_names();
constexpr int kNuScenesMaxBoxesPerSample = 500;

// `allowed_names`: detection_name values accepted; nullptr = the devkit's 10 detection classes;
// an empty set = any non-empty name (open-vocabulary detectors: "suv", "stroller", …).
NuScenesResults read_nuscenes_detections(const std::string& path, const std::set<std::string>* allowed_names = nullptr);
void write_nuscenes_detections(const std::string& path, const NuScenesResults& r);

enum class NuScenesResultKind { Detection, Tracking };

// A result file indexed by sample token: every box is validated once when the index is built
// (errors as read_nuscenes_detections / read_nuscenes_tracking), but only each sample's byte span
// is kept (json_spans.hpp); boxes(token) reads that sample again. So `nova track` holds one
// scene's detections and `nova eval` one scene's tracks, not the file's.
class NuScenesResultIndex {
 public:
  // `allowed_names`: as read_nuscenes_detections takes it (nullptr = the kind's own class list).
  NuScenesResultIndex(const std::string& path, NuScenesResultKind kind, const std::set<std::string>* allowed_names = nullptr);
  const std::string& path() const { return path_; }
  bool has(const std::string& token) const { return spans_.count(token) != 0; }
  const std::unordered_map<std::string, JsonSpan>& samples() const { return spans_; }
  std::vector<NuScenesBox> boxes(const std::string& token) const;

 private:
  std::string path_;
  NuScenesResultKind kind_;
  std::set<std::string> allowed_;
  std::unordered_map<std::string, JsonSpan> spans_;
};

// tracking_name must be one of the 7 tracking classes.
NuScenesResults read_nuscenes_tracking(const std::string& path);
void write_nuscenes_tracking(const std::string& path, const NuScenesResults& r);

// A result file written sample by sample, so that `nova track` holds one scene's results: the
// bytes of json{{"meta", …}, {"results", {token: [boxes], …}}}.dump() + "\n", with samples in the
// order added (write_nuscenes_detections / write_nuscenes_tracking add them sorted by token, as
// the tree would; `nova track` scene by scene — readers key them by token). The file is created at
// once and is complete after finish(); the caller writes it somewhere staged (StagedOutputFolder,
// or a temporary sibling renamed into place), so a run that fails half-way leaves nothing.
class NuScenesResultWriter {
 public:
  NuScenesResultWriter(const std::string& path, NuScenesResultKind kind, const NuScenesMeta& meta = {});
  ~NuScenesResultWriter();
  NuScenesResultWriter(const NuScenesResultWriter&) = delete;
  NuScenesResultWriter& operator=(const NuScenesResultWriter&) = delete;
  void add_sample(const std::string& token, const std::vector<NuScenesBox>& boxes);
  void finish();  // closing brackets, flushed and synced; errors name the file

 private:
  void put(const std::string& text);
  std::string path_;
  NuScenesResultKind kind_;
  std::FILE* file_ = nullptr;
  long samples_ = 0;
};

}  // namespace nova
