#pragma once
// Tracker — the online frame loop of docs/design.md §1.5 behind the PairScorer seam:
//   filter detections (per-class detection threshold) → motion prediction (track_motion.hpp:
//   none / CV Kalman) → gate → scorer.score
//   → cost (1 − p) + w·distance with the feasibility rule → Hungarian / greedy per class
//   → update matched tracks, age unmatched ones, remove those with misses > max_age, birth
//   → emit active tracks (+ lost ones when configured).
//
//   KinematicScorer scorer(kcfg);                 // or any PairScorer
//   Tracker tracker(tracker_config, scorer);
//   SequenceResult res = tracker.run(sequence);   // or begin_sequence() + step(frame) per frame
//
// One frame never throws on data: bad boxes are gated out, a scorer exception is counted in
// FrameStats and leaves that frame's tracks unmatched.
#include <cstdint>
#include <string>
#include <vector>

#include "nova/data/tracking_result.hpp"
#include "nova/track/assignment.hpp"
#include "nova/track/track_motion.hpp"
#include "nova/track/pair_scorer.hpp"
#include "nova/track/tracker_config.hpp"

namespace nova {

struct FrameStats {
  int detections = 0;       // in the frame
  int used_detections = 0;  // after the detection threshold
  int tracks = 0;           // live tracks before association
  int gated_pairs = 0;
  int evaluated_pairs = 0;
  int matches = 0, births = 0, removals = 0, reported = 0;
  bool scorer_failed = false;
  // When the scorer kept a reference (PairScores::has_reference, e.g. the LM on the kinematic
  // prior): associations made by exactly one of the two decisions, and in either of them.
  bool compared = false;
  int changed_matches = 0, compared_matches = 0;
};

struct RunStats {
  long frames = 0, gated_pairs = 0, evaluated_pairs = 0, matches = 0, births = 0, scorer_failures = 0;
  long compared_frames = 0, compared_matches = 0, changed_matches = 0;  // FrameStats::compared
  std::string first_scorer_error;
  void add(const FrameStats& f);
};

// "lm changed N of M associations (P %)": the run's associations made or refused differently from
// the reference decision kept by the scorer (its prior), over those made by either; "" when the
// scorer kept no reference.
std::string changed_associations_line(const std::string& scorer_name, const RunStats& stats);

// Whether a matched (or birth) detection confirms its track regardless of hits (confirm_score).
bool confirms_by_score(const ClassTrackerConfig& c, const Detection& d);
// The score written for a reported box of `t` (tracker_config.hpp: score, hit_bonus, hit_cap).
double reported_score(const ClassTrackerConfig& c, const Track& t);

class Tracker {
 public:
  Tracker(TrackerConfig config, PairScorer& scorer);

  void begin_sequence(const std::string& name);
  // Tracks one frame; returns what to report for it (valid until the next call).
  const std::vector<TrackedObject>& step(const Frame& frame);
  // begin_sequence + step for every frame.
  SequenceResult run(const Sequence& sequence);

  const std::vector<Track>& tracks() const { return tracks_; }  // live tracks after the last step
  const FrameStats& last_frame_stats() const { return frame_stats_; }
  const RunStats& run_stats() const { return run_stats_; }
  const TrackerConfig& config() const { return config_; }
  const TrackMotion& motion() const { return motion_; }  // the tracks' motion model (filters by slot)

 private:
  // The stages of step(), in order (tracker.cpp).
  void select_detections(const Frame& frame);
  void predict_tracks();
  void associate(int frame_index, std::vector<Match>& matches);
  void update_tracks(const std::vector<Match>& matches, std::vector<char>& det_matched);
  void prune_tracks();
  void spawn_tracks(const std::vector<char>& det_matched);
  void report_tracks(int frame_index);

  double yes_threshold_for(const std::string& label) const;
  // One-to-one matches from a score matrix (rows = track_ptrs_, cols = dets_) under the gate,
  // the feasibility rule and the per-group assignment (groups_ as associate set them); returns
  // the gated evaluated cells.
  int solve(const std::vector<float>& p, const std::vector<std::uint8_t>& evaluated, std::vector<Match>& matches);
  void new_track(const Detection& det);

  TrackerConfig config_;
  PairScorer& scorer_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  int frame_count_ = 0;  // frames stepped in this sequence (1-based after the first step)
  std::vector<std::size_t> free_slots_;
  TrackMotion motion_;  // the tracks' motion model (config_.motion), by Track::slot
  std::size_t next_slot_ = 0;
  // Per-frame scratch, kept to avoid reallocations.
  std::vector<Detection> dets_;
  std::vector<Track*> track_ptrs_;
  GateMask gate_;
  PairScores scores_;
  bool frame_scored_ = false;  // scores_ belongs to this frame (the scorer was asked)
  CostMatrix sub_cost_;
  // Assignment groups of the frame (set by associate, read by solve): per track row, per detection
  // column, and the distinct ones in order of first appearance among the rows.
  std::vector<std::string> row_group_, col_group_, groups_;
  std::vector<TrackedObject> out_;
  FrameStats frame_stats_;
  RunStats run_stats_;
};

}  // namespace nova
