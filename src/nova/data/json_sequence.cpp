#include "nova/data/json_sequence.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/strict_json.hpp"

namespace nova {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json box_json(const Box3D& b) { return json::array({b.x, b.y, b.z, b.l, b.w, b.h, b.yaw}); }

// Field access that names the file and the JSON path in every error. The path string is built
// only when an error is thrown (building it for every field was half the reader's time).
struct Where {
  const std::string* path;
  const Where* parent = nullptr;  // nullptr: the document root
  const char* key = nullptr;      // member name; nullptr: array element `index`
  size_t index = 0;
  explicit Where(const std::string& p) : path(&p) {}
  Where(const std::string* p, const Where* up, const char* k, size_t i) : path(p), parent(up), key(k), index(i) {}
  Where at(const char* k) const { return {path, this, k, 0}; }
  Where at(size_t i) const { return {path, this, nullptr, i}; }
  Where at(int i) const { return at(static_cast<size_t>(i)); }  // at(0) is not at(nullptr)
  std::string field() const {
    if (!parent) return "";
    std::string up = parent->field();
    if (key) return up.empty() ? std::string(key) : up + "." + key;
    return up + "[" + std::to_string(index) + "]";
  }
  [[noreturn]] void fail(const std::string& msg) const {
    const std::string f = field();
    throw Error(*path + ": " + (f.empty() ? "" : f + ": ") + msg);
  }
};

const json& member(const json& j, const char* key, const Where& w) {
  if (!j.is_object()) w.fail("expected an object");
  auto it = j.find(key);
  if (it == j.end()) w.at(key).fail("missing");
  return *it;
}

double number(const json& j, const Where& w) {
  if (!j.is_number()) w.fail("expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) w.fail("not finite");
  return v;
}

long integer(const json& j, const Where& w) {
  if (!j.is_number_integer()) w.fail("expected an integer");
  return j.get<long>();
}

std::string text(const json& j, const Where& w) {
  if (!j.is_string()) w.fail("expected a string");
  return j.get<std::string>();
}

const json& array(const json& j, const Where& w) {
  if (!j.is_array()) w.fail("expected an array");
  return j;
}

Box3D parse_box(const json& j, const Where& w) {
  if (!j.is_array() || j.size() != 7) w.fail("expected 7 numbers [x, y, z, l, w, h, yaw]");
  Box3D b{number(j[0], w.at(0)), number(j[1], w.at(1)), number(j[2], w.at(2)), number(j[3], w.at(3)),
          number(j[4], w.at(4)), number(j[5], w.at(5)), number(j[6], w.at(6))};
  if (b.l <= 0 || b.w <= 0 || b.h <= 0) w.fail("non-positive box size");
  return b;
}

void check_header(const json& doc, const std::string& format, const Where& w) {
  if (!doc.is_object()) w.fail("expected a JSON object");
  const std::string f = text(member(doc, "format", w), w.at("format"));
  if (f != format) w.at("format").fail("expected '" + format + "', got '" + f + "'");
  const long v = integer(member(doc, "version", w), w.at("version"));
  if (v != 1) w.at("version").fail("unsupported version " + std::to_string(v));
}

json parse_file(const std::string& path) { return parse_json_strict(read_text_file(path), path); }

const std::string& label_of(const Detection& d) { return d.raw_label.empty() ? d.label : d.raw_label; }

}  // namespace

// Written by hand rather than through nlohmann::json objects: a sequence holds ~10⁵ numbers and
// building the DOM first was 5× slower than the simulator itself. std::to_chars gives the
// shortest text that reads back to the same double, so round trips stay exact.
namespace {

void put_number(std::string& out, double v) {
  NOVA_ASSERT(std::isfinite(v));
  if (v == 0 && std::signbit(v)) {
    out += "-0.0";  // "-0" would read back as the integer 0
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put_int(std::string& out, long v) { out += std::to_string(v); }

void put_string(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

void put_box(std::string& out, const Box3D& b) {
  out += '[';
  const double v[7] = {b.x, b.y, b.z, b.l, b.w, b.h, b.yaw};
  for (int i = 0; i < 7; ++i) {
    if (i) out += ',';
    put_number(out, v[i]);
  }
  out += ']';
}

}  // namespace

std::string format_json_sequence(const JsonSequenceFile& f) {
  const Sequence& s = f.sequence;
  // One allocation up front: growing a multi-MB string by doubling costs more than writing it.
  size_t objects = 0;
  for (size_t t = 0; t < s.frames.size(); ++t) objects += s.frames[t].detections.size() + (t < s.gt.size() ? s.gt[t].size() : 0);
  std::string o;
  o.reserve(256 + 96 * s.frames.size() + 220 * objects);
  o += "{\"format\":\"nova.sequence\",\"version\":1,\"name\":";
  put_string(o, s.name);
  o += ",\"frame_rate_hz\":";
  put_number(o, f.frame_rate_hz);
  o += ",\"num_frames\":";
  put_int(o, static_cast<long>(s.frames.size()));
  o += ",\"frames\":[";
  for (size_t t = 0; t < s.frames.size(); ++t) {
    if (t) o += ',';
    o += "\n{\"index\":";
    put_int(o, static_cast<long>(t));
    if (!f.ego_poses.empty()) {
      o += ",\"ego_pose\":[";
      for (int i = 0; i < 3; ++i) {
        if (i) o += ',';
        put_number(o, f.ego_poses[t][i]);
      }
      o += ']';
    }
    o += ",\"detections\":[";
    bool first = true;
    for (const Detection& d : s.frames[t].detections) {
      if (!first) o += ',';
      first = false;
      o += "{\"box\":";
      put_box(o, d.box);
      o += ",\"score\":";
      put_number(o, d.score);
      o += ",\"label\":";
      put_string(o, label_of(d));
      if (d.gt_id >= 0) {
        o += ",\"gt_id\":";
        put_int(o, d.gt_id);
      }
      if (d.box2d) {
        o += ",\"box2d\":[";
        put_number(o, d.box2d->x1);
        o += ',';
        put_number(o, d.box2d->y1);
        o += ',';
        put_number(o, d.box2d->x2);
        o += ',';
        put_number(o, d.box2d->y2);
        o += ']';
      }
      o += '}';
    }
    o += ']';
    if (s.has_gt) {
      o += ",\"gt\":[";
      first = true;
      if (t < s.gt.size())
        for (const GtObject& g : s.gt[t]) {
          if (!first) o += ',';
          first = false;
          o += "{\"track_id\":";
          put_int(o, g.track_id);
          o += ",\"type\":";
          put_string(o, g.type);
          o += ",\"box\":";
          put_box(o, g.box);
          o += ",\"occlusion\":";
          put_int(o, g.occlusion);
          o += ",\"truncation\":";
          put_number(o, g.truncation);
          o += '}';
        }
      o += ']';
    }
    o += '}';
  }
  o += "]}\n";
  return o;
}

JsonSequenceFile read_json_sequence(const std::string& path, const ClassSplit& split, bool load_gt) {
  const json doc = parse_file(path);
  const Where root(path);
  check_header(doc, "nova.sequence", root);
  JsonSequenceFile out;
  Sequence& s = out.sequence;
  s.name = text(member(doc, "name", root), root.at("name"));
  out.frame_rate_hz = number(member(doc, "frame_rate_hz", root), root.at("frame_rate_hz"));
  if (out.frame_rate_hz <= 0) root.at("frame_rate_hz").fail("must be > 0");
  const long n = integer(member(doc, "num_frames", root), root.at("num_frames"));
  const Where wf = root.at("frames");
  const json& frames = array(member(doc, "frames", root), wf);
  if (n < 0 || static_cast<size_t>(n) != frames.size())
    root.at("num_frames").fail(std::to_string(n) + " but 'frames' holds " + std::to_string(frames.size()));
  s.num_frames = static_cast<int>(n);
  s.frames.resize(n);
  bool any_gt = false, all_gt = true, any_pose = false;
  for (size_t t = 0; t < frames.size(); ++t) {
    const Where w = wf.at(t);
    const json& fr = frames[t];
    const long idx = integer(member(fr, "index", w), w.at("index"));
    if (idx != static_cast<long>(t)) w.at("index").fail("expected " + std::to_string(t));
    s.frames[t].index = static_cast<int>(t);
    if (fr.contains("ego_pose")) {
      const Where wp = w.at("ego_pose");
      const json& p = fr["ego_pose"];
      if (!p.is_array() || p.size() != 3) wp.fail("expected [x, y, yaw]");
      if (out.ego_poses.empty()) {
        if (t != 0) wp.fail("ego_pose must be on every frame or none");
        out.ego_poses.resize(frames.size());
      }
      out.ego_poses[t] = {number(p[0], wp.at(0)), number(p[1], wp.at(1)), number(p[2], wp.at(2))};
      any_pose = true;
    } else if (any_pose) {
      w.at("ego_pose").fail("missing (present on earlier frames)");
    }
    const Where wd = w.at("detections");
    const json& dets = array(member(fr, "detections", w), wd);
    for (size_t i = 0; i < dets.size(); ++i) {
      const Where wi = wd.at(i);
      const json& j = dets[i];
      Detection d;
      d.frame = static_cast<int>(t);
      d.box = parse_box(member(j, "box", wi), wi.at("box"));
      d.score = number(member(j, "score", wi), wi.at("score"));
      d.raw_label = text(member(j, "label", wi), wi.at("label"));
      if (d.raw_label.empty()) wi.at("label").fail("empty");
      d.label = split.canonical(d.raw_label);
      if (j.contains("gt_id")) d.gt_id = static_cast<int>(integer(j["gt_id"], wi.at("gt_id")));
      if (j.contains("box2d")) {
        const json& b = j["box2d"];
        const Where wb = wi.at("box2d");
        if (!b.is_array() || b.size() != 4) wb.fail("expected [x1, y1, x2, y2]");
        d.box2d = Box2D{number(b[0], wb.at(0)), number(b[1], wb.at(1)), number(b[2], wb.at(2)), number(b[3], wb.at(3))};
      }
      s.frames[t].detections.push_back(std::move(d));
    }
    if (!fr.contains("gt")) {
      all_gt = false;
      continue;
    }
    any_gt = true;
    if (!load_gt) continue;
    if (s.gt.size() != frames.size()) s.gt.resize(frames.size());
    const Where wg = w.at("gt");
    const json& gts = array(fr["gt"], wg);
    for (size_t i = 0; i < gts.size(); ++i) {
      const Where wi = wg.at(i);
      const json& j = gts[i];
      GtObject g;
      g.frame = static_cast<int>(t);
      g.track_id = static_cast<int>(integer(member(j, "track_id", wi), wi.at("track_id")));
      if (g.track_id < 0) wi.at("track_id").fail("negative");
      g.type = text(member(j, "type", wi), wi.at("type"));
      if (g.type.empty()) wi.at("type").fail("empty");
      g.label = split.canonical(g.type);
      g.box = parse_box(member(j, "box", wi), wi.at("box"));
      if (j.contains("occlusion")) g.occlusion = static_cast<int>(integer(j["occlusion"], wi.at("occlusion")));
      if (j.contains("truncation")) g.truncation = number(j["truncation"], wi.at("truncation"));
      s.gt[t].push_back(std::move(g));
    }
  }
  if (any_gt && !all_gt) wf.fail("'gt' must be on every frame or none");
  s.has_gt = any_gt && load_gt;
  if (!s.has_gt) s.gt.clear();
  return out;
}

std::string format_json_index(const std::vector<std::string>& names) {
  json doc;
  doc["format"] = "nova.index";
  doc["version"] = 1;
  doc["sequences"] = names;
  return doc.dump(1) + "\n";
}

std::vector<std::string> read_json_index(const std::string& path) {
  const json doc = parse_file(path);
  const Where root(path);
  check_header(doc, "nova.index", root);
  const Where ws = root.at("sequences");
  const json& seqs = array(member(doc, "sequences", root), ws);
  std::vector<std::string> names;
  for (size_t i = 0; i < seqs.size(); ++i) {
    std::string n = text(seqs[i], ws.at(i));
    if (n.empty() || n.find('/') != std::string::npos || n.find("..") != std::string::npos)
      ws.at(i).fail("not a plain sequence name");
    names.push_back(std::move(n));
  }
  if (names.empty()) ws.fail("lists no sequences");
  return names;
}

std::string format_json_results(const SequenceResult& r) {
  json frames = json::array();
  for (const auto& fr : r.frames) {
    json objs = json::array();
    for (const TrackedObject& o : fr) {
      json j;
      j["track_id"] = o.track_id;
      j["box"] = box_json(o.det.box);
      j["score"] = o.det.score;
      j["label"] = o.det.label.empty() ? o.det.raw_label : o.det.label;
      objs.push_back(std::move(j));
    }
    frames.push_back(std::move(objs));
  }
  json doc;
  doc["format"] = "nova.results";
  doc["version"] = 1;
  doc["name"] = r.name;
  doc["frames"] = std::move(frames);
  return doc.dump() + "\n";
}

SequenceResult read_json_results(const std::string& path, const ClassSplit& split) {
  const json doc = parse_file(path);
  const Where root(path);
  check_header(doc, "nova.results", root);
  SequenceResult r;
  r.name = text(member(doc, "name", root), root.at("name"));
  const Where wf = root.at("frames");
  const json& frames = array(member(doc, "frames", root), wf);
  r.frames.resize(frames.size());
  for (size_t t = 0; t < frames.size(); ++t) {
    const Where w = wf.at(t);
    const json& objs = array(frames[t], w);
    for (size_t i = 0; i < objs.size(); ++i) {
      const Where wi = w.at(i);
      TrackedObject o;
      o.track_id = static_cast<int>(integer(member(objs[i], "track_id", wi), wi.at("track_id")));
      o.det.frame = static_cast<int>(t);
      o.det.box = parse_box(member(objs[i], "box", wi), wi.at("box"));
      o.det.score = number(member(objs[i], "score", wi), wi.at("score"));
      o.det.raw_label = text(member(objs[i], "label", wi), wi.at("label"));
      o.det.label = split.canonical(o.det.raw_label);
      r.frames[t].push_back(std::move(o));
    }
  }
  return r;
}

namespace {

// The sequence files of DIR/index.json, in index order (each must exist).
std::vector<std::pair<std::string, std::string>> json_sequence_files(const std::string& dir) {
  if (!fs::is_directory(dir)) throw Error(dir + ": not a directory");
  const std::string index = (fs::path(dir) / "index.json").string();
  std::vector<std::pair<std::string, std::string>> out;  // (name, path)
  for (const auto& name : read_json_index(index)) {
    const std::string p = (fs::path(dir) / (name + ".json")).string();
    if (!fs::exists(p)) throw Error(index + ": sequences: missing file " + p);
    out.emplace_back(name, p);
  }
  return out;
}

// One sequence file, read and checked against its index entry.
Sequence read_indexed_sequence(const std::pair<std::string, std::string>& entry, const DatasetPreset& preset,
                               const DatasetReadOptions& o) {
  const auto& [name, p] = entry;
  JsonSequenceFile f = read_json_sequence(p, preset.split, o.load_labels);
  if (f.sequence.name != name) throw Error(p + ": name: '" + f.sequence.name + "' but index.json says '" + name + "'");
  if (o.require_labels && !f.sequence.has_gt) throw Error(p + ": gt: missing (ground truth required)");
  return std::move(f.sequence);
}

// The dataset a sequence at a time: every file is read and checked once when opened (so that bad
// input is one line of error before anything is tracked), and read again when its sequence is
// asked for.
class JsonSequenceSource : public SequenceSource {
 public:
  JsonSequenceSource(const std::string& dir, const DatasetPreset& preset, const DatasetReadOptions& o)
      : preset_(preset), options_(o), files_(json_sequence_files(dir)) {
    for (const auto& f : files_) num_frames_.push_back(read_indexed_sequence(f, preset_, options_).num_frames);
  }
  std::size_t size() const override { return files_.size(); }
  const std::string& name(std::size_t i) const override { return files_.at(i).first; }
  long num_frames(std::size_t i) const override { return num_frames_.at(i); }
  Sequence read(std::size_t i) override { return read_indexed_sequence(files_.at(i), preset_, options_); }

 private:
  DatasetPreset preset_;
  DatasetReadOptions options_;
  std::vector<std::pair<std::string, std::string>> files_;
  std::vector<long> num_frames_;
};

// Each sequence's results file (format_json_results) staged as the sequence ends; commit() makes
// them appear at once. One sequence's results in memory.
class JsonResultSink : public ResultSink {
 public:
  explicit JsonResultSink(const std::string& out_dir) : folder_(out_dir) {}
  void begin_sequence(const std::string& name) override {
    require_file_name(name, "results: sequence name");
    current_ = SequenceResult{};
    current_.name = name;
  }
  void add_frame(const std::vector<TrackedObject>& objects) override { current_.frames.push_back(objects); }
  void end_sequence() override {
    folder_.write_file(current_.name + ".json", format_json_results(current_));
    current_ = SequenceResult{};
  }
  void commit() override { folder_.commit(); }
  std::string scratch_dir() const override { return folder_.staging_dir(); }

 private:
  StagedOutputFolder folder_;
  SequenceResult current_;
};

class JsonFormat : public DatasetFormat {
 public:
  std::string name() const override { return "json"; }

  // The detector option is not used: a sequence file holds one detection set.
  std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset,
                             const DatasetReadOptions& o) override {
    std::vector<Sequence> out;
    for (const auto& f : json_sequence_files(dir)) out.push_back(read_indexed_sequence(f, preset, o));
    return out;
  }

  void write_results(const std::string& out_dir, const std::string&,
                     const std::vector<SequenceResult>& results) override {
    for (const auto& r : results) require_file_name(r.name, "results: sequence name");  // before any is staged
    JsonResultSink sink(out_dir);
    for (const auto& r : results) sink.write(r);
    sink.commit();  // all sequences or none
  }

  std::unique_ptr<SequenceSource> open(const std::string& dir, const DatasetPreset& preset,
                                       const DatasetReadOptions& o) override {
    return std::make_unique<JsonSequenceSource>(dir, preset, o);
  }

  std::unique_ptr<ResultSink> result_sink(const std::string& out_dir, const std::string&) override {
    return std::make_unique<JsonResultSink>(out_dir);
  }
};

}  // namespace

std::unique_ptr<DatasetFormat> make_json_format() { return std::make_unique<JsonFormat>(); }

}  // namespace nova
