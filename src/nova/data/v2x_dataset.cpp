#include "nova/data/v2x_dataset.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/json_spans.hpp"
#include "nova/data/strict_json.hpp"

namespace nova {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Where {
  const std::string& path;
  std::string field;
  Where at(const std::string& key) const { return {path, field.empty() ? key : field + "." + key}; }
  Where at(size_t i) const { return {path, field + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void fail(const std::string& msg) const {
    throw Error(path + ": " + (field.empty() ? "" : field + ": ") + msg);
  }
};

const json& member(const json& j, const std::string& key, const Where& w) {
  if (!j.is_object()) w.fail("expected an object");
  auto it = j.find(key);
  if (it == j.end()) w.at(key).fail("missing");
  return *it;
}

// Numbers in DAIR-V2X files are sometimes written as strings ("1.52"): accept both.
double number(const json& j, const Where& w) {
  double v;
  if (j.is_number()) {
    v = j.get<double>();
  } else if (j.is_string()) {
    const std::string s = j.get<std::string>();
    const FieldContext ctx{w.path, 0};
    try {
      v = parse_finite(s, ctx, w.field);
    } catch (const Error&) {
      w.fail("expected a number, got '" + s + "'");
    }
  } else {
    w.fail("expected a number");
  }
  if (!std::isfinite(v)) w.fail("not finite");
  return v;
}

std::string text(const json& j, const Where& w) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  w.fail("expected a string");
}

json parse_file(const std::string& path) { return parse_json_strict(read_text_file(path), path); }

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// Fields shared by labels and detections.
struct V2xObject {
  std::string type;
  Box3D box;
  Box2D box2d;
  double alpha = 0;
  int truncated = 0, occluded = 0;
};

V2xObject parse_object(const json& j, const Where& w) {
  V2xObject o;
  o.type = text(member(j, "type", w), w.at("type"));
  if (o.type.empty()) w.at("type").fail("empty");
  const Where wd = w.at("3d_dimensions"), wl = w.at("3d_location");
  const json& d = member(j, "3d_dimensions", w);
  const json& l = member(j, "3d_location", w);
  o.box.h = number(member(d, "h", wd), wd.at("h"));
  o.box.w = number(member(d, "w", wd), wd.at("w"));
  o.box.l = number(member(d, "l", wd), wd.at("l"));
  if (o.box.h <= 0 || o.box.w <= 0 || o.box.l <= 0) wd.fail("non-positive box size");
  o.box.x = number(member(l, "x", wl), wl.at("x"));
  o.box.y = number(member(l, "y", wl), wl.at("y"));
  o.box.z = number(member(l, "z", wl), wl.at("z"));
  o.box.yaw = number(member(j, "rotation", w), w.at("rotation"));
  if (j.contains("2d_box")) {
    const Where wb = w.at("2d_box");
    const json& b = j["2d_box"];
    o.box2d = {number(member(b, "xmin", wb), wb.at("xmin")), number(member(b, "ymin", wb), wb.at("ymin")),
               number(member(b, "xmax", wb), wb.at("xmax")), number(member(b, "ymax", wb), wb.at("ymax"))};
  }
  if (j.contains("alpha")) o.alpha = number(j["alpha"], w.at("alpha"));
  if (j.contains("truncated_state")) o.truncated = static_cast<int>(number(j["truncated_state"], w.at("truncated_state")));
  if (j.contains("occluded_state")) o.occluded = static_cast<int>(number(j["occluded_state"], w.at("occluded_state")));
  return o;
}

json object_json(const std::string& token, const std::string& type, const Box3D& b, const Box2D& b2, double alpha,
                 int truncated, int occluded) {
  json j;
  j["token"] = token;
  j["type"] = type;
  j["truncated_state"] = truncated;
  j["occluded_state"] = occluded;
  j["alpha"] = alpha;
  j["2d_box"] = {{"xmin", b2.x1}, {"ymin", b2.y1}, {"xmax", b2.x2}, {"ymax", b2.y2}};
  j["3d_dimensions"] = {{"h", b.h}, {"w", b.w}, {"l", b.l}};
  j["3d_location"] = {{"x", b.x}, {"y", b.y}, {"z", b.z}};
  j["rotation"] = b.yaw;
  return j;
}

std::string pad6(long v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06ld", v);
  return buf;
}

const json& array_doc(const json& doc, const Where& w) {
  if (!doc.is_array()) w.fail("expected a JSON array of objects");
  return doc;
}

}  // namespace

std::vector<V2xFrameInfo> read_v2x_data_info(const std::string& path) {
  // Record by record (json_spans.hpp): the file's JSON tree (~7x the file, one record per frame of
  // the dataset) is never built.
  const Where root{path, ""};
  std::vector<V2xFrameInfo> out;
  scan_json_array(path, [&](std::size_t i, const JsonSpan& span, std::string_view record) {
    const Where w = root.at(i);
    const json rec = parse_json_strict(record, path, span.offset);
    V2xFrameInfo f;
    f.frame_id = text(member(rec, "frame_id", w), w.at("frame_id"));
    f.sequence_id = text(member(rec, "sequence_id", w), w.at("sequence_id"));
    if (f.frame_id.empty() || f.frame_id.find('/') != std::string::npos) w.at("frame_id").fail("not a plain id");
    if (f.sequence_id.empty() || f.sequence_id.find('/') != std::string::npos)
      w.at("sequence_id").fail("not a plain id");
    const Where wt = w.at("pointcloud_timestamp");
    const json& ts = member(rec, "pointcloud_timestamp", w);
    if (ts.is_number_integer()) {
      f.pointcloud_timestamp = ts.get<long long>();
    } else {
      const std::string s = text(ts, wt);
      if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        wt.fail("expected an integer timestamp, got '" + s + "'");
      f.pointcloud_timestamp = std::stoll(s);
    }
    if (rec.contains("label_lidar_std_path"))
      f.label_lidar_std_path = text(rec["label_lidar_std_path"], w.at("label_lidar_std_path"));
    if (rec.contains("intersection_loc")) f.intersection_loc = text(rec["intersection_loc"], w.at("intersection_loc"));
    out.push_back(std::move(f));
  });
  return out;
}

std::string format_v2x_data_info(const std::vector<V2xFrameInfo>& frames) {
  // Sequence extents for start/end_frame_id and num_frames.
  std::map<std::string, std::pair<std::string, std::string>> ext;
  std::map<std::string, int> count;
  for (const auto& f : frames) {
    auto it = ext.find(f.sequence_id);
    if (it == ext.end()) ext[f.sequence_id] = {f.frame_id, f.frame_id};
    else it->second.second = f.frame_id;
    ++count[f.sequence_id];
  }
  json arr = json::array();
  for (const auto& f : frames) {
    const std::string id = f.frame_id;
    json j;
    j["image_path"] = "image/" + id + ".jpg";
    j["pointcloud_path"] = "velodyne/" + id + ".pcd";
    j["calib_camera_intrinsic_path"] = "calib/camera_intrinsic/" + id + ".json";
    j["calib_lidar_to_camera_path"] = "calib/lidar_to_camera/" + id + ".json";
    j["calib_lidar_to_novatel_path"] = "calib/lidar_to_novatel/" + id + ".json";
    j["calib_novatel_to_world_path"] = "calib/novatel_to_world/" + id + ".json";
    j["label_camera_std_path"] = "label/camera/" + id + ".json";
    j["label_lidar_std_path"] = f.label_lidar_std_path.empty() ? "label/lidar/" + id + ".json" : f.label_lidar_std_path;
    j["intersection_loc"] = f.intersection_loc;
    j["image_timestamp"] = std::to_string(f.pointcloud_timestamp);
    j["pointcloud_timestamp"] = std::to_string(f.pointcloud_timestamp);
    j["frame_id"] = id;
    j["start_frame_id"] = ext[f.sequence_id].first;
    j["end_frame_id"] = ext[f.sequence_id].second;
    j["num_frames"] = std::to_string(count[f.sequence_id]);
    j["sequence_id"] = f.sequence_id;
    arr.push_back(std::move(j));
  }
  return arr.dump(1) + "\n";
}

std::vector<GtObject> read_v2x_labels(const std::string& path, const ClassSplit& split, int frame,
                                      std::map<std::string, int>& named_ids) {
  const json doc = parse_file(path);
  const Where root{path, ""};
  const json& arr = array_doc(doc, root);
  std::vector<GtObject> out;
  for (size_t i = 0; i < arr.size(); ++i) {
    const Where w = root.at(i);
    const V2xObject o = parse_object(arr[i], w);
    GtObject g;
    g.frame = frame;
    g.type = o.type;
    g.label = split.canonical(o.type);
    const std::string tid = text(member(arr[i], "track_id", w), w.at("track_id"));
    if (tid.empty()) w.at("track_id").fail("empty");
    if (all_digits(tid)) {
      g.track_id = std::stoi(tid);
    } else {
      auto it = named_ids.try_emplace(tid, 1000000 + static_cast<int>(named_ids.size())).first;
      g.track_id = it->second;
    }
    g.box = o.box;
    g.box2d = o.box2d;
    g.alpha = o.alpha;
    g.truncation = o.truncated;
    g.occlusion = o.occluded;
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<Detection> read_v2x_detections(const std::string& path, const ClassSplit& split, int frame) {
  const json doc = parse_file(path);
  const Where root{path, ""};
  const json& arr = array_doc(doc, root);
  std::vector<Detection> out;
  for (size_t i = 0; i < arr.size(); ++i) {
    const Where w = root.at(i);
    const V2xObject o = parse_object(arr[i], w);
    Detection d;
    d.frame = frame;
    d.raw_label = o.type;
    d.label = split.canonical(o.type);
    d.box = o.box;
    d.score = number(member(arr[i], "score", w), w.at("score"));
    if (arr[i].contains("2d_box")) d.box2d = o.box2d;
    d.alpha = o.alpha;
    out.push_back(std::move(d));
  }
  return out;
}

std::string format_v2x_labels(const std::vector<GtObject>& objects, const std::string& frame_id) {
  json arr = json::array();
  for (size_t i = 0; i < objects.size(); ++i) {
    const GtObject& g = objects[i];
    json j = object_json(frame_id + "_" + std::to_string(i), g.type, g.box, g.box2d, g.alpha,
                         static_cast<int>(std::lround(g.truncation)), g.occlusion);
    j["track_id"] = pad6(g.track_id);
    arr.push_back(std::move(j));
  }
  return arr.dump() + "\n";
}

std::string format_v2x_detections(const std::vector<Detection>& dets, const std::string& frame_id) {
  json arr = json::array();
  for (size_t i = 0; i < dets.size(); ++i) {
    const Detection& d = dets[i];
    json j = object_json(frame_id + "_d" + std::to_string(i), d.raw_label.empty() ? d.label : d.raw_label, d.box,
                         d.box2d.value_or(Box2D{}), d.alpha, 0, 0);
    j["score"] = d.score;
    arr.push_back(std::move(j));
  }
  return arr.dump() + "\n";
}

std::string format_v2x_results(const std::vector<TrackedObject>& objs, const std::string& frame_id) {
  json arr = json::array();
  for (size_t i = 0; i < objs.size(); ++i) {
    const Detection& d = objs[i].det;
    json j = object_json(frame_id + "_t" + std::to_string(i), d.label.empty() ? d.raw_label : d.label, d.box,
                         d.box2d.value_or(Box2D{}), d.alpha, 0, 0);
    j["track_id"] = pad6(objs[i].track_id);
    j["score"] = d.score;
    arr.push_back(std::move(j));
  }
  return arr.dump() + "\n";
}

std::string v2x_vehicle_side_dir(const std::string& dir) {
  const fs::path d(dir);
  if (fs::exists(d / "vehicle-side" / "data_info.json")) return (d / "vehicle-side").string();
  if (fs::exists(d / "data_info.json")) return d.string();
  throw Error(dir + ": no vehicle-side/data_info.json (not a V2X-Seq-SPD folder)");
}

namespace {

// Frames grouped by sequence, ordered by timestamp then frame id.
std::map<std::string, std::vector<V2xFrameInfo>> group_frames(const std::vector<V2xFrameInfo>& info) {
  std::map<std::string, std::vector<V2xFrameInfo>> by_seq;
  for (const auto& f : info) by_seq[f.sequence_id].push_back(f);
  for (auto& [id, v] : by_seq)
    std::stable_sort(v.begin(), v.end(), [](const V2xFrameInfo& a, const V2xFrameInfo& b) {
      return a.pointcloud_timestamp != b.pointcloud_timestamp ? a.pointcloud_timestamp < b.pointcloud_timestamp
                                                                : a.frame_id < b.frame_id;
    });
  return by_seq;
}

}  // namespace

std::vector<V2xSequenceFiles> index_v2x_dataset(const std::string& dir, const DatasetReadOptions& o) {
  const fs::path side(v2x_vehicle_side_dir(dir));
  const std::string info_path = (side / "data_info.json").string();
  const auto info = read_v2x_data_info(info_path);
  if (info.empty()) throw Error(info_path + ": lists no frames");
  const fs::path det_dir = side / "detections" / o.detector;
  if (!fs::is_directory(det_dir)) {
    std::string known;
    if (fs::is_directory(side / "detections"))
      for (const auto& e : fs::directory_iterator(side / "detections"))
        if (e.is_directory()) known += (known.empty() ? "" : ", ") + e.path().filename().string();
    throw Error(info_path + ": no detections folder " + det_dir.string() +
                (known.empty() ? "" : " (detectors present: " + known + ")"));
  }
  std::vector<V2xSequenceFiles> out;
  for (auto& [id, frames] : group_frames(info)) {
    V2xSequenceFiles f;
    f.info_path = info_path;
    f.sequence_id = id;
    f.frames = std::move(frames);
    f.has_labels = o.load_labels;
    for (const auto& fr : f.frames) {
      const std::string rel = fr.label_lidar_std_path.empty() ? "label/lidar/" + fr.frame_id + ".json" : fr.label_lidar_std_path;
      fs::path p = side / rel;
      if (!fs::exists(p) && fs::exists(side.parent_path() / rel)) p = side.parent_path() / rel;
      f.label_paths.push_back(p.string());
      if (!fs::exists(p)) {
        if (o.require_labels) throw Error(info_path + ": frame " + fr.frame_id + ": missing label file " + p.string());
        f.has_labels = false;
      }
      const fs::path dp = det_dir / (fr.frame_id + ".json");
      if (!fs::exists(dp)) throw Error(info_path + ": frame " + fr.frame_id + ": missing detection file " + dp.string());
      f.detection_paths.push_back(dp.string());
    }
    out.push_back(std::move(f));
  }
  return out;
}

V2xSequence read_v2x_sequence(const V2xSequenceFiles& f, const ClassSplit& split) {
  V2xSequence vs;
  vs.frames = f.frames;
  Sequence& s = vs.sequence;
  s.name = f.sequence_id;
  s.num_frames = static_cast<int>(f.frames.size());
  s.frames.resize(f.frames.size());
  if (f.has_labels) s.gt.resize(f.frames.size());
  std::map<std::string, int> named_ids;
  for (size_t t = 0; t < f.frames.size(); ++t) {
    s.frames[t].index = static_cast<int>(t);
    s.frames[t].detections = read_v2x_detections(f.detection_paths[t], split, static_cast<int>(t));
    if (f.has_labels) s.gt[t] = read_v2x_labels(f.label_paths[t], split, static_cast<int>(t), named_ids);
  }
  s.has_gt = f.has_labels;
  return vs;
}

std::vector<V2xSequence> read_v2x_dataset(const std::string& dir, const ClassSplit& split, const DatasetReadOptions& o) {
  std::vector<V2xSequence> out;
  for (const auto& f : index_v2x_dataset(dir, o)) out.push_back(read_v2x_sequence(f, split));
  return out;
}

namespace {

// The dataset a sequence at a time: every file is found and read once when opened (so that bad
// input is one line of error before anything is tracked), and read again when its sequence is
// asked for. In memory: data_info.json's records and one sequence.
class V2xSequenceSource : public SequenceSource {
 public:
  V2xSequenceSource(const std::string& dir, const ClassSplit& split, const DatasetReadOptions& o)
      : split_(split), files_(index_v2x_dataset(dir, o)) {
    for (const auto& f : files_) read_v2x_sequence(f, split_);  // checked, then dropped
  }
  std::size_t size() const override { return files_.size(); }
  const std::string& name(std::size_t i) const override { return files_.at(i).sequence_id; }
  long num_frames(std::size_t i) const override { return static_cast<long>(files_.at(i).frames.size()); }
  Sequence read(std::size_t i) override { return read_v2x_sequence(files_.at(i), split_).sequence; }

 private:
  ClassSplit split_;
  std::vector<V2xSequenceFiles> files_;
};

// Results written as each sequence ends (OUT/<sequence_id>/<frame_id>.json) into a staged
// folder, the same bytes write_results writes; commit() makes them appear at once.
class V2xResultSink : public ResultSink {
 public:
  V2xResultSink(const std::string& out_dir, const std::string& data_dir)
      : folder_(out_dir),
        info_path_((fs::path(v2x_vehicle_side_dir(data_dir)) / "data_info.json").string()),
        by_seq_(group_frames(read_v2x_data_info(info_path_))) {}
  // What write_results checks of a whole sequence's results before staging anything.
  void check_fits(const SequenceResult& r) const {
    auto it = by_seq_.find(r.name);
    if (it == by_seq_.end()) throw Error(info_path_ + ": no sequence '" + r.name + "' for the results");
    if (r.frames.size() > it->second.size())
      throw Error(info_path_ + ": sequence " + r.name + " has " + std::to_string(it->second.size()) +
                  " frames, results have " + std::to_string(r.frames.size()));
    require_file_name(r.name, "results: sequence id");
    for (const auto& f : it->second) require_file_name(f.frame_id, "results: frame id");
  }
  void begin_sequence(const std::string& name) override {
    auto it = by_seq_.find(name);
    if (it == by_seq_.end()) throw Error(info_path_ + ": no sequence '" + name + "' for the results");
    require_file_name(name, "results: sequence id");
    name_ = name;
    frames_ = &it->second;
    frame_ = 0;
  }
  void add_frame(const std::vector<TrackedObject>& objects) override {
    if (frame_ >= frames_->size())
      throw Error(info_path_ + ": sequence " + name_ + " has " + std::to_string(frames_->size()) +
                  " frames, results have more");
    write_frame(objects);
  }
  void end_sequence() override {
    static const std::vector<TrackedObject> none;
    while (frame_ < frames_->size()) write_frame(none);  // frames without results get empty files
  }
  void commit() override { folder_.commit(); }
  std::string scratch_dir() const override { return folder_.staging_dir(); }

 private:
  void write_frame(const std::vector<TrackedObject>& objects) {
    const std::string& fid = (*frames_)[frame_++].frame_id;
    require_file_name(fid, "results: frame id");
    folder_.write_file((fs::path(name_) / (fid + ".json")).string(), format_v2x_results(objects, fid));
  }
  StagedOutputFolder folder_;
  std::string info_path_, name_;
  std::map<std::string, std::vector<V2xFrameInfo>> by_seq_;
  const std::vector<V2xFrameInfo>* frames_ = nullptr;
  std::size_t frame_ = 0;
};

}  // namespace

namespace {

class V2xFormat : public DatasetFormat {
 public:
  std::string name() const override { return "v2x"; }

  std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset,
                             const DatasetReadOptions& o) override {
    std::vector<Sequence> out;
    for (auto& vs : read_v2x_dataset(dir, preset.split, o)) out.push_back(std::move(vs.sequence));
    return out;
  }

  void write_results(const std::string& out_dir, const std::string& data_dir,
                     const std::vector<SequenceResult>& results) override {
    V2xResultSink sink(out_dir, data_dir);
    for (const auto& r : results) sink.check_fits(r);  // every sequence checked before any is staged
    for (const auto& r : results) sink.write(r);
    sink.commit();  // all sequences or none
  }

  std::unique_ptr<SequenceSource> open(const std::string& dir, const DatasetPreset& preset,
                                       const DatasetReadOptions& o) override {
    return std::make_unique<V2xSequenceSource>(dir, preset.split, o);
  }

  std::unique_ptr<ResultSink> result_sink(const std::string& out_dir, const std::string& data_dir) override {
    return std::make_unique<V2xResultSink>(out_dir, data_dir);
  }
};

}  // namespace

std::unique_ptr<DatasetFormat> make_v2x_format() { return std::make_unique<V2xFormat>(); }

}  // namespace nova
