#pragma once
// The NOVA association prompt (docs/design.md §1.2), torch-free. One prompt per (track, candidate):
//
//   Task: 3D Association.
//   History:
//   <box> Role:history_0 Class:car Frame:3
//   ...
//   Candidate:
//   <box> Role:candidate Class:Unknown Frame:6
//   Question: Is this the same object?
//   Answer:
//
// Lines joined by '\n', no trailing newline. The prompt is built from three pieces so the fast
// scorer can share them: header (same for every pair) + history section (same for every
// candidate of a track) + candidate section. Every piece boundary sits right after a '\n', before
// a line start (`<box>`, "(none)" or "Box:["). The fast path encodes the header with
// Tokenizer::encode and the later pieces with encode_continuation (a piece opening with plain
// text continues the text before it: no SentencePiece "▁" of its own); '\n' ends a pre-token in
// the byte-level pipelines and is a byte-fallback token that no merge joins in the SentencePiece
// ones, so the pieces' ids join to the whole prompt's (tests: TokenizerPromptPieces, FastPath).
#include <array>
#include <span>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"

namespace nova::model {

inline constexpr const char* kBoxToken = "<box>";
inline constexpr const char* kYesToken = " Yes";
inline constexpr const char* kNoToken = " No";
inline constexpr int kBoxFeatures = 9;

// How a box enters the prompt: the `<box>` token whose embedding the Geometry Encoder replaces
// (the method), or the numbers written as text (the paper's "text geometry" ablation, Table III).
enum class GeometryMode { BoxToken, Text };

// The frame the Geometry Encoder's position and yaw features are in. A property of a trained
// model (stored in its geo_components.safetensors metadata), not a free inference switch.
enum class GeometryFrame {
  Absolute,       // the release: absolute in the association frame, positions / 10 (docs/design.md §1.3)
  TrackRelative,  // ours: relative to the track's newest shown history box (the anchor), in metres,
                  // yaw relative to the anchor's; the network compares offsets instead of having to
                  // subtract two absolute embeddings, which a small model trained briefly does badly
  TrackExtrapolated,  // ours: history as TrackRelative; the candidate relative to where the track's
                      // two newest shown boxes put it at the candidate's frame (constant velocity), so
                      // its offset is the miss distance the kinematic prior measures, not one the
                      // network has to work out from the history
};
const char* to_string(GeometryFrame f);
// "absolute" / "track_relative" / "track_extrapolated"; throws nova::Error "<where>: unknown geometry frame ..." otherwise.
GeometryFrame parse_geometry_frame(const std::string& text, const std::string& where);

struct PromptOptions {
  int history_length = 3;  // L: the last L observations are shown, oldest first
  bool hybrid = true;      // Novel / unlisted labels shown as "Unknown"
  GeometryMode geometry = GeometryMode::BoxToken;
  GeometryFrame frame = GeometryFrame::Absolute;
};

// Geometry Encoder input of one box (docs/design.md §1.3), in this order:
// [x/10, y/10, z/10, l, w, h, l·w·h, yaw, score] — metres, radians, detector score.
std::array<float, kBoxFeatures> box_features(const Detection& d);
// The same in `frame`: for TrackRelative and a non-null anchor,
// [x−ax, y−ay, z−az, l, w, h, l·w·h, wrap(yaw−ayaw), score] (metres, radians in [−π, π));
// TrackRelative without an anchor (an empty history) gives offsets from the origin.
std::array<float, kBoxFeatures> box_features(const Detection& d, GeometryFrame frame, const Detection* anchor);
// The anchor of a history for `opt.frame`: its newest shown box, or null (Absolute, or empty).
const Detection* geometry_anchor(std::span<const Detection> history, const PromptOptions& opt);
// The candidate's features in `opt.frame`. TrackExtrapolated: relative to the newest shown box
// moved by the velocity of the two newest shown boxes [m/frame] times the frames from it to the
// candidate (one shown box: not moved); the other frames: box_features(candidate, frame, anchor).
std::array<float, kBoxFeatures> candidate_box_features(std::span<const Detection> history, const Detection& candidate,
                                                       const PromptOptions& opt);

// "Task: 3D Association.\nHistory:\n"
const std::string& prompt_header();
// History lines (or "(none)") followed by "Candidate:\n"; uses the last L entries of `history`.
std::string history_section(std::span<const Detection> history, const ClassSplit& split,
                            const PromptOptions& opt);
// "<box> Role:candidate Class:… Frame:…\nQuestion: Is this the same object?\nAnswer:"
std::string candidate_section(const Detection& candidate, const ClassSplit& split, const PromptOptions& opt);
// header + history section + candidate section.
std::string serialize_prompt(std::span<const Detection> history, const Detection& candidate,
                             const ClassSplit& split, const PromptOptions& opt);
// The boxes whose features fill the prompt's `<box>` slots, in slot order (history, candidate);
// empty in text-geometry mode.
std::vector<std::array<float, kBoxFeatures>> prompt_box_features(std::span<const Detection> history,
                                                                 const Detection& candidate,
                                                                 const PromptOptions& opt);
// The history entries a prompt shows (the last L).
std::span<const Detection> shown_history(std::span<const Detection> history, const PromptOptions& opt);

// A corpus of prompts + decision tokens covering every label and role, for training a compact
// tokenizer that keeps the prompt short and ` Yes` / ` No` single tokens.
std::vector<std::string> prompt_corpus(const ClassSplit& split, int max_frame);

}  // namespace nova::model
