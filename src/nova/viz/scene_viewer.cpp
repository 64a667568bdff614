#include "nova/viz/scene_viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "nova/core/error.hpp"
#include "nova/viz/scene_viewer_page.hpp"
#include "nova/viz/svg_chart.hpp"

namespace nova {
namespace {

// JSON string with <, >, & as \u escapes: the JSON sits inside <script>, where "</script>" or
// "<!--" in a sequence or type name would end or change it.
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    char buf[8];
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string num(double x, int decimals) {
  if (!std::isfinite(x)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);  // no "-0.00"
  return s;
}

const char* verdict_key(BoxVerdict v) {
  switch (v) {
    case BoxVerdict::Matched: return "matched";
    case BoxVerdict::Missed: return "missed";
    case BoxVerdict::Ignored: return "ignored";
    case BoxVerdict::FalsePositive: return "fp";
    case BoxVerdict::Dropped: return "dropped";
    case BoxVerdict::NotEvaluated: return "not-evaluated";
  }
  return "?";
}

// What the viewer shows at once: every box's centre and the ego at the origin, with a margin
// [m]; the SVGs use the same extent, so frames line up when flipped through. In a world-frame
// scene the extent is relative to each frame's ego (the view follows the ego).
struct Extent {
  double u0 = -20, u1 = 20, v0 = -5, v1 = 50;
};

Extent scene_extent(const Scene& scene) {
  Extent e{0, 0, 0, 0};
  auto grow = [&](double u, double v) {
    e.u0 = std::min(e.u0, u), e.u1 = std::max(e.u1, u);
    e.v0 = std::min(e.v0, v), e.v1 = std::max(e.v1, v);
  };
  for (const auto& f : scene.frames) {
    const double du = scene.world_frame ? f.ego_u : 0, dv = scene.world_frame ? f.ego_v : 0;
    for (const auto& b : f.gt) grow(b.u - du, b.v - dv);
    for (const auto& b : f.tracks) grow(b.u - du, b.v - dv);
  }
  const double margin = 6;  // [m]
  e.u0 -= margin, e.u1 += margin, e.v0 -= margin, e.v1 += margin;
  // At least 40 m × 40 m, so a near-empty sequence is not zoomed onto one box.
  const double du = std::max(0.0, 40 - (e.u1 - e.u0)) / 2, dv = std::max(0.0, 40 - (e.v1 - e.v0)) / 2;
  e.u0 -= du, e.u1 += du, e.v0 -= dv, e.v1 += dv;
  return e;
}

std::string box_json(const BevBox& b, const std::map<std::string, int>& types, bool track) {
  std::string s = "[" + std::to_string(b.id) + "," + std::to_string(types.at(b.type)) + "," + num(b.u, 2) + "," +
                  num(b.v, 2) + "," + num(b.length, 2) + "," + num(b.width, 2) + "," + num(b.heading, 3) + "," +
                  json_string(verdict_key(b.verdict)) + "," + std::to_string(b.partner);
  if (track) s += "," + num(b.score, 3);
  return s + "]";
}

// Maps BEV metres to SVG pixels: v forward is up, u right is right, one scale for both.
struct SvgMap {
  double scale = 1, ox = 0, oy = 0;
  double x(double u) const { return ox + u * scale; }
  double y(double v) const { return oy - v * scale; }
};

// A count; null where the protocol leaves it undefined (negative).
std::string count(long n) { return n < 0 ? "null" : std::to_string(n); }

std::string pt(double x, double y) { return num(x, 1) + "," + num(y, 1); }

// The box outline and its heading mark (centre to the front edge) as one path.
std::string box_path(const BevBox& b, const SvgMap& m) {
  const double c = std::cos(b.heading), s = std::sin(b.heading);
  const double hl = b.length / 2, hw = b.width / 2;
  const double du[4] = {hl, hl, -hl, -hl}, dw[4] = {hw, -hw, -hw, hw};
  std::string d = "M";
  for (int k = 0; k < 4; ++k) {
    const double u = b.u + c * du[k] - s * dw[k], v = b.v + s * du[k] + c * dw[k];
    d += (k ? " L" : "") + pt(m.x(u), m.y(v));
  }
  d += " Z M" + pt(m.x(b.u), m.y(b.v)) + " L" + pt(m.x(b.u + c * hl), m.y(b.v + s * hl));
  return d;
}

}  // namespace

const std::string& gt_box_colour() {
  static const std::string c = "#000000";
  return c;
}

const std::vector<std::string>& track_palette() {
  // Mid-saturation hues: far from the GT black and from the pure event colours below.
  static const std::vector<std::string> p = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                                             "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#7b4173"};
  return p;
}

