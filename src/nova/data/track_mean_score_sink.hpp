#pragma once
// `tracker.output_score: track_mean` for results written as they are tracked (issue 14). A
// track's mean is known only once the track has ended, so frames are spooled to a scratch file as
// they come, and a frame goes on to the wrapped sink — every box's score replaced by its track's
// mean rounded to `step` — as soon as every track in it has ended (end_tracks_except tells the
// sink which are still alive; end_sequence ends them all). In memory: a running sum per track
// with rows still spooled, which is bounded by the tracks alive around the oldest spooled frame,
// not by the sequence's length. The result is write_track_mean_scores (track/track_mean_scores.hpp)
// on the whole sequence, to the bit (tests/track/test_track_mean_score_sink.cpp holds them equal).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nova/data/result_sink.hpp"
#include "nova/data/scratch_file.hpp"

namespace nova {

class TrackMeanScoreSink : public ResultSink {
 public:
  // `inner` must outlive this sink; `step` > 0 (kTrackMeanScoreStep).
  TrackMeanScoreSink(ResultSink& inner, double step);
  void begin_sequence(const std::string& name) override;
  void add_frame(const std::vector<TrackedObject>& objects) override;
  // Every track id not in `alive_ids` (the tracker's live tracks after the last frame) has
  // reported its last box: its mean is final, and frames whose tracks are all final are passed
  // on. Optional: without it frames wait for end_sequence. A track reported again while boxes of
  // it are still spooled is a nova::Error.
  void end_tracks_except(const std::vector<int>& alive_ids);
  void end_sequence() override;
  void commit() override { inner_.commit(); }
  std::string scratch_dir() const override { return inner_.scratch_dir(); }

 private:
  struct TrackScores {
    double total = 0;
    long count = 0;
    long last_frame = 0;  // the frame of its last box so far
    bool ended = false;
    double mean = 0;      // once ended
  };
  using Key = std::pair<std::string, int>;  // the protocol groups boxes per class and track id
  void write_ready_frames();

  ResultSink& inner_;
  double step_;
  std::unique_ptr<ScratchFile> spool_;
  long frames_in_ = 0, frames_out_ = 0;  // frames added / passed on
  std::vector<TrackedObject> head_;      // the oldest spooled frame, once read back
  bool head_read_ = false;
  std::map<Key, TrackScores> tracks_;     // tracks with boxes in frames not yet passed on
  std::map<int, std::vector<Key>> live_;  // track id → its keys, until the track ends
};

}  // namespace nova
