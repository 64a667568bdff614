#pragma once
// OnlineTracker — nova's per-frame API for a program that tracks inside its own process (an
// autonomy stack, a ROS 2 node, a Python loop): built from a dataset preset, it takes one frame
// of detections at a time and returns that frame's tracks. No file is read after construction
// and none is written. Thread-compatible: one tracker per thread (no shared mutable state
// between trackers; the scorer registry is only read).
//
//   nova::OnlineTracker tracker("configs/kitti.yaml");          // kinematic scorer
//   tracker.reset("drive_0001");
//   for (each frame) {
//     std::vector<nova::Detection> dets = ...;   // box (x fwd, y left, z up, centre) [m, rad], label, score
//     for (const nova::TrackOutput& t : tracker.step(dets, timestamp_s)) use(t.id, t.box, t.label, t.score);
//   }
//   nova::SequenceResult all = tracker.finish();  // the whole sequence, scores as `nova track` writes them
//
// Boxes are in the association frame of the preset's data (docs/design.md §1.1: LiDAR-like, x
// forward, y left, z up, box centre). With an ego pose per frame the tracker associates in the
// world frame — so a parked car stays put while the vehicle drives — and returns boxes in the
// frame's own ego frame again.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nova/data/detection.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/tracking_result.hpp"
#include "nova/track/track.hpp"
#include "nova/track/tracker_config.hpp"

namespace nova {

// Where the ego vehicle is in a fixed world frame: world = Rz(yaw) · ego + (x, y, z) [m, rad].
// Ground-plane motion only (roll and pitch are ignored, as the trackers' boxes have yaw only).
struct EgoPose {
  double x = 0, y = 0, z = 0;
  double yaw = 0;
};

// One track reported for a frame.
struct TrackOutput {
  int id = 0;            // unique within the sequence, from 1
  Box3D box;             // association frame of the input (the ego frame when a pose was given)
  std::string label;     // the track's class (canonical preset label)
  double score = 0;      // the score the tracker reports for this frame (tracker.score rules)
  TrackState state = TrackState::Active;  // Active (matched now), Lost (coasting), Tentative
};

struct OnlineTrackerOptions {
  std::string scorer = "kinematic";  // a scorer registry name: kinematic, lm (needs the LM module)
  // Scorer options as `nova track` takes them: model, adapter, and the --scorer-opt keys.
  std::map<std::string, std::string> scorer_options;
  // Labels the preset does not list are errors (false) or tracked as open-vocabulary classes (true).
  bool allow_unlisted_labels = false;
};

class OnlineTracker {
 public:
  // Throws nova::Error (one line, naming the file and key) on a bad preset, scorer or model.
  explicit OnlineTracker(const std::string& preset_path, OnlineTrackerOptions options = {});
  OnlineTracker(const DatasetPreset& preset, OnlineTrackerOptions options = {});
  ~OnlineTracker();
  OnlineTracker(OnlineTracker&&) noexcept;
  OnlineTracker& operator=(OnlineTracker&&) noexcept;

  // Starts a new sequence: every track is dropped, ids restart at 1.
  void reset(const std::string& sequence_name = "");

  // Tracks one frame. Labels are canonicalised by the preset ("Van" → car on KITTI). Throws
  // nova::Error naming the detection and field on a non-finite box or score, a negative size or
  // an unknown label; the tracker is then unchanged. The reference is valid until the next call.
  const std::vector<TrackOutput>& step(const std::vector<Detection>& detections, double timestamp = 0,
                                       const std::optional<EgoPose>& ego_pose = std::nullopt);

  // Every frame of the current sequence so far, with the preset's output-score rule applied
  // (tracker.output_score: track_mean rewrites each row with its track's mean): exactly what
  // `nova track` writes for the same detections.
  SequenceResult finish() const;

  int frames() const;                          // frames stepped in this sequence
  const TrackerConfig& tracker_config() const;
  const DatasetPreset& preset() const;
  std::string scorer_description() const;      // effective scorer settings, YAML-like

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nova