const std::string& track_colour(int id) {
  const auto& p = track_palette();
  const int n = static_cast<int>(p.size());
  return p[((id % n) + n) % n];
}

const std::string& event_colour(SceneEventKind kind) {
  static const std::string ids = "#ff0000", frag = "#ffb000", fp = "#ff00ff", miss = "#0050ff", cls = "#00e0e0";
  switch (kind) {
    case SceneEventKind::IdSwitch: return ids;
    case SceneEventKind::Fragmentation: return frag;
    case SceneEventKind::FalsePositive: return fp;
    case SceneEventKind::Miss: return miss;
    case SceneEventKind::ClassSwitch: return cls;
  }
  return ids;
}

std::string scene_json(const Scene& scene, const ViewerOptions& opt) {
  std::map<std::string, int> types;
  std::vector<std::string> type_names;
  auto add_type = [&](const std::string& t) {
    if (types.emplace(t, static_cast<int>(type_names.size())).second) type_names.push_back(t);
  };
  for (const auto& f : scene.frames) {
    for (const auto& b : f.gt) add_type(b.type);
    for (const auto& b : f.tracks) add_type(b.type);
  }
  const Extent e = scene_extent(scene);
  std::string j = "{\"protocol\":" + json_string(scene.protocol) + ",\"sequence\":" + json_string(scene.sequence) +
                  ",\"frame_note\":" + json_string(scene.frame_note) +
                  ",\"sequence_frames\":" + std::to_string(scene.sequence_frames) +
                  ",\"tail\":" + std::to_string(opt.tail_frames) + ",\"extent\":[" + num(e.u0, 2) + "," +
                  num(e.u1, 2) + "," + num(e.v0, 2) + "," + num(e.v1, 2) + "]";
  if (scene.world_frame) j += ",\"world\":true";
  j += ",\"colours\":{\"gt\":" + json_string(gt_box_colour()) + ",\"palette\":[";
  for (size_t i = 0; i < track_palette().size(); ++i) j += (i ? "," : "") + json_string(track_palette()[i]);
  j += "],\"events\":{";
  const SceneEventKind kinds[] = {SceneEventKind::IdSwitch, SceneEventKind::Fragmentation, SceneEventKind::FalsePositive,
                                  SceneEventKind::Miss, SceneEventKind::ClassSwitch};
  for (size_t i = 0; i < 5; ++i)
    j += std::string(i ? "," : "") + "\"" + scene_event_key(kinds[i]) + "\":" + json_string(event_colour(kinds[i]));
  j += "}},\"types\":[";
  for (size_t i = 0; i < type_names.size(); ++i) j += (i ? "," : "") + json_string(type_names[i]);
  j += "],\"classes\":[";
  for (size_t i = 0; i < scene.classes.size(); ++i) {
    const auto& c = scene.classes[i];
    j += std::string(i ? "," : "") + "{\"cls\":" + json_string(c.cls) + ",\"threshold\":" + num(c.threshold, 4) +
         ",\"shown\":{\"ids\":" + std::to_string(c.ids) + ",\"frag\":" + std::to_string(c.frag) +
         ",\"fp\":" + std::to_string(c.fp) + ",\"fn\":" + std::to_string(c.fn) + "},\"all\":{\"ids\":" +
         count(c.best.ids) + ",\"frag\":" + count(c.best.frag) + ",\"fp\":" + count(c.best.fp) + ",\"fn\":" +
         count(c.best.fn) + ",\"tp\":" + count(c.best.tp) +
         ",\"mota\":" + num(c.best.mota, 4) + "}}";
  }
  j += "],\"frames\":[";
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    const auto& f = scene.frames[i];
    j += std::string(i ? "," : "") + "{\"f\":" + std::to_string(f.frame);
    if (scene.world_frame) j += ",\"ego\":[" + num(f.ego_u, 2) + "," + num(f.ego_v, 2) + "," + num(f.ego_heading, 3) + "]";
    j += ",\"gt\":[";
    for (size_t k = 0; k < f.gt.size(); ++k) j += (k ? "," : "") + box_json(f.gt[k], types, false);
    j += "],\"tr\":[";
    for (size_t k = 0; k < f.tracks.size(); ++k) j += (k ? "," : "") + box_json(f.tracks[k], types, true);
    j += "]}";
  }
  j += "],\"events\":[";
  for (size_t i = 0; i < scene.events.size(); ++i) {
    const auto& ev = scene.events[i];
    j += std::string(i ? "," : "") + "{\"k\":\"" + scene_event_key(ev.kind) + "\",\"f\":" + std::to_string(ev.frame) +
         ",\"c\":" + json_string(ev.cls) + ",\"gt\":" + std::to_string(ev.gt_id) + ",\"tr\":" +
         std::to_string(ev.track_id) + ",\"prev\":" + std::to_string(ev.previous_track_id) + ",\"u\":" + num(ev.u, 2) +
         ",\"v\":" + num(ev.v, 2) + ",\"t\":" + json_string(ev.text) + "}";
  }
  return j + "]}";
}

