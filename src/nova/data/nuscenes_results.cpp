#include "nova/data/nuscenes_results.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <functional>
#include <limits>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/json_spans.hpp"
#include "nova/data/nuscenes_json.hpp"

namespace nova {
using nujson::json;
using nujson::Where;

const std::vector<std::string>& nuscenes_detection_names() {
  static const std::vector<std::string> n = {"car",        "truck",   "bus",     "trailer",       "construction_vehicle",
                                             "pedestrian", "motorcycle", "bicycle", "traffic_cone", "barrier"};
  return n;
}

const std::vector<std::string>& nuscenes_tracking_names() {
  static const std::vector<std::string> n = {"bicycle", "bus", "car", "motorcycle", "pedestrian", "trailer", "truck"};
  return n;
}

const std::vector<std::string>& nuscenes_attribute_names() {
  static const std::vector<std::string> n = {"pedestrian.moving",    "pedestrian.sitting_lying_down",
                                             "pedestrian.standing",  "cycle.with_rider",
                                             "cycle.without_rider",  "vehicle.moving",
                                             "vehicle.parked",       "vehicle.stopped"};
  return n;
}

namespace {

using Kind = NuScenesResultKind;

std::array<double, 2> read_velocity(const json& obj, const Where& w) {
  const json& v = nujson::member(obj, "velocity", w);
  if (!v.is_array() || v.size() != 2)
    throw Error(w.path + ": " + w.at + ": field 'velocity': expected an array of 2 numbers");
  std::array<double, 2> out{};
  for (size_t i = 0; i < 2; ++i) {
    if (v[i].is_null()) out[i] = std::numeric_limits<double>::quiet_NaN();  // NaN as JSON writes it
    else if (v[i].is_number()) out[i] = v[i].get<double>();
    else throw Error(w.path + ": " + w.at + ": field 'velocity': element " + std::to_string(i) + " is not a number");
  }
  return out;
}

// One sample's boxes (`boxes`: the JSON value under results.<token>), validated.
std::vector<NuScenesBox> sample_boxes(const json& boxes, const std::string& token, const std::string& path, Kind kind,
                                      const std::set<std::string>& allowed) {
  if (!boxes.is_array()) throw Error(path + ": results." + token + ": expected an array of boxes");
  if (boxes.size() > static_cast<size_t>(kNuScenesMaxBoxesPerSample))
    throw Error(path + ": results." + token + ": " + std::to_string(boxes.size()) + " boxes, at most " +
                std::to_string(kNuScenesMaxBoxesPerSample) + " per sample");
  const char* name_key = kind == Kind::Detection ? "detection_name" : "tracking_name";
  const char* score_key = kind == Kind::Detection ? "detection_score" : "tracking_score";
  std::vector<NuScenesBox> out;
  out.reserve(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Where w{path, "results." + token + "[" + std::to_string(i) + "]"};
    const json& b = boxes[i];
    NuScenesBox box;
    box.sample_token = nujson::get_string(b, "sample_token", w);
    if (box.sample_token != token)
      throw Error(path + ": " + w.at + ": field 'sample_token': '" + box.sample_token + "' differs from its key");
    box.translation = nujson::get_finite_array<3>(b, "translation", w);
    box.size = nujson::get_finite_array<3>(b, "size", w);
    for (double s : box.size)
      if (!(s > 0)) throw Error(path + ": " + w.at + ": field 'size': sizes must be positive");
    box.rotation = nujson::get_finite_array<4>(b, "rotation", w);
    if (box.rotation[0] == 0 && box.rotation[1] == 0 && box.rotation[2] == 0 && box.rotation[3] == 0)
      throw Error(path + ": " + w.at + ": field 'rotation': zero quaternion");
    box.velocity = b.contains("velocity") ? read_velocity(b, w) : std::array<double, 2>{0, 0};
    box.name = nujson::get_string(b, name_key, w);
    if (box.name.empty()) throw Error(path + ": " + w.at + ": field '" + name_key + "': empty class name");
    if (!allowed.empty() && !allowed.count(box.name)) throw Error(path + ": " + w.at + ": field '" + name_key + "': unknown class '" + box.name + "'");
    box.score = nujson::get_finite(b, score_key, w);
    if (kind == Kind::Detection) {
      box.attribute_name = b.contains("attribute_name") ? nujson::get_string(b, "attribute_name", w) : "";
      const auto& attrs = nuscenes_attribute_names();
      if (!box.attribute_name.empty() && std::find(attrs.begin(), attrs.end(), box.attribute_name) == attrs.end())
        throw Error(path + ": " + w.at + ": field 'attribute_name': unknown attribute '" + box.attribute_name + "'");
    } else {
      const json& id = nujson::member(b, "tracking_id", w);
      if (id.is_string()) box.tracking_id = id.get<std::string>();
      else if (id.is_number_integer()) box.tracking_id = std::to_string(id.get<long long>());
      else throw Error(path + ": " + w.at + ": field 'tracking_id': expected a string or an integer");
    }
    out.push_back(std::move(box));
  }
  return out;
}

// Scans a result file sample by sample (json_spans.hpp), never holding its tree: on_sample(token,
// span, boxes) for each sample, every box validated; returns the meta.
NuScenesMeta scan_results(const std::string& path, Kind kind, const std::set<std::string>& allowed,
                          const std::function<void(const std::string&, const JsonSpan&, std::vector<NuScenesBox>)>& on_sample) {
  NuScenesMeta meta;
  bool has_meta = false, has_results = false;
  scan_json_object(
      path, "results",
      [&](const std::string& key, std::string_view text) {
        if (key == "results") {
          if (!text.empty()) throw Error(path + ": field 'results': expected an object keyed by sample token");
          has_results = true;  // its members were streamed to on_inner
        } else if (key == "meta") {
          const json m = nujson::parse_record(text, path, 0);
          if (!m.is_object()) throw Error(path + ": field 'meta': expected an object");
          const Where wm{path, "meta"};
          auto flag = [&](const char* k, bool& v) {
            if (m.contains(k)) v = nujson::get_bool(m, k, wm);
          };
          flag("use_camera", meta.use_camera);
          flag("use_lidar", meta.use_lidar);
          flag("use_radar", meta.use_radar);
          flag("use_map", meta.use_map);
          flag("use_external", meta.use_external);
          has_meta = true;
        }
      },
      [&](const std::string& token, const JsonSpan& span, std::string_view text) {
        on_sample(token, span, sample_boxes(nujson::parse_record(text, path, span.offset), token, path, kind, allowed));
      });
  if (!has_meta) throw Error(path + ": field 'meta': missing");
  if (!has_results) throw Error(path + ": field 'results': missing");
  return meta;
}

NuScenesResults read_results(const std::string& path, Kind kind, const std::set<std::string>& allowed) {
  NuScenesResults r;
  r.meta = scan_results(path, kind, allowed, [&](const std::string& token, const JsonSpan&, std::vector<NuScenesBox> boxes) {
    r.results.emplace(token, std::move(boxes));
  });
  return r;
}

json vec(const NuVec3& v) { return json::array({v[0], v[1], v[2]}); }

json boxes_json(const std::vector<NuScenesBox>& boxes, Kind kind) {
  json arr = json::array();
  for (const auto& b : boxes) {
    json o = {{"sample_token", b.sample_token},
              {"translation", vec(b.translation)},
              {"size", vec(b.size)},
              {"rotation", json::array({b.rotation[0], b.rotation[1], b.rotation[2], b.rotation[3]})},
              {"velocity", json::array({b.velocity[0], b.velocity[1]})}};  // NaN → null
    if (kind == Kind::Detection) {
      o["detection_name"] = b.name;
      o["detection_score"] = b.score;
      o["attribute_name"] = b.attribute_name;
    } else {
      o["tracking_id"] = b.tracking_id;
      o["tracking_name"] = b.name;
      o["tracking_score"] = b.score;
    }
    arr.push_back(std::move(o));
  }
  return arr;
}

json meta_json(const NuScenesMeta& m) {
  return {{"use_camera", m.use_camera}, {"use_lidar", m.use_lidar}, {"use_radar", m.use_radar},
          {"use_map", m.use_map},       {"use_external", m.use_external}};
}

// The whole file through the streaming writer, into a temporary sibling renamed into place (a
// symlink, device or folder at `path` is refused first, as write_file_atomic does).
void write_results(const std::string& path, const NuScenesResults& r, Kind kind) {
  require_replaceable_output(path);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    NuScenesResultWriter w(tmp, kind, r.meta);
    for (const auto& [token, boxes] : r.results) w.add_sample(token, boxes);  // sorted by token
    w.finish();
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot rename temporary file into place");
  }
}

}  // namespace

