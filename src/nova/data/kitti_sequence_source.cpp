#include "nova/data/kitti_sequence_source.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "nova/core/error.hpp"
#include "nova/data/line_reader.hpp"

namespace nova {
namespace fs = std::filesystem;
namespace {

// One detection file read row by row: the next row's detection waits in pending().
class DetectionRows {
 public:
  DetectionRows(const std::string& path, const KittiCalib& calib, const ClassSplit& split)
      : lines_(path), calib_(calib), split_(split) {
    advance();
  }
  const std::optional<Detection>& pending() const { return pending_; }
  long pending_line() const { return lines_.line_number(); }
  const std::string& path() const { return lines_.path(); }
  void advance() {
    pending_.reset();
    std::string line;
    while (!pending_ && lines_.next(line))
      pending_ = parse_kitti_detection(line, FieldContext{lines_.path(), lines_.line_number()}, calib_, split_);
  }
  Detection take() {
    Detection d = std::move(*pending_);
    advance();
    return d;
  }

 private:
  LineReader lines_;
  const KittiCalib& calib_;
  const ClassSplit& split_;
  std::optional<Detection> pending_;
};

// A sequence's detection files merged by frame (each file in frame order).
class KittiFrames : public FrameReader {
 public:
  KittiFrames(const std::vector<std::string>& files, KittiCalib calib, const ClassSplit& split, int num_frames)
      : calib_(std::move(calib)), num_frames_(num_frames) {
    for (const auto& f : files) files_.push_back(std::make_unique<DetectionRows>(f, calib_, split));
  }
  bool next(Frame& frame) override {
    if (next_ >= num_frames_) return false;
    frame.index = next_;
    frame.detections.clear();
    for (auto& rows : files_) {
      while (rows->pending() && rows->pending()->frame == next_) frame.detections.push_back(rows->take());
      // Opening found the file in frame order; a row behind now means it changed since.
      if (rows->pending() && rows->pending()->frame < next_)
        throw error_at(rows->path(), rows->pending_line(), "frame " + std::to_string(rows->pending()->frame) +
                                                                " after frame " + std::to_string(next_) +
                                                                " (the file changed while it was read)");
    }
    ++next_;
    return true;
  }

 private:
  KittiCalib calib_;  // the rows' readers refer to it
  std::vector<std::unique_ptr<DetectionRows>> files_;
  int num_frames_, next_ = 0;
};

class KittiSequences : public SequenceSource {
 public:
  KittiSequences(const std::string& root, const ClassSplit& split, const KittiLoadOptions& opt)
      : root_(root), split_(split), opt_(opt) {
    if (!fs::is_directory(root)) throw Error(root + ": not a directory");
    {
      std::vector<SeqmapEntry> seqmap = read_seqmap((fs::path(root) / "seqmap.txt").string());
      infos_.reserve(seqmap.size());  // kept for the whole run: sized once
      for (SeqmapEntry& e : seqmap) infos_.push_back(Info{std::move(e), 0, true});
    }
    for (Info& info : infos_) check(info);
  }
  std::size_t size() const override { return infos_.size(); }
  const std::string& name(std::size_t i) const override { return infos_.at(i).entry.name; }
  long num_frames(std::size_t i) const override { return infos_.at(i).frames; }
  Sequence read(std::size_t i) override {
    const SeqmapEntry& e = infos_.at(i).entry;
    return read_kitti_sequence(root_, e, read_kitti_sequence_calib(root_, e), split_, opt_, false);
  }
  std::unique_ptr<FrameReader> frames(std::size_t i) override {
    const Info& info = infos_.at(i);
    if (!info.in_frame_order || !opt_.load_detections) return SequenceSource::frames(i);
    return std::make_unique<KittiFrames>(kitti_detection_files(root_, info.entry, opt_.detector),
                                         read_kitti_sequence_calib(root_, info.entry), split_, info.frames);
  }

 private:
  struct Info {
    SeqmapEntry entry;
    int frames = 0;             // what read(i) holds: the seqmap's count, or more where rows lie past it
    bool in_frame_order = true;  // every detection file's frames non-decreasing
  };

  // Reads every file of the sequence once, a row at a time, as read_kitti_sequence would.
  void check(Info& info) const {
    const SeqmapEntry& e = info.entry;
    const KittiCalib calib = read_kitti_sequence_calib(root_, e);
    int extent = e.num_frames;
    if (opt_.load_detections)
      for (const std::string& path : kitti_detection_files(root_, e, opt_.detector)) {
        int last = -1;
        for (DetectionRows rows(path, calib, split_); rows.pending(); rows.advance()) {
          const int f = rows.pending()->frame;
          info.in_frame_order = info.in_frame_order && f >= last;
          last = std::max(last, f);
          extent = std::max(extent, f + 1);
        }
      }
    if (const std::string label_path = kitti_label_file(root_, e, opt_); !label_path.empty())
      extent = std::max<int>(extent, read_kitti_labels(label_path, calib, split_, e.num_frames).size());
    warn_kitti_frames_past_seqmap(e, extent);
    info.frames = extent;
  }

  std::string root_;
  ClassSplit split_;
  KittiLoadOptions opt_;
  std::vector<Info> infos_;
};

}  // namespace

std::unique_ptr<SequenceSource> open_kitti_sequences(const std::string& root, const ClassSplit& split,
                                                     const KittiLoadOptions& options) {
  return std::make_unique<KittiSequences>(root, split, options);
}

}  // namespace nova
