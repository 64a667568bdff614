#include "nova/data/sequence_source.hpp"

#include <unordered_map>
#include <unordered_set>

#include "nova/core/error.hpp"

namespace nova {
namespace {

// Frames of a sequence read whole.
class WholeSequenceFrames : public FrameReader {
 public:
  explicit WholeSequenceFrames(Sequence seq) : seq_(std::move(seq)) {}
  bool next(Frame& frame) override {
    if (next_ >= seq_.frames.size()) return false;
    frame = std::move(seq_.frames[next_++]);
    return true;
  }

 private:
  Sequence seq_;
  std::size_t next_ = 0;
};

class InMemorySource : public SequenceSource {
 public:
  explicit InMemorySource(std::vector<Sequence> s) : seqs_(std::move(s)) {
    for (const Sequence& q : seqs_) {
      names_.push_back(q.name);
      counts_.push_back(static_cast<long>(q.frames.size()));
    }
  }
  std::size_t size() const override { return seqs_.size(); }
  const std::string& name(std::size_t i) const override { return names_.at(i); }
  long num_frames(std::size_t i) const override { return counts_.at(i); }
  Sequence read(std::size_t i) override { return std::move(seqs_.at(i)); }

 private:
  std::vector<Sequence> seqs_;
  std::vector<std::string> names_;  // kept when a sequence has been handed out
  std::vector<long> counts_;
};

}  // namespace

std::unique_ptr<FrameReader> SequenceSource::frames(std::size_t i) {
  Sequence s = read(i);
  s.gt.clear();
  return make_frame_reader(std::move(s));
}

std::unique_ptr<FrameReader> make_frame_reader(Sequence sequence) {
  return std::make_unique<WholeSequenceFrames>(std::move(sequence));
}

std::vector<std::size_t> select_sequence_indices(const SequenceSource& source, const std::vector<std::string>& names,
                                                 const std::string& where) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < source.size(); ++i) index.emplace(source.name(i), i);
  for (const std::string& n : names)
    if (!index.count(n)) throw Error(where + ": sequence '" + n + "' is not in the dataset");
  std::vector<std::size_t> out;
  const std::unordered_set<std::string> wanted(names.begin(), names.end());
  for (std::size_t i = 0; i < source.size(); ++i)
    if (wanted.count(source.name(i))) out.push_back(i);
  return out;
}

std::unique_ptr<SequenceSource> make_in_memory_source(std::vector<Sequence> sequences) {
  return std::make_unique<InMemorySource>(std::move(sequences));
}

}  // namespace nova