static const std::set<std::string>& detection_name_set() {
  static const std::set<std::string> names(nuscenes_detection_names().begin(), nuscenes_detection_names().end());
  return names;
}

static const std::set<std::string>& tracking_name_set() {
  static const std::set<std::string> names(nuscenes_tracking_names().begin(), nuscenes_tracking_names().end());
  return names;
}

NuScenesResultIndex::NuScenesResultIndex(const std::string& path, NuScenesResultKind kind, const std::set<std::string>* allowed_names)
    : path_(path),
      kind_(kind),
      allowed_(allowed_names ? *allowed_names : kind == Kind::Detection ? detection_name_set() : tracking_name_set()) {
  scan_results(path, kind_, allowed_, [&](const std::string& token, const JsonSpan& span, std::vector<NuScenesBox>) {
    spans_.emplace(token, span);
  });
}

std::vector<NuScenesBox> NuScenesResultIndex::boxes(const std::string& token) const {
  auto it = spans_.find(token);
  NOVA_ASSERT(it != spans_.end());
  const std::string text = read_span(path_, it->second);
  return sample_boxes(nujson::parse_record(text, path_, it->second.offset), token, path_, kind_, allowed_);
}

NuScenesResults read_nuscenes_detections(const std::string& path, const std::set<std::string>* allowed_names) {
  return read_results(path, Kind::Detection, allowed_names ? *allowed_names : detection_name_set());
}

