#pragma once
// A dataset's sequences handed out one at a time, so that a command over thousands of sequences
// holds one of them (issue 14): names and frame counts up front, each sequence read when asked
// for — whole, or frame by frame where the format can, so that memory is flat in a sequence's
// length too. DatasetFormat::open (dataset_format.hpp) makes one.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "nova/data/detection.hpp"

namespace nova {

// One sequence's frames in order (index 0, 1, …), detections only.
class FrameReader {
 public:
  virtual ~FrameReader() = default;
  // Fills `frame` with the next frame; false after the last.
  virtual bool next(Frame& frame) = 0;
};

class SequenceSource {
 public:
  virtual ~SequenceSource() = default;
  virtual std::size_t size() const = 0;
  virtual const std::string& name(std::size_t i) const = 0;
  // Frames read(i) / frames(i) yield (what the format says before reading, where it cannot know).
  virtual long num_frames(std::size_t i) const = 0;
  // The whole sequence i, ground truth included when the source was opened with labels. Each
  // sequence is handed out once (a source may give its memory away).
  virtual Sequence read(std::size_t i) = 0;
  // Sequence i frame by frame, instead of read(i). The default hands out read(i); formats that
  // can read a frame at a time override it.
  virtual std::unique_ptr<FrameReader> frames(std::size_t i);
};

// The sequences of a source named in `names`, as indices in the source's order; a name the
// source does not hold is a nova::Error prefixed by `where` (as select_sequences words it).
std::vector<std::size_t> select_sequence_indices(const SequenceSource& source, const std::vector<std::string>& names,
                                                 const std::string& where);

// A source over sequences already in memory (formats that read a dataset whole).
std::unique_ptr<SequenceSource> make_in_memory_source(std::vector<Sequence> sequences);
// The frames of a sequence already read.
std::unique_ptr<FrameReader> make_frame_reader(Sequence sequence);

}  // namespace nova
