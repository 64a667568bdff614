#pragma once
// Where tracker results go as they are made, so that a command writes each sequence when it is
// tracked and frees it (issue 14): a sequence arrives frame by frame between begin_sequence and
// end_sequence, and commit() makes every sequence appear at once (a KITTI result folder is
// staged next to --out and renamed whole; nothing appears without commit). DatasetFormat::
// result_sink (dataset_format.hpp) makes one.
#include <string>
#include <vector>

#include "nova/data/tracking_result.hpp"

namespace nova {

class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void begin_sequence(const std::string& name) = 0;
  // The next frame's reported objects (frame 0, 1, … of the current sequence).
  virtual void add_frame(const std::vector<TrackedObject>& objects) = 0;
  virtual void end_sequence() = 0;
  virtual void commit() = 0;
  // A folder on the output's filesystem for scratch files of this output (ScratchFile); by
  // default the system's temporary folder.
  virtual std::string scratch_dir() const { return ""; }

  // begin_sequence, add_frame for every frame, end_sequence.
  void write(const SequenceResult& result);
};

}  // namespace nova
