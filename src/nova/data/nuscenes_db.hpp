#pragma once
// The nuScenes v1.0 database tables nova reads and writes (DATAROOT/<version>/<table>.json, e.g.
// v1.0-mini/sample.json). Only the fields the devkit's tracking evaluation and our simulator use
// are kept, but the writer emits every field the devkit's NuScenes loader reads, so a database
// written here also loads in Python. All coordinates are in the global frame [m]; sizes are
// w, l, h [m]; rotations are w, x, y, z unit quaternions; timestamps are µs.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "nova/data/json_spans.hpp"

namespace nova {

using NuVec3 = std::array<double, 3>;
using NuQuat = std::array<double, 4>;  // w, x, y, z

struct NuScenesScene {
  std::string token, log_token, name, description;
  int nbr_samples = 0;
  std::string first_sample_token, last_sample_token;
};

struct NuScenesSample {
  std::string token, scene_token;
  std::int64_t timestamp = 0;  // [µs]
  std::string prev, next;      // "" at the ends of the scene
};

struct NuScenesSampleAnnotation {
  std::string token, sample_token, instance_token, visibility_token;
  std::vector<std::string> attribute_tokens;
  NuVec3 translation{};  // box centre, global [m]
  NuVec3 size{};         // w, l, h [m]
  NuQuat rotation{1, 0, 0, 0};
  int num_lidar_pts = 0, num_radar_pts = 0;
  std::string prev, next;
};

struct NuScenesInstance {
  std::string token, category_token;
  int nbr_annotations = 0;
  std::string first_annotation_token, last_annotation_token;
};

struct NuScenesCategory {
  std::string token, name, description;  // name e.g. "vehicle.car", "static_object.bicycle_rack"
};

struct NuScenesSampleData {
  std::string token, sample_token, ego_pose_token, calibrated_sensor_token;
  std::int64_t timestamp = 0;
  std::string fileformat, filename;
  bool is_key_frame = false;
  int width = 0, height = 0;
  std::string prev, next;
};

struct NuScenesEgoPose {
  std::string token;
  std::int64_t timestamp = 0;
  NuVec3 translation{};
  NuQuat rotation{1, 0, 0, 0};
};

struct NuScenesCalibratedSensor {
  std::string token, sensor_token;
  NuVec3 translation{};
  NuQuat rotation{1, 0, 0, 0};
  std::vector<std::vector<double>> camera_intrinsic;  // 3×3 for cameras, empty otherwise
};

struct NuScenesSensor {
  std::string token, channel, modality;  // e.g. "LIDAR_TOP", "lidar"
};

struct NuScenesAttribute {
  std::string token, name, description;
};

struct NuScenesVisibility {
  std::string token, level, description;
};

struct NuScenesLog {
  std::string token, logfile, vehicle, date_captured, location;
};

struct NuScenesMap {
  std::string token, category, filename;
  std::vector<std::string> log_tokens;
};

struct NuScenesDatabase {
  std::vector<NuScenesScene> scene;
  std::vector<NuScenesSample> sample;
  std::vector<NuScenesSampleAnnotation> sample_annotation;
  std::vector<NuScenesInstance> instance;
  std::vector<NuScenesCategory> category;
  std::vector<NuScenesSampleData> sample_data;
  std::vector<NuScenesEgoPose> ego_pose;
  std::vector<NuScenesCalibratedSensor> calibrated_sensor;
  std::vector<NuScenesSensor> sensor;
  std::vector<NuScenesAttribute> attribute;
  std::vector<NuScenesVisibility> visibility;
  std::vector<NuScenesLog> log;
  std::vector<NuScenesMap> map;
};

// Token → row index for every table, plus the reverse links the evaluator needs. Built once
// (linear time); the lookups throw nova::Error naming the table and token when one is missing.
class NuScenesIndex {
 public:
  NuScenesIndex(const NuScenesDatabase& db, std::string version_dir);
  const NuScenesDatabase& db() const { return db_; }

  const NuScenesScene& scene(const std::string& token) const;
  const NuScenesSample& sample(const std::string& token) const;
  const NuScenesInstance& instance(const std::string& token) const;
  const NuScenesCategory& category(const std::string& token) const;
  const NuScenesEgoPose& ego_pose(const std::string& token) const;
  const NuScenesCalibratedSensor& calibrated_sensor(const std::string& token) const;
  const NuScenesSensor& sensor(const std::string& token) const;
  const NuScenesAttribute& attribute(const std::string& token) const;
  const NuScenesScene* find_scene_by_name(const std::string& name) const;  // nullptr if absent
  bool has_sample(const std::string& token) const { return sample_.count(token) != 0; }

  // Sample tokens of a scene in time order (first_sample_token, then next links).
  std::vector<std::string> scene_samples(const NuScenesScene& scene) const;
  // Annotations of a sample (table order).
  const std::vector<int>& sample_annotations(const std::string& sample_token) const;
  // Category name ("vehicle.car") of an annotation via instance → category.
  const std::string& annotation_category(const NuScenesSampleAnnotation& ann) const;
  // The ego pose of the sample's LIDAR_TOP key frame (channel via calibrated_sensor → sensor).
  const NuScenesEgoPose& lidar_top_pose(const std::string& sample_token) const;

 private:
  const NuScenesDatabase& db_;
  std::string dir_;  // for error messages
  std::unordered_map<std::string, int> scene_, sample_, instance_, category_, ego_pose_, calibrated_sensor_,
      sensor_, attribute_, scene_name_;
  std::unordered_map<std::string, std::vector<int>> anns_of_sample_;
  std::unordered_map<std::string, int> lidar_sd_of_sample_;
};

// Reads DATAROOT/<version>/*.json, each table record by record (never a whole table's JSON tree).
// `tables`: only these (names as nuscenes_table_names() lists them; empty = all), the others left
// empty — `nova track` needs scene and sample alone, not the 1 GB of sample_data.json of a full
// release. Every table read must exist. Throws nova::Error "<file>: record N: field 'x': ..." on
// malformed JSON or missing/mistyped fields.
NuScenesDatabase read_nuscenes_database(const std::string& dataroot, const std::string& version,
                                        const std::vector<std::string>& tables = {});
const std::vector<std::string>& nuscenes_table_names();  // the 13 tables of NuScenesDatabase

// The large tables scanned record by record, each record parsed and checked as
// read_nuscenes_database does, for readers that keep less than every record (`nova eval` keeps
// each annotation's byte span and reads a scene's annotations when it evaluates that scene).
void scan_nuscenes_sample_annotations(
    const std::string& dataroot, const std::string& version,
    const std::function<void(std::size_t record, const JsonSpan& span, const NuScenesSampleAnnotation& annotation)>& fn);
// `count` consecutive annotations scanned earlier, from record `first_record` on, read again from
// the span that covers them all (first record's first byte to the last one's last; errors name
// the record).
std::vector<NuScenesSampleAnnotation> read_nuscenes_sample_annotations(const std::string& dataroot, const std::string& version,
                                                                      std::size_t first_record, std::size_t count,
                                                                      const JsonSpan& span);
void scan_nuscenes_sample_data(const std::string& dataroot, const std::string& version,
                               const std::function<void(const NuScenesSampleData&)>& fn);
void scan_nuscenes_ego_poses(const std::string& dataroot, const std::string& version,
                             const std::function<void(const NuScenesEgoPose&)>& fn);

// Writes DATAROOT/<version>/*.json (folders created). Each table is serialized in memory
// first and written atomically.
void write_nuscenes_database(const std::string& dataroot, const std::string& version, const NuScenesDatabase& db);

}  // namespace nova
