#include "nova/data/nuscenes_db.hpp"

#include <algorithm>
#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/json_spans.hpp"
#include "nova/data/nuscenes_json.hpp"

namespace nova {
namespace fs = std::filesystem;
using nujson::json;
using nujson::Where;

namespace {

// Reads one table file (a JSON array of records) and converts each record with `fn` as it is parsed.
template <typename Row, typename Fn>
std::vector<Row> read_table(const fs::path& dir, const std::string& table, bool wanted, Fn fn) {
  if (!wanted) return {};
  const std::string path = (dir / (table + ".json")).string();
  if (!fs::exists(path)) throw Error(path + ": missing nuScenes table '" + table + "'");
  // Record by record: the whole table's JSON tree (~7x the file) is never built.
  std::vector<Row> rows;
  nujson::for_each_record(path, [&](const json& record, std::size_t i) {
    rows.push_back(fn(record, Where{path, "record " + std::to_string(i)}));
  });
  return rows;
}

json quat_json(const NuQuat& q) { return json::array({q[0], q[1], q[2], q[3]}); }
json vec_json(const NuVec3& v) { return json::array({v[0], v[1], v[2]}); }

template <typename Row, typename Fn>
void add_table(std::vector<std::pair<std::string, std::string>>& files, const fs::path& dir, const std::string& table,
               const std::vector<Row>& rows, Fn fn) {
  json j = json::array();
  for (const auto& r : rows) j.push_back(fn(r));
  files.emplace_back((dir / (table + ".json")).string(), j.dump(0) + "\n");
}

template <typename Map>
int lookup(const Map& m, const std::string& token, const std::string& dir, const char* table) {
  auto it = m.find(token);
  if (it == m.end()) throw Error(dir + "/" + table + ".json: no record with token '" + token + "'");
  return it->second;
}

template <typename Rows>
void index_tokens(std::unordered_map<std::string, int>& m, const Rows& rows, const std::string& dir, const char* table) {
  m.reserve(rows.size());
  for (size_t i = 0; i < rows.size(); ++i)
    if (!m.emplace(rows[i].token, static_cast<int>(i)).second)
      throw Error(dir + "/" + table + ".json: record " + std::to_string(i) + ": duplicate token '" + rows[i].token + "'");
}

NuScenesSampleAnnotation parse_sample_annotation(const json& r, const Where& w) {
  using namespace nujson;
  NuScenesSampleAnnotation a;
  a.token = get_string(r, "token", w);
  a.sample_token = get_string(r, "sample_token", w);
  a.instance_token = get_string(r, "instance_token", w);
  a.visibility_token = r.contains("visibility_token") ? get_string_or_empty(r, "visibility_token", w) : "";
  a.attribute_tokens = r.contains("attribute_tokens") ? get_string_list(r, "attribute_tokens", w) : std::vector<std::string>{};
  a.translation = get_finite_array<3>(r, "translation", w);
  a.size = get_finite_array<3>(r, "size", w);
  a.rotation = get_finite_array<4>(r, "rotation", w);
  a.num_lidar_pts = static_cast<int>(get_int(r, "num_lidar_pts", w));
  a.num_radar_pts = static_cast<int>(get_int(r, "num_radar_pts", w));
  a.prev = get_string_or_empty(r, "prev", w);
  a.next = get_string_or_empty(r, "next", w);
  return a;
}

NuScenesSampleData parse_sample_data(const json& r, const Where& w) {
  using namespace nujson;
  NuScenesSampleData s;
  s.token = get_string(r, "token", w);
  s.sample_token = get_string(r, "sample_token", w);
  s.ego_pose_token = get_string(r, "ego_pose_token", w);
  s.calibrated_sensor_token = get_string(r, "calibrated_sensor_token", w);
  s.timestamp = get_int(r, "timestamp", w);
  s.fileformat = r.contains("fileformat") ? get_string_or_empty(r, "fileformat", w) : "";
  s.is_key_frame = get_bool(r, "is_key_frame", w);
  s.height = r.contains("height") && r["height"].is_number_integer() ? static_cast<int>(get_int(r, "height", w)) : 0;
  s.width = r.contains("width") && r["width"].is_number_integer() ? static_cast<int>(get_int(r, "width", w)) : 0;
  s.filename = r.contains("filename") ? get_string_or_empty(r, "filename", w) : "";
  s.prev = r.contains("prev") ? get_string_or_empty(r, "prev", w) : "";
  s.next = r.contains("next") ? get_string_or_empty(r, "next", w) : "";
  return s;
}

NuScenesEgoPose parse_ego_pose(const json& r, const Where& w) {
  using namespace nujson;
  NuScenesEgoPose s;
  s.token = get_string(r, "token", w);
  s.timestamp = get_int(r, "timestamp", w);
  s.rotation = get_finite_array<4>(r, "rotation", w);
  s.translation = get_finite_array<3>(r, "translation", w);
  return s;
}

}  // namespace

const std::vector<std::string>& nuscenes_table_names() {
  static const std::vector<std::string> names = {"scene",    "sample",            "sample_annotation", "instance", "category",
                                                 "sample_data", "ego_pose",       "calibrated_sensor", "sensor",   "attribute",
                                                 "visibility",  "log",            "map"};
  return names;
}

NuScenesDatabase read_nuscenes_database(const std::string& dataroot, const std::string& version,
                                        const std::vector<std::string>& tables) {
  const fs::path dir = fs::path(dataroot) / version;
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": nuScenes version folder not found");
  const auto& known = nuscenes_table_names();
  for (const auto& t : tables)
    NOVA_ASSERT(std::find(known.begin(), known.end(), t) != known.end());  // a caller's typo, not input
  auto wanted = [&](const char* table) {
    return tables.empty() || std::find(tables.begin(), tables.end(), table) != tables.end();
  };
  NuScenesDatabase db;
  using namespace nujson;
  db.scene = read_table<NuScenesScene>(dir, "scene", wanted("scene"), [](const json& r, const Where& w) {
    NuScenesScene s;
    s.token = get_string(r, "token", w);
    s.log_token = get_string(r, "log_token", w);
    s.nbr_samples = static_cast<int>(get_int(r, "nbr_samples", w));
    s.first_sample_token = get_string(r, "first_sample_token", w);
    s.last_sample_token = get_string(r, "last_sample_token", w);
    s.name = get_string(r, "name", w);
    s.description = r.contains("description") ? get_string_or_empty(r, "description", w) : "";
    return s;
  });
  db.sample = read_table<NuScenesSample>(dir, "sample", wanted("sample"), [](const json& r, const Where& w) {
    NuScenesSample s;
    s.token = get_string(r, "token", w);
    s.timestamp = get_int(r, "timestamp", w);
    s.prev = get_string_or_empty(r, "prev", w);
    s.next = get_string_or_empty(r, "next", w);
    s.scene_token = get_string(r, "scene_token", w);
    return s;
  });
  db.sample_annotation = read_table<NuScenesSampleAnnotation>(dir, "sample_annotation", wanted("sample_annotation"), parse_sample_annotation);
  db.instance = read_table<NuScenesInstance>(dir, "instance", wanted("instance"), [](const json& r, const Where& w) {
    NuScenesInstance s;
    s.token = get_string(r, "token", w);
    s.category_token = get_string(r, "category_token", w);
    s.nbr_annotations = static_cast<int>(get_int(r, "nbr_annotations", w));
    s.first_annotation_token = get_string(r, "first_annotation_token", w);
    s.last_annotation_token = get_string(r, "last_annotation_token", w);
    return s;
  });
  db.category = read_table<NuScenesCategory>(dir, "category", wanted("category"), [](const json& r, const Where& w) {
    NuScenesCategory s;
    s.token = get_string(r, "token", w);
    s.name = get_string(r, "name", w);
    s.description = r.contains("description") ? get_string_or_empty(r, "description", w) : "";
    return s;
  });
  db.sample_data = read_table<NuScenesSampleData>(dir, "sample_data", wanted("sample_data"), parse_sample_data);
  db.ego_pose = read_table<NuScenesEgoPose>(dir, "ego_pose", wanted("ego_pose"), parse_ego_pose);
  db.calibrated_sensor = read_table<NuScenesCalibratedSensor>(dir, "calibrated_sensor", wanted("calibrated_sensor"), [](const json& r, const Where& w) {
    NuScenesCalibratedSensor s;
    s.token = get_string(r, "token", w);
    s.sensor_token = get_string(r, "sensor_token", w);
    s.translation = get_finite_array<3>(r, "translation", w);
    s.rotation = get_finite_array<4>(r, "rotation", w);
    if (r.contains("camera_intrinsic")) {
      const json& k = r["camera_intrinsic"];
      if (!k.is_array()) throw Error(w.path + ": " + w.at + ": field 'camera_intrinsic': expected an array");
      for (const auto& row : k) {
        if (!row.is_array()) throw Error(w.path + ": " + w.at + ": field 'camera_intrinsic': expected rows of numbers");
        std::vector<double> v;
        for (const auto& x : row) {
          if (!x.is_number()) throw Error(w.path + ": " + w.at + ": field 'camera_intrinsic': expected numbers");
          v.push_back(x.get<double>());
        }
        s.camera_intrinsic.push_back(std::move(v));
      }
    }
    return s;
  });
  db.sensor = read_table<NuScenesSensor>(dir, "sensor", wanted("sensor"), [](const json& r, const Where& w) {
    return NuScenesSensor{get_string(r, "token", w), get_string(r, "channel", w), get_string(r, "modality", w)};
  });
  db.attribute = read_table<NuScenesAttribute>(dir, "attribute", wanted("attribute"), [](const json& r, const Where& w) {
    return NuScenesAttribute{get_string(r, "token", w), get_string(r, "name", w),
                             r.contains("description") ? get_string_or_empty(r, "description", w) : ""};
  });
  db.visibility = read_table<NuScenesVisibility>(dir, "visibility", wanted("visibility"), [](const json& r, const Where& w) {
    return NuScenesVisibility{get_string(r, "token", w), get_string(r, "level", w),
                              r.contains("description") ? get_string_or_empty(r, "description", w) : ""};
  });
  db.log = read_table<NuScenesLog>(dir, "log", wanted("log"), [](const json& r, const Where& w) {
    NuScenesLog s;
    s.token = get_string(r, "token", w);
    s.logfile = r.contains("logfile") ? get_string_or_empty(r, "logfile", w) : "";
    s.vehicle = r.contains("vehicle") ? get_string_or_empty(r, "vehicle", w) : "";
    s.date_captured = r.contains("date_captured") ? get_string_or_empty(r, "date_captured", w) : "";
    s.location = r.contains("location") ? get_string_or_empty(r, "location", w) : "";
    return s;
  });
  db.map = read_table<NuScenesMap>(dir, "map", wanted("map"), [](const json& r, const Where& w) {
    NuScenesMap s;
    s.token = get_string(r, "token", w);
    s.category = r.contains("category") ? get_string_or_empty(r, "category", w) : "";
    s.filename = r.contains("filename") ? get_string_or_empty(r, "filename", w) : "";
    s.log_tokens = get_string_list(r, "log_tokens", w);
    return s;
  });
  return db;
}

