#pragma once
// TrackerConfig — the lifecycle, gating and association settings of the tracker loop, parsed from a
// preset's `tracker:` section (docs/design.md §1.5). Every key is optional; unknown keys are errors.
//
//   tracker:
//     history: 3                 # L, observations kept per track
//     class_gate: true           # tracks only match detections of their own class (or group)
//     class_groups: none         # label-robust association (ours): with class_gate, a track may
//                                #   also take a detection of another class in its group, e.g.
//                                #   [[car, truck, bus, trailer], [motorcycle, bicycle]]; one
//                                #   assignment per group
//     track_class: last          # a track's class: last = the last matched detection's label (the
//                                #   release); vote = the most frequent label of its matches (ours;
//                                #   a label flip does not change the reported class)
//     rule: yes_threshold        # yes_threshold: cells with p < yes thr are infeasible before the
//                                #   assignment (NOVA); threshold_after: assign on every gated cell,
//                                #   then drop matches with p < yes thr (AB3DMOT)
//     distance_weight: 0.1       # w in cost = (1 - p) + w * distance [1/m]
//     motion: none               # none: gate/measure distances from the last box (the release);
//                                # constant_velocity: from a CV Kalman prediction (our extension).
//                                # The kinematic scorer (and the LM on its prior) always runs
//                                # constant velocity with kinematic.noise / kinematic.report, and
//                                # its own tracker: block may not set motion or report
//     report: detection          # box written per track: the last matched detection (a lost track:
//                                # the prediction, with constant_velocity); state (needs
//                                # constant_velocity): the Kalman posterior when matched, its
//                                # prediction when lost (our extension, as AB3DMOT)
//     yes_threshold: 0.42
//     detection_threshold: 0.1   # detections below are ignored (score units of the detector)
//     birth_threshold: 0.1       # unmatched detections at or above start tracks
//     gate: none                 # centre-distance gate [m], or none
//     min_hits: 1                # tentative until hits >= min_hits
//     max_age: 3                 # removed once misses > max_age [frames]
//     assignment: hungarian      # or greedy
//     emit_lost: true            # report lost (not yet removed) tracks
//     lost_score: 0              # score reported for lost tracks, or "kept" (as matched ones)
//     score: detection           # reported score: detection (last matched) or mean (track's mean)
//     hit_bonus: 0               # + hit_bonus · min(hits, hit_cap) on reported scores
//     hit_cap: 1
//     hit_credit: one            # what a match adds to the hits of the bonus: one (AB3DMOT), or
//                                #   p_yes: the LM's p_yes that it continues the track (ours; a
//                                #   track the LM doubts ranks lower; one where no p_yes is given)
//     confirm_score: none        # a matched detection scoring >= this confirms the track at once
//     warmup_output: false       # AB3DMOT: report tentative tracks while frame <= min_hits
//     output_score: frame        # frame: each row keeps the score reported at its frame (online);
//                                # track_mean: every row of a track gets the track's mean over the
//                                # sequence, rounded to 1/64, so the protocol's re-averaging is
//                                # exact (ours, offline; track/track_mean_scores.hpp)
//     classes:                   # per-class overrides of the per-class keys (all but history,
//                                # class_gate, rule, distance_weight, warmup_output)
//       pedestrian: {detection_threshold: 0.06}
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nova/track/track_motion.hpp"

