#include "nova/eval/kitti_tracking_file.hpp"

#include <cmath>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova {
namespace {

const char* const kKittiTypes[] = {"car", "van", "truck", "pedestrian", "person_sitting", "cyclist",
                                   "tram", "misc", "dontcare", "person"};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// An integral value of `text` as int; beyond ±1e9 is an error (the cast would be undefined:
// fuzz_kitti_tracking_file found -1e128).
int in_int_range(double v, std::string_view text, const FieldContext& ctx, std::string_view field) {
  if (std::abs(v) > 1e9)
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': out of range: '" + std::string(text.substr(0, 60)) + "'");
  return static_cast<int>(v);
}

// A number that must be integral (frame, track id), read as the reference does.
int parse_integral(std::string_view text, const FieldContext& ctx, std::string_view field) {
  const double v = parse_finite(text, ctx, field);
  if (v != std::trunc(v))
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': not an integer: '" + std::string(text.substr(0, 60)) + "'");
  return in_int_range(v, text, ctx, field);
}

// int(float(x)), as the reference reads truncation and occlusion.
int truncated_int(std::string_view text, const FieldContext& ctx, std::string_view field) {
  return in_int_range(std::trunc(parse_finite(text, ctx, field)), text, ctx, field);
}

}  // namespace

std::vector<KittiTrackingRow> read_kitti_tracking_file(const std::string& path, KittiFileKind kind) {
  const bool results = kind == KittiFileKind::Results;
  std::vector<KittiTrackingRow> rows;
  const auto lines = read_lines(path);
  rows.reserve(lines.size());
  for (size_t n = 0; n < lines.size(); ++n) {
    const auto f = split_fields(lines[n], " \t", true);
    if (f.empty()) continue;
    const long line = static_cast<long>(n + 1);
    const FieldContext ctx{path, line};
    if (f.size() != 17 && f.size() != 18)
      throw error_at(path, line, "expected 17 or 18 fields, got " + std::to_string(f.size()));
    KittiTrackingRow r;
    r.line = line;
    r.frame = parse_integral(f[0], ctx, "frame");
    if (r.frame < 0) throw error_at(path, line, "field 'frame': negative");
    // The evaluator sizes its frame list by the largest frame: bound it (parse.hpp).
    if (r.frame > kMaxFrameIndex)
      throw error_at(path, line, "field 'frame': " + std::to_string(r.frame) + " exceeds the largest supported frame index " +
                                     std::to_string(kMaxFrameIndex));
    r.track_id = parse_integral(f[1], ctx, "track_id");
    r.type = lower(f[2]);
    bool known = false;
    for (const char* t : kKittiTypes) known = known || r.type == t;
    if (!known) throw error_at(path, line, "field 'type': unknown class name '" + std::string(f[2]) + "'");
    // int(float(x)) truncates toward zero, as the reference reads these two fields.
    r.truncation = truncated_int(f[3], ctx, "truncated");
    r.occlusion = truncated_int(f[4], ctx, "occluded");
    r.alpha = parse_finite(f[5], ctx, "alpha");
    r.box2d = {parse_finite(f[6], ctx, "x1"), parse_finite(f[7], ctx, "y1"), parse_finite(f[8], ctx, "x2"),
               parse_finite(f[9], ctx, "y2")};
    r.box.h = parse_finite(f[10], ctx, "h");
    r.box.w = parse_finite(f[11], ctx, "w");
    r.box.l = parse_finite(f[12], ctx, "l");
    r.box.x = parse_finite(f[13], ctx, "x");
    r.box.y = parse_finite(f[14], ctx, "y");
    r.box.z = parse_finite(f[15], ctx, "z");
    r.box.ry = parse_finite(f[16], ctx, "ry");
    if (results && f.size() == 18) r.score = parse_finite(f[17], ctx, "score");
    const bool dontcare = r.type == "dontcare";
    if (!dontcare && (r.box.h <= 0 || r.box.w <= 0 || r.box.l <= 0))
      throw error_at(path, line, "field 'h/w/l': non-positive box size");
    if (dontcare && results) continue;        // region markers, not tracks
    if (!dontcare && r.track_id == -1) continue;  // the reference skips invalid objects
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace nova