void write_nuscenes_database(const std::string& dataroot, const std::string& version, const NuScenesDatabase& db) {
  const fs::path dir = fs::path(dataroot) / version;
  std::vector<std::pair<std::string, std::string>> files;
  add_table(files, dir, "scene", db.scene, [](const NuScenesScene& s) {
    return json{{"token", s.token}, {"log_token", s.log_token}, {"nbr_samples", s.nbr_samples},
                {"first_sample_token", s.first_sample_token}, {"last_sample_token", s.last_sample_token},
                {"name", s.name}, {"description", s.description}};
  });
  add_table(files, dir, "sample", db.sample, [](const NuScenesSample& s) {
    return json{{"token", s.token}, {"timestamp", s.timestamp}, {"prev", s.prev}, {"next", s.next},
                {"scene_token", s.scene_token}};
  });
  add_table(files, dir, "sample_annotation", db.sample_annotation, [](const NuScenesSampleAnnotation& a) {
    return json{{"token", a.token}, {"sample_token", a.sample_token}, {"instance_token", a.instance_token},
                {"visibility_token", a.visibility_token}, {"attribute_tokens", a.attribute_tokens},
                {"translation", vec_json(a.translation)}, {"size", vec_json(a.size)},
                {"rotation", quat_json(a.rotation)}, {"prev", a.prev}, {"next", a.next},
                {"num_lidar_pts", a.num_lidar_pts}, {"num_radar_pts", a.num_radar_pts}};
  });
  add_table(files, dir, "instance", db.instance, [](const NuScenesInstance& s) {
    return json{{"token", s.token}, {"category_token", s.category_token}, {"nbr_annotations", s.nbr_annotations},
                {"first_annotation_token", s.first_annotation_token},
                {"last_annotation_token", s.last_annotation_token}};
  });
  add_table(files, dir, "category", db.category, [](const NuScenesCategory& s) {
    return json{{"token", s.token}, {"name", s.name}, {"description", s.description}};
  });
  add_table(files, dir, "sample_data", db.sample_data, [](const NuScenesSampleData& s) {
    return json{{"token", s.token}, {"sample_token", s.sample_token}, {"ego_pose_token", s.ego_pose_token},
                {"calibrated_sensor_token", s.calibrated_sensor_token}, {"timestamp", s.timestamp},
                {"fileformat", s.fileformat}, {"is_key_frame", s.is_key_frame}, {"height", s.height},
                {"width", s.width}, {"filename", s.filename}, {"prev", s.prev}, {"next", s.next}};
  });
  add_table(files, dir, "ego_pose", db.ego_pose, [](const NuScenesEgoPose& s) {
    return json{{"token", s.token}, {"timestamp", s.timestamp}, {"rotation", quat_json(s.rotation)},
                {"translation", vec_json(s.translation)}};
  });
  add_table(files, dir, "calibrated_sensor", db.calibrated_sensor, [](const NuScenesCalibratedSensor& s) {
    return json{{"token", s.token}, {"sensor_token", s.sensor_token}, {"translation", vec_json(s.translation)},
                {"rotation", quat_json(s.rotation)}, {"camera_intrinsic", s.camera_intrinsic}};
  });
  add_table(files, dir, "sensor", db.sensor, [](const NuScenesSensor& s) {
    return json{{"token", s.token}, {"channel", s.channel}, {"modality", s.modality}};
  });
  add_table(files, dir, "attribute", db.attribute, [](const NuScenesAttribute& s) {
    return json{{"token", s.token}, {"name", s.name}, {"description", s.description}};
  });
  add_table(files, dir, "visibility", db.visibility, [](const NuScenesVisibility& s) {
    return json{{"token", s.token}, {"level", s.level}, {"description", s.description}};
  });
  add_table(files, dir, "log", db.log, [](const NuScenesLog& s) {
    return json{{"token", s.token}, {"logfile", s.logfile}, {"vehicle", s.vehicle},
                {"date_captured", s.date_captured}, {"location", s.location}};
  });
  add_table(files, dir, "map", db.map, [](const NuScenesMap& s) {
    return json{{"token", s.token}, {"category", s.category}, {"filename", s.filename}, {"log_tokens", s.log_tokens}};
  });
  fs::create_directories(dir);
  for (const auto& [path, text] : files) write_file_atomic(path, text);
}

