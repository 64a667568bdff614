#pragma once
// PairScorer — the seam of the whole system (docs/design.md §2): given the live tracks and the frame's
// detections, return p_yes ∈ [0, 1] for every gated (track, detection) pair, plus which cells were
// evaluated. The kinematic scorer (assoc/kinematic_scorer.hpp) and the language-model scorer
// (assoc/lm/) implement it; the tracker, the benchmarks and the ablations treat them alike.
//
// A scorer only scores: the tracker owns motion (track/track_motion.hpp sets Track::predicted
// before score() is called), the lifecycle and the reported boxes. Per frame, Tracker::step calls
//   score(request, scores)   — ONE call with ALL tracks × ALL detections of the frame and the
//                              gate mask, so a batched scorer can put every gated pair into a
//                              single forward pass (and share each track's history prefix
//                              across its candidates). Fill scores.p for the cells it evaluates
//                              and mark them in scores.evaluated; cells left unevaluated are
//                              infeasible. Evaluating a gated-out cell is allowed (it stays
//                              infeasible); skipping gated-in cells is how a scorer prunes.
//                              A scorer may also mark a column's detection as one that must not
//                              start a track this frame (PairScores::veto_birth).
// begin_sequence() resets per-sequence state.
//
// What a scorer sees of a track: Track::history = the last L matched Detections, oldest first,
// each with frame index, canonical label, score and box (association frame) — exactly the input
// of the NOVA prompt (docs/design.md §1.2). Candidates are full Detections of the current frame.
//
// Errors: score() may throw on an internal failure; the tracker catches it, counts it in
// FrameStats, and treats that frame's pairs as unmatched (one frame never throws).
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "nova/data/detection.hpp"
#include "nova/track/track.hpp"

namespace nova {

// tracks.size() x detections.size() boolean mask, row-major (1 = pair survived gating).
struct GateMask {
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> allowed;
  bool at(int r, int c) const { return allowed[static_cast<std::size_t>(r) * cols + c] != 0; }
  std::size_t count() const;
};

struct ScoreRequest {
  int frame = 0;
  std::span<const Track* const> tracks;      // rows
  std::span<const Detection> detections;     // columns (already filtered by detection threshold)
  const GateMask* gate = nullptr;
};

// Scorer output, sized rows x cols by the tracker before score() (p = 0, evaluated = 0).
struct PairScores {
  int rows = 0, cols = 0;
  std::vector<float> p;                 // p_yes per cell
  std::vector<std::uint8_t> evaluated;  // 1 = p is meaningful
  // A composite scorer (a refiner on a prior) may keep the prior's own scores here before it
  // changes any cell, so the tracker can count the associations the refiner changed.
  bool has_reference = false;
  std::vector<float> reference_p;
  std::vector<std::uint8_t> reference_evaluated;
  // A scorer with a judge of identity (the LM refining the kinematic prior) may state, per cell,
  // its p_yes that the pair is one object, independent of how the cell was decided (NaN = not
  // judged). The tracker credits a match's hit by it (ClassTrackerConfig::hit_credit).
  bool has_confidence = false;
  std::vector<float> confidence;
  void reset(int r, int c);
  void set_confidence(int r, int c, float value) {
    if (!has_confidence) confidence.assign(p.size(), std::numeric_limits<float>::quiet_NaN());
    has_confidence = true;
    confidence[static_cast<std::size_t>(r) * cols + c] = value;
  }
  // The judge's p_yes for a cell, NaN when none was stated.
  float confidence_at(int r, int c) const {
    return has_confidence ? confidence[static_cast<std::size_t>(r) * cols + c]
                          : std::numeric_limits<float>::quiet_NaN();
  }
  // Columns whose detection may not start a track this frame, when left unmatched (a refiner that
  // vetoed it, PriorFusion::suppress_vetoed); empty = none.
  std::vector<std::uint8_t> birth_vetoed;
  void veto_birth(int c) {
    if (birth_vetoed.empty()) birth_vetoed.assign(static_cast<std::size_t>(cols), 0);
    birth_vetoed[static_cast<std::size_t>(c)] = 1;
  }
  bool may_start_track(int c) const { return birth_vetoed.empty() || !birth_vetoed[static_cast<std::size_t>(c)]; }
  void keep_reference() {
    reference_p = p;
    reference_evaluated = evaluated;
    has_reference = true;
  }
  void set(int r, int c, float value) {
    const std::size_t i = static_cast<std::size_t>(r) * cols + c;
    p[i] = value;
    evaluated[i] = 1;
  }
  void clear(int r, int c) {  // back to "not evaluated" (the cell becomes infeasible)
    const std::size_t i = static_cast<std::size_t>(r) * cols + c;
    p[i] = 0.0f;
    evaluated[i] = 0;
  }
  float at(int r, int c) const { return p[static_cast<std::size_t>(r) * cols + c]; }
  bool was_evaluated(int r, int c) const { return evaluated[static_cast<std::size_t>(r) * cols + c] != 0; }
};

class PairScorer {
 public:
  virtual ~PairScorer() = default;
  virtual std::string name() const = 0;
  virtual void begin_sequence(const std::string& sequence_name) {}
  virtual void score(const ScoreRequest& request, PairScores& scores) = 0;
  // A scorer whose p has its own calibrated match threshold for a class states it here (the
  // kinematic scorer maps AB3DMOT's per-class GIoU / distance thresholds); nullopt = use the
  // tracker config's yes_threshold.
  virtual std::optional<double> yes_threshold(const std::string& track_label) const { return std::nullopt; }
  // One line on what the scorer did over the run so far (printed by `nova track`); "" = nothing.
  virtual std::string run_summary() const { return ""; }
};

}  // namespace nova
