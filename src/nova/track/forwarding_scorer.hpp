#pragma once
// ForwardingScorer — a PairScorer that hands every hook to an inner scorer. A scorer that changes
// one part of another (the oracle's decision, a recorder of the pairs asked) derives from it and
// overrides that part only, so motion, lifecycle hooks and the reported box stay the inner one's.
#include <memory>

#include "nova/track/pair_scorer.hpp"

namespace nova {

class ForwardingScorer : public PairScorer {
 public:
  explicit ForwardingScorer(PairScorer& inner) : inner_(inner) {}

  std::string name() const override { return inner_.name(); }
  void begin_sequence(const std::string& name) override { inner_.begin_sequence(name); }
  void predict(std::span<Track* const> tracks, int frame) override { inner_.predict(tracks, frame); }
  void score(const ScoreRequest& request, PairScores& scores) override { inner_.score(request, scores); }
  void on_match(Track& track, const Detection& det) override { inner_.on_match(track, det); }
  void on_birth(Track& track) override { inner_.on_birth(track); }
  void on_miss(Track& track) override { inner_.on_miss(track); }
  void on_remove(const Track& track) override { inner_.on_remove(track); }
  Box3D report_box(const Track& track) const override { return inner_.report_box(track); }
  std::optional<double> yes_threshold(const std::string& label) const override { return inner_.yes_threshold(label); }
  std::string run_summary() const override { return inner_.run_summary(); }
  bool may_start_track(std::size_t c) const override { return inner_.may_start_track(c); }

 protected:
  PairScorer& inner() { return inner_; }
  const PairScorer& inner() const { return inner_; }

 private:
  PairScorer& inner_;
};

}  // namespace nova