NuScenesIndex::NuScenesIndex(const NuScenesDatabase& db, std::string version_dir) : db_(db), dir_(std::move(version_dir)) {
  index_tokens(scene_, db.scene, dir_, "scene");
  index_tokens(sample_, db.sample, dir_, "sample");
  index_tokens(instance_, db.instance, dir_, "instance");
  index_tokens(category_, db.category, dir_, "category");
  index_tokens(ego_pose_, db.ego_pose, dir_, "ego_pose");
  index_tokens(calibrated_sensor_, db.calibrated_sensor, dir_, "calibrated_sensor");
  index_tokens(sensor_, db.sensor, dir_, "sensor");
  index_tokens(attribute_, db.attribute, dir_, "attribute");
  for (size_t i = 0; i < db.scene.size(); ++i) scene_name_.emplace(db.scene[i].name, static_cast<int>(i));
  for (size_t i = 0; i < db.sample_annotation.size(); ++i)
    anns_of_sample_[db.sample_annotation[i].sample_token].push_back(static_cast<int>(i));
  for (size_t i = 0; i < db.sample_data.size(); ++i) {
    const auto& sd = db.sample_data[i];
    if (!sd.is_key_frame) continue;
    const auto& cs = calibrated_sensor(sd.calibrated_sensor_token);
    if (sensor(cs.sensor_token).channel == "LIDAR_TOP") lidar_sd_of_sample_[sd.sample_token] = static_cast<int>(i);
  }
}