namespace nova {

enum class AssignmentMethod { Hungarian, Greedy };
enum class ReportedScore {
  Detection,  // the last matched detection's score
  Mean,       // mean score of the track's matched detections so far
};
// What one match adds to the hits that earn the hit bonus.
enum class HitCredit {
  One,   // every match counts 1 (AB3DMOT's hit count)
  PYes,  // the identity judge's p_yes for the match (PairScores::confidence), 1 where it gave none
};
enum class OutputScore {
  Frame,      // each row: the score the tracker reported at that frame
  TrackMean,  // each row: its track's mean over the sequence, on a dyadic step (offline)
};
// How a track's class (Track::label: reported, and the key of its per-class settings) is decided.
enum class TrackClassRule {
  LastDetection,  // the label of the last matched detection (NOVA release, AB3DMOT)
  Vote,           // the most frequent label over the track's matched detections; ties keep the current
};
enum class FeasibilityRule {
  YesThresholdBefore,  // NOVA: feasible iff p >= yes threshold; no threshold afterwards
  ThresholdAfter,      // AB3DMOT: every gated cell feasible; matches with p < threshold dropped
};

// Settings that may differ per class (keyed by the track's / detection's canonical label).
struct ClassTrackerConfig {
  double detection_threshold = -1e300;  // min detection score to take part at all
  double birth_threshold = -1e300;      // min score of an unmatched detection to start a track
  std::optional<double> gate;           // [m] max 3D centre distance track→detection; none = no gate
  double yes_threshold = 0.5;           // p_yes needed for a match
  int min_hits = 1;
  int max_age = 3;                      // [frames] removed once misses > max_age
  AssignmentMethod assignment = AssignmentMethod::Hungarian;
  bool emit_lost = false;               // report lost (not yet removed) tracks
  std::optional<double> lost_score;     // score reported for lost tracks; none = as matched ones
  // Score written for a reported box (the KITTI protocol ranks tracks by their mean reported
  // score): the matched detection's, or the running mean over the track's matched detections,
  // plus hit_bonus · min(hits, hit_cap) so that tracks with more evidence rank higher.
  ReportedScore score = ReportedScore::Detection;
  double hit_bonus = 0;                 // [score units per hit], >= 0
  int hit_cap = 1;                      // hits beyond this earn no further bonus
  HitCredit hit_credit = HitCredit::One; // how a match counts towards those hits
  // A track is confirmed once hits >= min_hits, or at once when a matched detection (the birth
  // one included) scores >= confirm_score; none = hits only.
  std::optional<double> confirm_score;
};

struct TrackerConfig {
  int history_length = 3;               // L
  bool class_gate = true;
  // Classes that may match each other under the class gate (no class in two groups); a class in no
  // group forms its own.
  std::vector<std::vector<std::string>> class_groups;
  TrackClassRule track_class = TrackClassRule::LastDetection;
  FeasibilityRule rule = FeasibilityRule::YesThresholdBefore;
  double distance_weight = 0.0;         // [1/m]
  // The tracks' motion model (track_motion.hpp): `motion:` and `report:` here, or the kinematic
  // scorer's noise and report when that scorer (or the LM on its prior) runs.
  MotionConfig motion;
  bool warmup_output = false;
  OutputScore output_score = OutputScore::Frame;
  ClassTrackerConfig defaults;
  std::map<std::string, ClassTrackerConfig> classes;  // full per-class settings (defaults + overrides)

  const ClassTrackerConfig& for_class(const std::string& label) const;
  // The assignment group of a label: the index of its class group, or the label itself.
  std::string group_of(const std::string& label) const;
  // Whether a track of class `track_label` may be matched to a detection labelled `det_label`.
  bool may_match(const std::string& track_label, const std::string& det_label) const {
    return !class_gate || track_label == det_label || (!class_groups.empty() && group_of(track_label) == group_of(det_label));
  }
};

// Applies the keys of a `tracker:`-shaped node on top of `config` (so a scorer's section can
// override the common one). `where` names the section in errors ("configs/kitti.yaml: tracker.gate").
void apply_tracker_config(const YAML::Node& node, const std::string& path, const std::string& where,
                          TrackerConfig& config);

TrackerConfig parse_tracker_config(const YAML::Node& node, const std::string& path,
                                   const std::string& where = "tracker");

// Multi-line, YAML-like description of the effective settings (printed at the start of a run).
std::string format_tracker_config(const TrackerConfig& config);
// The section's keys as a Markdown table (key, values, default, what it does), from the same key
// table that parses them (`nova config keys`, docs/config_reference.md).
std::string tracker_config_reference();

const char* to_string(AssignmentMethod m);
const char* to_string(FeasibilityRule r);
const char* to_string(ReportedScore s);
const char* to_string(HitCredit c);

}  // namespace nova
