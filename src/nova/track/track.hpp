#pragma once
// Track — one tracked object as the tracker loop (docs/design.md §1.5) keeps it: identity, the last L
// observations, the counters of the lifecycle, and the box its motion model predicts for this frame.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "nova/data/detection.hpp"

namespace nova {

enum class TrackState {
  Tentative,  // alive, hits < min_hits: not reported (except during AB3DMOT's warm-up frames)
  Active,     // hits >= min_hits and matched in the current frame
  Lost,       // hits >= min_hits, missed in the current frame, not yet removed
  Removed,    // misses > max_age: gone, kept only long enough for the removal hook
};

const char* to_string(TrackState s);

struct Track {
  int id = 0;                      // unique within a sequence, starts at 1
  std::string label;               // the track's class (TrackerConfig::track_class: the last
                                   // matched detection's label, or the vote over its matches)
  // Matched detections per label (birth included), for TrackClassRule::Vote; few labels per track.
  std::vector<std::pair<std::string, int>> label_votes;
  TrackState state = TrackState::Tentative;
  // The last L matched detections, oldest first (frame index, label and score included).
  // This is exactly what the language-model prompt serialises (docs/design.md §1.2).
  std::vector<Detection> history;
  Detection last;                  // the last matched detection (== history.back())
  Box3D predicted;                 // box used for gating, scoring and the distance cost this frame,
                                   // from the motion model (track_motion.hpp; none: last.box)
  int hits = 0;                    // matched detections in total, the birth detection included
  int misses = 0;                  // frames since the last match (AB3DMOT's time_since_update)
  int age = 0;                     // frames since birth
  double score_sum = 0;            // Σ scores of all matched detections (birth included)
  // Hits as credited for the hit bonus (ClassTrackerConfig::hit_credit): the birth counts 1, each
  // match 1, or the judge's p_yes of that match (PairScores::confidence) under hit_credit: p_yes.
  double credited_hits = 0;
  bool score_confirmed = false;    // a matched detection reached the class's confirm_score
  std::size_t slot = 0;            // dense per-track storage index (the motion model's filters, a
                                   // scorer's caches): stable for the track's life, reused after removal
};

}  // namespace nova