const NuScenesScene& NuScenesIndex::scene(const std::string& t) const { return db_.scene[lookup(scene_, t, dir_, "scene")]; }
const NuScenesSample& NuScenesIndex::sample(const std::string& t) const { return db_.sample[lookup(sample_, t, dir_, "sample")]; }
const NuScenesInstance& NuScenesIndex::instance(const std::string& t) const {
  return db_.instance[lookup(instance_, t, dir_, "instance")];
}
const NuScenesCategory& NuScenesIndex::category(const std::string& t) const {
  return db_.category[lookup(category_, t, dir_, "category")];
}
const NuScenesEgoPose& NuScenesIndex::ego_pose(const std::string& t) const {
  return db_.ego_pose[lookup(ego_pose_, t, dir_, "ego_pose")];
}
const NuScenesCalibratedSensor& NuScenesIndex::calibrated_sensor(const std::string& t) const {
  return db_.calibrated_sensor[lookup(calibrated_sensor_, t, dir_, "calibrated_sensor")];
}
const NuScenesSensor& NuScenesIndex::sensor(const std::string& t) const { return db_.sensor[lookup(sensor_, t, dir_, "sensor")]; }
const NuScenesAttribute& NuScenesIndex::attribute(const std::string& t) const {
  return db_.attribute[lookup(attribute_, t, dir_, "attribute")];
}

