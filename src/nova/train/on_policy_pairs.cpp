#include "nova/train/on_policy_pairs.hpp"

#include "nova/core/iou.hpp"
#include "nova/track/forwarding_scorer.hpp"
#include "nova/track/tracker.hpp"

namespace nova::train {
namespace {

// The wrapped scorer in every hook; after its score() records the cells it accepts (gated: every
// gated cell it evaluated).
class RecordingScorer : public ForwardingScorer {
 public:
  RecordingScorer(PairScorer& inner, std::vector<PairSample>& out, bool gated)
      : ForwardingScorer(inner), out_(out), gated_(gated) {}

  void set_sequence(std::size_t index, const Sequence* seq) {
    index_ = index;
    seq_ = seq;
  }

  void score(const ScoreRequest& req, PairScores& scores) override {
    inner().score(req, scores);
    for (int r = 0; r < static_cast<int>(req.tracks.size()); ++r) {
      const Track& t = *req.tracks[r];
      const double thr = inner().yes_threshold(t.label).value_or(0.5);
      for (int c = 0; c < static_cast<int>(req.detections.size()); ++c) {
        if (!req.gate->at(r, c) || !scores.was_evaluated(r, c) || (!gated_ && !(scores.at(r, c) >= thr))) continue;
        PairSample s;
        s.history = t.history;
        s.candidate = req.detections[c];
        const int identity = t.last.gt_id;
        s.same = identity >= 0 && s.candidate.gt_id == identity;
        s.kind = SampleKind::OnPolicy;
        s.sequence = index_;
        s.track_id = identity;
        s.frame = req.frame;
        if (s.same && seq_ && req.frame >= 0 && static_cast<std::size_t>(req.frame) < seq_->gt.size())
          for (const GtObject& g : seq_->gt[req.frame])
            if (g.track_id == identity) s.iou_target = iou_3d(s.candidate.box, g.box);
        out_.push_back(std::move(s));
      }
    }
  }

 private:
  std::vector<PairSample>& out_;
  std::size_t index_ = 0;
  const Sequence* seq_ = nullptr;
  bool gated_ = false;
};

}  // namespace

std::vector<PairSample> collect_on_policy_pairs(const std::vector<Sequence>& sequences, ScorerSetup& setup,
                                                OnPolicyStats* stats, bool gated) {
  std::vector<PairSample> out;
  RecordingScorer recorder(*setup.scorer, out, gated);
  Tracker tracker(setup.tracker, recorder);
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    recorder.set_sequence(i, &sequences[i]);
    tracker.run(sequences[i]);
  }
  if (stats) {
    stats->pairs = static_cast<long>(out.size());
    stats->same = 0;
    for (const auto& s : out) stats->same += s.same ? 1 : 0;
  }
  return out;
}

}  // namespace nova::train
