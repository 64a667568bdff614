#pragma once
// ForwardingScorer — a PairScorer that hands every call to an inner scorer. A scorer that changes
// one part of another (the oracle's decision, a recorder of the pairs asked) derives from it and
// overrides that part only, so thresholds and the run summary stay the inner one's.
#include <memory>

#include "nova/track/pair_scorer.hpp"

namespace nova {

class ForwardingScorer : public PairScorer {
 public:
  explicit ForwardingScorer(PairScorer& inner) : inner_(inner) {}

  std::string name() const override { return inner_.name(); }
  void begin_sequence(const std::string& name) override { inner_.begin_sequence(name); }
  void score(const ScoreRequest& request, PairScores& scores) override { inner_.score(request, scores); }
  std::optional<double> yes_threshold(const std::string& label) const override { return inner_.yes_threshold(label); }
  std::string run_summary() const override { return inner_.run_summary(); }

 protected:
  PairScorer& inner() { return inner_; }
  const PairScorer& inner() const { return inner_; }

 private:
  PairScorer& inner_;
};

}  // namespace nova
