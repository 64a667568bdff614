#include "nova/data/kitti_dataset.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/line_reader.hpp"

namespace nova {
namespace fs = std::filesystem;

namespace {
// parse_int within int's range: a 64-bit id is an error, not silently cut to 32 bits.
int int_field(std::string_view text, const FieldContext& ctx, std::string_view field) {
  const long v = parse_int(text, ctx, field);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': out of range: " + std::to_string(v));
  return static_cast<int>(v);
}
}  // namespace

std::vector<SeqmapEntry> read_seqmap(const std::string& path) {
  std::vector<SeqmapEntry> out;
  LineReader lines(path);  // a line at a time: a 5000-scene seqmap is not held twice
  for (std::string line; lines.next(line);) {
    const long n = lines.line_number() - 1;
    const auto f = split_fields(line, " \t", true);
    if (f.empty()) continue;
    const FieldContext ctx{path, static_cast<long>(n + 1)};
    if (f.size() != 4) throw error_at(path, n + 1, "expected 4 fields, got " + std::to_string(f.size()));
    SeqmapEntry e;
    e.name = std::string(f[0]);
    // The name becomes OUT/<name>.txt: it must not leave the output folder.
    if (const std::string p = file_name_problem(e.name); !p.empty())
      throw error_at(path, n + 1, "sequence name '" + e.name.substr(0, 80) + "': " + p);
    e.start_frame = parse_frame_index(f[2], ctx, "start_frame");
    e.num_frames = parse_frame_index(f[3], ctx, "num_frames");
    // Listed twice, a sequence would be tracked and evaluated twice.
    for (const auto& seen : out)
      if (seen.name == e.name) throw error_at(path, n + 1, "sequence '" + e.name + "' is listed twice");
    out.push_back(std::move(e));
  }
  if (out.empty()) throw Error(path + ": seqmap lists no sequences");
  out.shrink_to_fit();
  return out;
}

bool is_kitti_type(const std::string& t) {
  static const char* types[] = {"Car", "Van", "Truck", "Pedestrian", "Person_sitting", "Cyclist",
                                "Tram", "Misc", "DontCare", "Person"};
  return std::any_of(std::begin(types), std::end(types), [&](const char* s) { return t == s; });
}

std::vector<std::vector<GtObject>> read_kitti_labels(const std::string& path, const KittiCalib& calib,
                                                     const ClassSplit& split, int num_frames) {
  std::vector<std::vector<GtObject>> gt(std::max(0, num_frames));
  const auto lines = read_lines(path);
  for (size_t n = 0; n < lines.size(); ++n) {
    const auto f = split_fields(lines[n], " \t", true);
    if (f.empty()) continue;
    const FieldContext ctx{path, static_cast<long>(n + 1)};
    // 17 fields; an 18th (score) appears in result-style files and is tolerated.
    if (f.size() != 17 && f.size() != 18)
      throw error_at(path, n + 1, "expected 17 fields, got " + std::to_string(f.size()));
    GtObject g;
    g.frame = parse_frame_index(f[0], ctx, "frame");
    g.track_id = int_field(f[1], ctx, "track_id");
    g.type = std::string(f[2]);
    if (!is_kitti_type(g.type)) throw error_at(path, n + 1, "field 'type': unknown class name '" + g.type + "'");
    g.truncation = parse_finite(f[3], ctx, "truncated");
    g.occlusion = int_field(f[4], ctx, "occluded");
    g.alpha = parse_finite(f[5], ctx, "alpha");
    g.box2d = {parse_finite(f[6], ctx, "x1"), parse_finite(f[7], ctx, "y1"), parse_finite(f[8], ctx, "x2"),
               parse_finite(f[9], ctx, "y2")};
    g.cam_h = parse_finite(f[10], ctx, "h");
    g.cam_w = parse_finite(f[11], ctx, "w");
    g.cam_l = parse_finite(f[12], ctx, "l");
    g.cam_x = parse_finite(f[13], ctx, "x");
    g.cam_y = parse_finite(f[14], ctx, "y");
    g.cam_z = parse_finite(f[15], ctx, "z");
    g.cam_ry = parse_finite(f[16], ctx, "ry");
    if (g.type != "DontCare") {
      if (g.cam_h <= 0 || g.cam_w <= 0 || g.cam_l <= 0)
        throw error_at(path, n + 1, "field 'h/w/l': non-positive box size");
      g.label = split.canonical(g.type);
      g.box = camera_to_lidar({g.cam_h, g.cam_w, g.cam_l, g.cam_x, g.cam_y, g.cam_z, g.cam_ry}, calib);
    }
    if (g.frame >= static_cast<int>(gt.size())) gt.resize(g.frame + 1);
    gt[g.frame].push_back(std::move(g));
  }
  return gt;
}

std::optional<Detection> parse_kitti_detection(std::string_view line, const FieldContext& ctx, const KittiCalib& calib,
                                               const ClassSplit& split) {
  const auto f = split_fields(line, ",", false);
  if (f.size() == 1 && f[0].empty()) return std::nullopt;
  if (f.size() != 15) throw error_at(ctx.path, ctx.line, "expected 15 fields, got " + std::to_string(f.size()));
  Detection d;
  d.frame = parse_frame_index(f[0], ctx, "frame");
  const long type = parse_int(f[1], ctx, "type");
  switch (type) {
    case 1: d.raw_label = "Pedestrian"; break;
    case 2: d.raw_label = "Car"; break;
    case 3: d.raw_label = "Cyclist"; break;
    default: throw error_at(ctx.path, ctx.line, "field 'type': unknown class code " + std::to_string(type));
  }
  d.label = split.canonical(d.raw_label);
  d.box2d = Box2D{parse_finite(f[2], ctx, "x1"), parse_finite(f[3], ctx, "y1"), parse_finite(f[4], ctx, "x2"),
                  parse_finite(f[5], ctx, "y2")};
  d.score = parse_finite(f[6], ctx, "score");
  CameraBox c;
  c.h = parse_finite(f[7], ctx, "h");
  c.w = parse_finite(f[8], ctx, "w");
  c.l = parse_finite(f[9], ctx, "l");
  c.x = parse_finite(f[10], ctx, "x");
  c.y = parse_finite(f[11], ctx, "y");
  c.z = parse_finite(f[12], ctx, "z");
  c.ry = parse_finite(f[13], ctx, "ry");
  d.alpha = parse_finite(f[14], ctx, "alpha");
  if (c.h <= 0 || c.w <= 0 || c.l <= 0) throw error_at(ctx.path, ctx.line, "field 'h/w/l': non-positive box size");
  d.box = camera_to_lidar(c, calib);
  return d;
}

void read_kitti_detections(const std::string& path, const KittiCalib& calib, const ClassSplit& split,
                           std::vector<Frame>& frames) {
  const auto lines = read_lines(path);
  for (size_t n = 0; n < lines.size(); ++n) {
    std::optional<Detection> d = parse_kitti_detection(lines[n], FieldContext{path, static_cast<long>(n + 1)}, calib, split);
    if (!d) continue;
    if (d->frame >= static_cast<int>(frames.size())) {
      const int old = static_cast<int>(frames.size());
      frames.resize(d->frame + 1);
      for (int i = old; i <= d->frame; ++i) frames[i].index = i;
    }
    frames[d->frame].detections.push_back(std::move(*d));
  }
}

const std::vector<std::string>& kitti_detection_classes() {
  static const std::vector<std::string> c = {"Car", "Pedestrian", "Cyclist"};
  return c;
}

long kitti_seqmap_line(const std::string& seqmap_path, const std::string& name) {
  const auto lines = read_lines(seqmap_path);
  for (size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(name, 0) == 0) return static_cast<long>(i + 1);
  return 0;
}

KittiCalib read_kitti_sequence_calib(const std::string& root, const SeqmapEntry& e) {
  const fs::path r(root);
  const std::string calib_path = (r / "calib" / (e.name + ".txt")).string();
  if (!fs::exists(calib_path)) {
    const std::string seqmap_path = (r / "seqmap.txt").string();
    throw error_at(seqmap_path, kitti_seqmap_line(seqmap_path, e.name), "sequence " + e.name + ": missing file " + calib_path);
  }
  return read_kitti_calib(calib_path);
}

std::vector<std::string> kitti_detection_files(const std::string& root, const SeqmapEntry& e, const std::string& detector) {
  const fs::path r(root);
  std::vector<std::string> out;
  for (const std::string& cls : kitti_detection_classes()) {
    const fs::path p = r / "detections" / detector / cls / (e.name + ".txt");
    if (fs::exists(p)) out.push_back(p.string());
  }
  if (out.empty()) {
    const std::string seqmap_path = (r / "seqmap.txt").string();
    throw error_at(seqmap_path, kitti_seqmap_line(seqmap_path, e.name),
                   "sequence " + e.name + ": no detection file under " + (r / "detections" / detector).string() +
                       "/{Car,Pedestrian,Cyclist}/");
  }
  return out;
}

std::string kitti_label_file(const std::string& root, const SeqmapEntry& e, const KittiLoadOptions& opt) {
  const fs::path r(root);
  const fs::path label_path = r / "label_02" / (e.name + ".txt");
  if (opt.load_labels && fs::exists(label_path)) return label_path.string();
  if (opt.require_labels) {
    const std::string seqmap_path = (r / "seqmap.txt").string();
    throw error_at(seqmap_path, kitti_seqmap_line(seqmap_path, e.name), "sequence " + e.name + ": missing file " + label_path.string());
  }
  return "";
}

void warn_kitti_frames_past_seqmap(const SeqmapEntry& e, int frames) {
  // Rows past the seqmap's frame count: kept (the devkit evaluates them too), but said.
  if (frames > e.num_frames)
    std::fprintf(stderr, "warning: %s: data has frames up to %d but seqmap says %d frames\n", e.name.c_str(), frames - 1,
                 e.num_frames);
}

Sequence read_kitti_sequence(const std::string& root, const SeqmapEntry& e, const KittiCalib& calib, const ClassSplit& split,
                             const KittiLoadOptions& opt, bool warn) {
  Sequence seq;
  seq.name = e.name;
  seq.num_frames = e.num_frames;
  seq.frames.resize(e.num_frames);
  for (int i = 0; i < e.num_frames; ++i) seq.frames[i].index = i;
  if (opt.load_detections)
    for (const std::string& p : kitti_detection_files(root, e, opt.detector)) read_kitti_detections(p, calib, split, seq.frames);
  if (const std::string label_path = kitti_label_file(root, e, opt); !label_path.empty()) {
    seq.gt = read_kitti_labels(label_path, calib, split, e.num_frames);
    seq.has_gt = true;
  }
  const int n = std::max<int>(seq.frames.size(), seq.gt.size());
  if (warn) warn_kitti_frames_past_seqmap(e, n);
  seq.frames.resize(n);
  for (int i = 0; i < n; ++i) seq.frames[i].index = i;
  if (seq.has_gt) seq.gt.resize(n);
  return seq;
}

KittiDataset load_kitti_dataset(const std::string& root, const ClassSplit& split, const KittiLoadOptions& opt) {
  KittiDataset ds;
  ds.root = root;
  if (!fs::is_directory(root)) throw Error(root + ": not a directory");
  ds.seqmap = read_seqmap((fs::path(root) / "seqmap.txt").string());
  for (const auto& e : ds.seqmap) {
    const KittiCalib calib = read_kitti_sequence_calib(root, e);
    ds.calib[e.name] = calib;
    ds.sequences.push_back(read_kitti_sequence(root, e, calib, split, opt, true));
  }
  return ds;
}

std::string kitti_type_name(const std::string& label) {
  if (label.empty()) return label;
  std::string s = label;
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

std::string format_kitti_results(const std::vector<KittiResultRow>& rows) {
  std::string out;
  char buf[512];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%d %d %s 0 0 %.6f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.6f %.6f\n",
                  r.frame, r.track_id, r.type.c_str(), r.alpha, r.box2d.x1, r.box2d.y1, r.box2d.x2, r.box2d.y2,
                  r.box.h, r.box.w, r.box.l, r.box.x, r.box.y, r.box.z, r.box.ry, r.score);
    out += buf;
  }
  return out;
}

}  // namespace nova
