#include "nova/model/prompt.hpp"

#include <cstdio>

#include "nova/core/angle.hpp"
#include "nova/core/error.hpp"

namespace nova::model {

namespace {

// The `<box>` slot, or in text mode the box's numbers (2 decimals; our format — the paper only
// says "numbers written into the prompt"): "Box:[x,y,z,l,w,h,yaw,score]".
std::string box_slot(const Detection& d, const PromptOptions& opt) {
  if (opt.geometry == GeometryMode::BoxToken) return kBoxToken;
  char buf[160];
  std::snprintf(buf, sizeof buf, "Box:[%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f]", d.box.x, d.box.y, d.box.z, d.box.l,
                d.box.w, d.box.h, d.box.yaw, d.score);
  return buf;
}

std::string shown_label(const Detection& d, const ClassSplit& split, const PromptOptions& opt) {
  return split.prompt_label(split.canonical(d.label), opt.hybrid);
}

}  // namespace

const char* to_string(GeometryFrame f) {
  switch (f) {
    case GeometryFrame::Absolute: return "absolute";
    case GeometryFrame::TrackRelative: return "track_relative";
    case GeometryFrame::TrackExtrapolated: return "track_extrapolated";
  }
  return "?";
}

GeometryFrame parse_geometry_frame(const std::string& text, const std::string& where) {
  if (text == "absolute") return GeometryFrame::Absolute;
  if (text == "track_relative") return GeometryFrame::TrackRelative;
  if (text == "track_extrapolated") return GeometryFrame::TrackExtrapolated;
  throw Error(where + ": unknown geometry frame '" + text + "' (absolute, track_relative, track_extrapolated)");
}

std::array<float, kBoxFeatures> box_features(const Detection& d) {
  const Box3D& b = d.box;
  return {float(b.x / 10), float(b.y / 10), float(b.z / 10), float(b.l),   float(b.w),
          float(b.h),      float(b.l * b.w * b.h), float(b.yaw), float(d.score)};
}

std::array<float, kBoxFeatures> box_features(const Detection& d, GeometryFrame frame, const Detection* anchor) {
  if (frame == GeometryFrame::Absolute) return box_features(d);
  const Box3D& b = d.box;
  const Box3D a = anchor ? anchor->box : Box3D{};  // no anchor: offsets from the origin, yaw 0
  return {float(b.x - a.x), float(b.y - a.y), float(b.z - a.z), float(b.l), float(b.w), float(b.h),
          float(b.l * b.w * b.h), float(wrap_angle(b.yaw - a.yaw)), float(d.score)};
}

const Detection* geometry_anchor(std::span<const Detection> history, const PromptOptions& opt) {
  if (opt.frame == GeometryFrame::Absolute) return nullptr;
  auto shown = shown_history(history, opt);
  return shown.empty() ? nullptr : &shown.back();
}

std::array<float, kBoxFeatures> candidate_box_features(std::span<const Detection> history, const Detection& candidate,
                                                       const PromptOptions& opt) {
  const Detection* anchor = geometry_anchor(history, opt);
  if (opt.frame != GeometryFrame::TrackExtrapolated || anchor == nullptr) return box_features(candidate, opt.frame, anchor);
  auto shown = shown_history(history, opt);
  Detection expected = *anchor;
  if (shown.size() >= 2) {
    const Detection& before = shown[shown.size() - 2];
    const int gap = anchor->frame - before.frame;  // [frames] between the two newest shown boxes
    if (gap > 0) {
      const double ahead = static_cast<double>(candidate.frame - anchor->frame) / gap;
      expected.box.x += (anchor->box.x - before.box.x) * ahead;
      expected.box.y += (anchor->box.y - before.box.y) * ahead;
      expected.box.z += (anchor->box.z - before.box.z) * ahead;
    }
  }
  return box_features(candidate, GeometryFrame::TrackRelative, &expected);
}

const std::string& prompt_header() {
  static const std::string h = "Task: 3D Association.\nHistory:\n";
  return h;
}

std::span<const Detection> shown_history(std::span<const Detection> history, const PromptOptions& opt) {
  NOVA_ASSERT(opt.history_length >= 1);
  const size_t L = static_cast<size_t>(opt.history_length);
  return history.size() > L ? history.subspan(history.size() - L) : history;
}

std::string history_section(std::span<const Detection> history, const ClassSplit& split,
                            const PromptOptions& opt) {
  auto shown = shown_history(history, opt);
  std::string s;
  if (shown.empty()) s += "(none)\n";
  for (size_t i = 0; i < shown.size(); ++i) {
    s += box_slot(shown[i], opt) + " Role:history_" + std::to_string(i) + " Class:" + shown_label(shown[i], split, opt) +
         " Frame:" + std::to_string(shown[i].frame) + "\n";
  }
  s += "Candidate:\n";
  return s;
}

std::string candidate_section(const Detection& c, const ClassSplit& split, const PromptOptions& opt) {
  return box_slot(c, opt) + " Role:candidate Class:" + shown_label(c, split, opt) + " Frame:" + std::to_string(c.frame) +
         "\nQuestion: Is this the same object?\nAnswer:";
}

std::string serialize_prompt(std::span<const Detection> history, const Detection& candidate,
                             const ClassSplit& split, const PromptOptions& opt) {
  return prompt_header() + history_section(history, split, opt) + candidate_section(candidate, split, opt);
}

std::vector<std::array<float, kBoxFeatures>> prompt_box_features(std::span<const Detection> history,
                                                                 const Detection& candidate,
                                                                 const PromptOptions& opt) {
  std::vector<std::array<float, kBoxFeatures>> out;
  if (opt.geometry != GeometryMode::BoxToken) return out;
  const Detection* anchor = geometry_anchor(history, opt);
  for (const auto& d : shown_history(history, opt)) out.push_back(box_features(d, opt.frame, anchor));
  out.push_back(candidate_box_features(history, candidate, opt));
  return out;
}

std::vector<std::string> prompt_corpus(const ClassSplit& split, int max_frame) {
  std::vector<std::string> corpus;
  std::vector<std::string> labels = split.classes();
  labels.push_back("unknown_object");
  PromptOptions opt;
  for (int f = 0; f <= max_frame; ++f) {
    const std::string& lab = labels[f % labels.size()];
    std::vector<Detection> hist;
    for (int k = 0; k < 3 && f - 3 + k >= 0; ++k) {
      Detection d;
      d.frame = f - 3 + k;
      d.label = labels[(f + k) % labels.size()];
      hist.push_back(d);
    }
    Detection c;
    c.frame = f;
    c.label = lab;
    for (bool hybrid : {true, false}) {
      opt.hybrid = hybrid;
      const std::string p = serialize_prompt(hist, c, split, opt);
      corpus.push_back(p + (f % 2 ? kYesToken : kNoToken));
    }
  }
  return corpus;
}

}  // namespace nova::model