const NuScenesScene* NuScenesIndex::find_scene_by_name(const std::string& name) const {
  auto it = scene_name_.find(name);
  return it == scene_name_.end() ? nullptr : &db_.scene[it->second];
}

std::vector<std::string> NuScenesIndex::scene_samples(const NuScenesScene& s) const {
  std::vector<std::string> out;
  std::string tok = s.first_sample_token;
  while (!tok.empty()) {
    const NuScenesSample& smp = sample(tok);
    if (smp.scene_token != s.token)
      throw Error(dir_ + "/sample.json: sample '" + tok + "' is linked from scene '" + s.name + "' but belongs to another scene");
    out.push_back(tok);
    if (out.size() > db_.sample.size()) throw Error(dir_ + "/sample.json: 'next' links of scene '" + s.name + "' form a cycle");
    tok = smp.next;
  }
  return out;
}

const std::vector<int>& NuScenesIndex::sample_annotations(const std::string& sample_token) const {
  static const std::vector<int> none;
  auto it = anns_of_sample_.find(sample_token);
  return it == anns_of_sample_.end() ? none : it->second;
}

const std::string& NuScenesIndex::annotation_category(const NuScenesSampleAnnotation& ann) const {
  return category(instance(ann.instance_token).category_token).name;
}

const NuScenesEgoPose& NuScenesIndex::lidar_top_pose(const std::string& sample_token) const {
  auto it = lidar_sd_of_sample_.find(sample_token);
  if (it == lidar_sd_of_sample_.end())
    throw Error(dir_ + "/sample_data.json: sample '" + sample_token + "' has no LIDAR_TOP key frame");
  return ego_pose(db_.sample_data[it->second].ego_pose_token);
}

namespace {

std::string table_path(const std::string& dataroot, const std::string& version, const std::string& table) {
  const std::string path = (fs::path(dataroot) / version / (table + ".json")).string();
  if (!fs::exists(path)) throw Error(path + ": missing nuScenes table '" + table + "'");
  return path;
}

template <typename Row, typename Fn, typename Parse>
void scan_table(const std::string& path, Parse parse, const Fn& fn) {
  scan_json_array(path, [&](std::size_t i, const JsonSpan& span, std::string_view text) {
    fn(i, span, parse(nujson::parse_record(text, path, span.offset), Where{path, "record " + std::to_string(i)}));
  });
}

}  // namespace

void scan_nuscenes_sample_annotations(
    const std::string& dataroot, const std::string& version,
    const std::function<void(std::size_t, const JsonSpan&, const NuScenesSampleAnnotation&)>& fn) {
  scan_table<NuScenesSampleAnnotation>(table_path(dataroot, version, "sample_annotation"), parse_sample_annotation, fn);
}

std::vector<NuScenesSampleAnnotation> read_nuscenes_sample_annotations(const std::string& dataroot, const std::string& version,
                                                                      std::size_t first_record, std::size_t count,
                                                                      const JsonSpan& span) {
  const std::string path = (fs::path(dataroot) / version / "sample_annotation.json").string();
  const std::string text = read_span(path, span);
  // The records of the run, split at their outer braces (the scan checked the brackets, commas
  // and strings between them; a file changed since is caught by the count or the strict parse).
  std::vector<NuScenesSampleAnnotation> out;
  int depth = 0;
  bool in_string = false, escaped = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size() && out.size() < count; ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (depth++ == 0) start = i;
    } else if ((c == '}' || c == ']') && --depth == 0) {
      const std::size_t record = first_record + out.size();
      out.push_back(parse_sample_annotation(
          nujson::parse_record(std::string_view(text).substr(start, i + 1 - start), path, span.offset + start),
          Where{path, "record " + std::to_string(record)}));
    }
  }
  if (out.size() != count) throw Error(path + ": the file changed while it was read (records " + std::to_string(first_record) + "+)");
  return out;
}

void scan_nuscenes_sample_data(const std::string& dataroot, const std::string& version,
                               const std::function<void(const NuScenesSampleData&)>& fn) {
  scan_table<NuScenesSampleData>(table_path(dataroot, version, "sample_data"), parse_sample_data,
                                 [&](std::size_t, const JsonSpan&, const NuScenesSampleData& r) { fn(r); });
}

void scan_nuscenes_ego_poses(const std::string& dataroot, const std::string& version,
                             const std::function<void(const NuScenesEgoPose&)>& fn) {
  scan_table<NuScenesEgoPose>(table_path(dataroot, version, "ego_pose"), parse_ego_pose,
                              [&](std::size_t, const JsonSpan&, const NuScenesEgoPose& r) { fn(r); });
}

}  // namespace nova
