// Tracks a KITTI sequence frame by frame with nova's per-frame API, as a vehicle's stack would:
// detections in, that frame's tracks out. Reading the folder is only here to have detections to
// feed; the tracker itself reads and writes no file. A ROS 2 node wraps the same three calls:
// construct the tracker in on_configure, reset() on a new drive, step() in the detection callback
// (with the frame's ego pose from TF), publishing the returned tracks.
//
// Usage: online_tracker PRESET KITTI_DIR SEQUENCE [OUT_DIR]
//   prints one line per frame (frame, tracks, first track), and with OUT_DIR writes the sequence
//   in KITTI format exactly as `nova track --config PRESET --data KITTI_DIR --sequences SEQUENCE` does.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <nova/nova.hpp>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s PRESET KITTI_DIR SEQUENCE [OUT_DIR]\n", argv[0]);
    return 2;
  }
  try {
    const nova::DatasetPreset preset = nova::load_preset(argv[1]);
    auto kitti = nova::make_dataset_format("kitti");
    std::vector<nova::Sequence> seqs =
        nova::select_sequences(kitti->read(argv[2], preset, nova::DatasetReadOptions{}), {argv[3]}, "SEQUENCE");

    nova::OnlineTracker tracker(preset);  // the kinematic scorer; OnlineTrackerOptions picks another
    tracker.reset(seqs[0].name);
    for (const nova::Frame& frame : seqs[0].frames) {
      const double timestamp = 0.1 * frame.index;  // [s] KITTI runs at 10 Hz
      const std::vector<nova::TrackOutput>& tracks = tracker.step(frame.detections, timestamp);
      std::printf("frame %d: %zu tracks", frame.index, tracks.size());
      if (!tracks.empty())
        std::printf(" (first: id %d %s at x %.2f y %.2f m, score %.3f, %s)", tracks[0].id, tracks[0].label.c_str(),
                    tracks[0].box.x, tracks[0].box.y, tracks[0].score, nova::to_string(tracks[0].state));
      std::printf("\n");
    }
    if (argc > 4) kitti->write_results(argv[4], argv[2], {tracker.finish()});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "online_tracker: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
