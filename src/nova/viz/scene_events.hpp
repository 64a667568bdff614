#pragma once
// One sequence as `nova viz` shows it: per frame the ground-truth and tracked boxes in bird's-eye
// view, each with the evaluator's verdict, and the events — ID switch, fragmentation, false
// positive, miss, class switch — of the evaluator's OWN best-MOTA pass (ClearMotMatchLog), so the
// viewer shows exactly what the protocol counted, not a re-implementation of it.
//
// BEV coordinates: u to the right, v forward, the ego sensor at the origin of every frame (each
// frame in its own ego frame; no ego-motion compensation). KITTI camera boxes: u = x, v = z;
// LiDAR boxes (V2X): u = −y, v = x. A world-frame scene (nuScenes: u = global x, v = global y)
// instead gives each frame's ego pose, and viewers centre each frame on it.
#include <cmath>
#include <string>
#include <vector>

#include "nova/eval/clear_mot_lidar.hpp"
#include "nova/eval/kitti_protocol.hpp"

namespace nova {

enum class BoxVerdict : char {
  Matched,        // a true positive (GT or track box)
  Missed,         // GT: a false negative
  Ignored,        // GT ignored by the protocol, or an ignorable unmatched / ignored-matched track box
  FalsePositive,  // track box
  Dropped,        // track box whose track's mean score lies below its class's best threshold
  NotEvaluated,   // a type no evaluated class loads (KITTI: truck, tram, misc)
};

struct BevBox {
  int id = -1;           // GT track id or tracker id
  std::string type;      // as the data names it, lower case ("car", "van", …)
  double u = 0, v = 0;   // centre [m]
  double length = 0, width = 0;  // [m]
  double heading = 0;    // [rad] direction of the length axis, counter-clockwise from +u
  double score = 0;      // track boxes: the score as written
  BoxVerdict verdict = BoxVerdict::NotEvaluated;
  int partner = -1;      // the matched box's id (GT → tracker id, track → GT id), −1 = none
};

struct SceneFrame {
  int frame = 0;  // frame number in the dataset
  std::vector<BevBox> gt, tracks;
  // The ego vehicle: the origin facing +v, unless the scene is in the world frame.
  double ego_u = 0, ego_v = 0;      // [m]
  double ego_heading = M_PI / 2;    // [rad] counter-clockwise from +u
};

enum class SceneEventKind : char { IdSwitch, Fragmentation, FalsePositive, Miss, ClassSwitch };

// "ids", "frag", "fp", "miss", "class".
const char* scene_event_key(SceneEventKind kind);

struct SceneEvent {
  SceneEventKind kind = SceneEventKind::Miss;
  int frame = 0;              // dataset frame number
  std::string cls;            // the evaluated class ("car"); class switch: the new type
  int gt_id = -1;             // GT track id (IDS, FRAG, miss)
  int track_id = -1;          // tracker id (IDS, FRAG: the id now; FP; class switch)
  int previous_track_id = -1; // IDS: the id before; FRAG: the id of the previous appearance (−1 = missed)
  double u = 0, v = 0;        // [m] where the callout points
  std::string text;           // one line, e.g. "ID switch: GT 5 track 3 → 7"
};

// A class's best-MOTA pass over all evaluated sequences, as `nova eval` reports it.
struct SceneClassSummary {
  std::string cls;
  double threshold = 0;  // track-mean score threshold of the best-MOTA pass (NaN: none)
  ClearMotRun best;      // its numbers (all evaluated sequences; −1 = a count the protocol leaves undefined)
  // Events of that pass in the shown sequence and frames.
  long ids = 0, frag = 0, fp = 0, fn = 0;
};

struct Scene {
  std::string protocol;     // "kitti"
  bool world_frame = false; // boxes in one world frame, the ego moving (SceneFrame::ego_*)
  std::string sequence;     // "0000"
  std::string frame_note;   // what u and v are in the data's own coordinates
  int sequence_frames = 0;  // frames the evaluator allocates for the sequence
  std::vector<SceneFrame> frames;  // the selected frames, in order
  std::vector<SceneEvent> events;  // in the selected frames, by frame
  std::vector<SceneClassSummary> classes;
};

struct SceneRequest {
  std::string sequence;                   // empty = the first sequence
  int first_frame = -1, last_frame = -1;  // inclusive; −1 = the sequence's first / last frame
};

// Drops the sequences without a result file, so that the protocol is run on the sequences that
// were tracked (AB3DMOT's evaluator refuses a class with a result file missing; `nova eval` would
// count them as sequences without predictions). Returns a note naming them, or "" when none.
// Throws nova::Error when `required` (a sequence name, or "") or every sequence lacks one.
std::string keep_sequences_with_results(KittiEvalData& data, const std::string& required);

// Runs the KITTI protocol (each class's sweep over all of `data`'s sequences) with a match log
// of the best-MOTA pass and collects the requested sequence and frames. Throws nova::Error for an
// unknown sequence (naming the seqmap and the sequences) or frames outside the sequence.
Scene collect_kitti_scene(const KittiEvalData& data, const KittiEvalOptions& options, const SceneRequest& request);

// The same for the AB3DMOT protocol on LiDAR-frame boxes (V2X-Seq-SPD: `protocol` "v2x"), over
// `classes`; frames are the sequence's frame indices. `where` names the ground truth in errors.
Scene collect_lidar_scene(const std::string& protocol, const std::string& where, const std::vector<Sequence>& gt,
                          const std::vector<SequenceResult>& results, const std::vector<std::string>& classes,
                          const LidarEvalOptions& options, const SceneRequest& request);

// Building blocks of the collectors (scene_events.cpp, nuscenes_scene.cpp).

// Checks the request's frames against scene.sequence_frames and makes scene.frames; returns the
// first and last frame. Throws nova::Error naming the sequence's frames.
std::pair<int, int> select_scene_frames(Scene& scene, const SceneRequest& request);

// A track at one frame, for class switches: a track whose type differs from its previous
// appearance's (the protocols evaluate each class on its own, so it leaves one class's evaluation
// and enters another's). Adds one event per switch within [first, last].
struct TrackAppearance {
  int frame = 0, id = 0;
  std::string type;
  double u = 0, v = 0;
};
void add_class_switches(Scene& scene, std::vector<TrackAppearance> rows, int first, int last);

// Orders the events by frame, then kind.
void sort_scene_events(Scene& scene);

}  // namespace nova