void write_nuscenes_detections(const std::string& path, const NuScenesResults& r) { write_results(path, r, Kind::Detection); }

NuScenesResults read_nuscenes_tracking(const std::string& path) { return read_results(path, Kind::Tracking, tracking_name_set()); }

void write_nuscenes_tracking(const std::string& path, const NuScenesResults& r) { write_results(path, r, Kind::Tracking); }

NuScenesResultWriter::NuScenesResultWriter(const std::string& path, NuScenesResultKind kind, const NuScenesMeta& meta)
    : path_(path), kind_(kind) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw Error(path + ": cannot create: " + std::strerror(errno));
  // The bytes json{{"meta", …}, {"results", …}}.dump() writes, one member at a time.
  put("{\"meta\":" + meta_json(meta).dump() + ",\"results\":{");
}

NuScenesResultWriter::~NuScenesResultWriter() {
  if (file_) std::fclose(file_);
}

void NuScenesResultWriter::add_sample(const std::string& token, const std::vector<NuScenesBox>& boxes) {
  NOVA_ASSERT(file_ != nullptr);
  put((samples_++ ? "," : "") + json(token).dump() + ":" + boxes_json(boxes, kind_).dump());
}

void NuScenesResultWriter::finish() {
  NOVA_ASSERT(file_ != nullptr);
  put("}}\n");
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) || ::fsync(fileno(file_)) != 0;
  const int e = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) throw Error(path_ + ": write failed: " + std::strerror(e));
}

void NuScenesResultWriter::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw Error(path_ + ": write failed: " + std::strerror(errno));
}

}  // namespace nova