std::string render_scene_html(const Scene& scene, const ViewerOptions& opt) {
  std::string page = scene_viewer_page();
  const std::string title = "nova viz: " + scene.protocol + " " + scene.sequence;
  auto put = [&](const std::string& key, const std::string& value) {
    const size_t at = page.find(key);
    NOVA_ASSERT(at != std::string::npos);
    page.replace(at, key.size(), value);
  };
  put("@TITLE@", xml_escape(title));
  put("@DATA@", scene_json(scene, opt));
  return page;
}

std::string frame_svg_name(const Scene& scene, size_t i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", scene.frames.at(i).frame);
  return "frames/" + scene.sequence + "_" + buf + ".svg";
}

std::string render_frame_svg(const Scene& scene, size_t fi, const ViewerOptions& opt) {
  const SceneFrame& fr = scene.frames.at(fi);
  const Extent e = scene_extent(scene);
  const int width = 800;  // [px]
  SvgMap m;
  m.scale = width / (e.u1 - e.u0);
  const int height = static_cast<int>(std::ceil((e.v1 - e.v0) * m.scale)) + 30;  // + caption
  // A world-frame scene: this frame's window around its ego.
  const double cu = scene.world_frame ? fr.ego_u : 0, cv = scene.world_frame ? fr.ego_v : 0;  // [m]
  m.ox = -(e.u0 + cu) * m.scale;
  m.oy = (e.v1 + cv) * m.scale;
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                  std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
                  std::to_string(width) + " " + std::to_string(height) +
                  "\" font-family=\"Helvetica, Arial, sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#f4f4f0\"/>\n";
  // 10 m grid.
  s += "<g stroke=\"#dcdcd6\" stroke-width=\"1\">";
  for (double u = std::ceil((e.u0 + cu) / 10) * 10; u <= e.u1 + cu; u += 10)
    s += "<line x1=\"" + num(m.x(u), 1) + "\" y1=\"0\" x2=\"" + num(m.x(u), 1) + "\" y2=\"" + num(m.y(e.v0 + cv), 1) + "\"/>";
  for (double v = std::ceil((e.v0 + cv) / 10) * 10; v <= e.v1 + cv; v += 10)
    s += "<line x1=\"0\" y1=\"" + num(m.y(v), 1) + "\" x2=\"" + std::to_string(width) + "\" y2=\"" + num(m.y(v), 1) + "\"/>";
  s += "</g>\n";
  // Ego vehicle: at the origin facing forward (+v), or at its pose in a world-frame scene.
  BevBox ego;
  ego.length = 4.5, ego.width = 1.9, ego.heading = fr.ego_heading;
  ego.u = fr.ego_u, ego.v = fr.ego_v;
  s += "<path class=\"ego\" d=\"" + box_path(ego, m) + "\" fill=\"#4a6fa5\" stroke=\"#2b4a75\" stroke-width=\"1\"/>\n";
  // Tails: this track's centres over the previous frames of the scene.
  const size_t from = fi >= static_cast<size_t>(std::max(0, opt.tail_frames)) ? fi - opt.tail_frames : 0;
  for (const auto& b : fr.tracks) {
    std::string points;
    int n = 0;
    for (size_t k = from; k <= fi; ++k)
      for (const auto& p : scene.frames[k].tracks)
        if (p.id == b.id) {
          points += (n++ ? " " : "") + pt(m.x(p.u), m.y(p.v));
          break;
        }
    if (n > 1)
      s += "<polyline class=\"tail\" points=\"" + points + "\" fill=\"none\" stroke=\"" + track_colour(b.id) +
           "\" stroke-width=\"1.5\" stroke-opacity=\"0.7\"/>\n";
  }
  for (const auto& b : fr.gt) {
    const bool dashed = b.verdict == BoxVerdict::Ignored || b.verdict == BoxVerdict::NotEvaluated;
    s += "<path class=\"gt " + std::string(verdict_key(b.verdict)) + "\" data-id=\"" + std::to_string(b.id) + "\" d=\"" +
         box_path(b, m) + "\" fill=\"none\" stroke=\"" + gt_box_colour() + "\" stroke-width=\"2\"" +
         (dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>\n";
  }
  for (const auto& b : fr.tracks) {
    const bool faint = b.verdict == BoxVerdict::Dropped || b.verdict == BoxVerdict::NotEvaluated;
    s += "<path class=\"track " + std::string(verdict_key(b.verdict)) + "\" data-id=\"" + std::to_string(b.id) +
         "\" d=\"" + box_path(b, m) + "\" fill=\"" + track_colour(b.id) + "\" fill-opacity=\"" + (faint ? "0.08" : "0.25") +
         "\" stroke=\"" + track_colour(b.id) + "\" stroke-width=\"2\"" +
         (faint ? " stroke-dasharray=\"4 3\" stroke-opacity=\"0.6\"" : "") + "/>\n";
    s += "<text x=\"" + num(m.x(b.u) + 6, 1) + "\" y=\"" + num(m.y(b.v) - 6, 1) + "\" font-size=\"11\" fill=\"" +
         track_colour(b.id) + "\">" + std::to_string(b.id) + "</text>\n";
  }
  // Callouts: a ring at the box and its text beside it.
  int row = 0;
  for (const auto& ev : scene.events) {
    if (ev.frame != fr.frame) continue;
    const std::string& c = event_colour(ev.kind);
    const double x = m.x(ev.u), y = m.y(ev.v), r = std::max(12.0, 3.0 * m.scale);
    s += "<circle class=\"event " + std::string(scene_event_key(ev.kind)) + "\" cx=\"" + num(x, 1) + "\" cy=\"" +
         num(y, 1) + "\" r=\"" + num(r, 1) + "\" fill=\"none\" stroke=\"" + c + "\" stroke-width=\"3\"/>\n";
    s += "<text class=\"event-label\" x=\"" + num(x + r + 4, 1) + "\" y=\"" + num(y + 4 + 12 * (row++ % 3), 1) +
         "\" font-size=\"12\" fill=\"" + c + "\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\">" +
         xml_escape(ev.text) + "</text>\n";
  }
  char caption[256];
  std::snprintf(caption, sizeof caption, "%s %s frame %d: %zu GT (black), %zu tracked; grid 10 m", scene.protocol.c_str(),
                scene.sequence.c_str(), fr.frame, fr.gt.size(), fr.tracks.size());
  s += "<text x=\"8\" y=\"" + std::to_string(height - 10) + "\" font-size=\"13\" fill=\"#333\">" + xml_escape(caption) +
       "</text>\n</svg>\n";
  return s;
}

std::vector<std::pair<std::string, std::string>> scene_viewer_files(const Scene& scene, const ViewerOptions& opt) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("index.html", render_scene_html(scene, opt));
  for (size_t i = 0; i < scene.frames.size(); ++i) files.emplace_back(frame_svg_name(scene, i), render_frame_svg(scene, i, opt));
  return files;
}

}  // namespace nova
