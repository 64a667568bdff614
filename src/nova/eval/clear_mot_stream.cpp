#include "nova/eval/clear_mot_stream.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>

#include "nova/core/error.hpp"

namespace nova {
namespace {

// A spilled cell no threshold admits: cost 1 − (−1) = 2 exceeds every 1 − iou_threshold.
constexpr double kSpilledGatedIou = -1.0;

// The state of one sequence between passes. IoU is kept only in the cells a pass can match
// (1 − IoU ≤ 1 − threshold, the evaluator's own test); viewers' `source` fields are dropped.
void spill(const ClearMotSequenceState& state, double iou_threshold, ScratchFile& f) {
  const ClearMotSequence& s = state.sequence();
  const double max_match_cost = 1.0 - iou_threshold;
  f.put_string(s.name);
  f.put(static_cast<std::int64_t>(s.far_frames));
  f.put(static_cast<std::uint64_t>(s.frames.size()));
  for (size_t t = 0; t < s.frames.size(); ++t) {
    const ClearMotFrame& fr = s.frames[t];
    f.put(static_cast<std::uint32_t>(fr.gt.size()));
    for (const ClearMotGt& g : fr.gt) {
      f.put(static_cast<std::int32_t>(g.track_id));
      f.put(static_cast<std::uint8_t>(g.ignored));
    }
    f.put(static_cast<std::uint32_t>(fr.preds.size()));
    for (size_t k = 0; k < fr.preds.size(); ++k) {
      f.put(static_cast<std::int32_t>(fr.preds[k].track_id));
      f.put(fr.preds[k].score);
      f.put(static_cast<std::uint8_t>(fr.preds[k].ignorable));
      f.put(static_cast<std::uint8_t>(state.matched_ever()[t][k]));
    }
    std::uint32_t cells = 0;
    for (double iou : fr.iou) cells += 1.0 - iou <= max_match_cost;
    f.put(cells);
    for (size_t c = 0; c < fr.iou.size(); ++c)
      if (1.0 - fr.iou[c] <= max_match_cost) {
        f.put(static_cast<std::uint32_t>(c));
        f.put(fr.iou[c]);
      }
  }
  f.put(static_cast<std::uint64_t>(s.unevaluated.size()));
  for (const ClearMotPred& p : s.unevaluated) {
    f.put(static_cast<std::int32_t>(p.track_id));
    f.put(p.score);
  }
}

ClearMotSequenceState unspill(ScratchFile& f) {
  ClearMotSequence s;
  s.name = f.get_string();
  s.far_frames = f.get<std::int64_t>();
  s.frames.resize(f.get<std::uint64_t>());
  std::vector<std::vector<char>> matched(s.frames.size());
  for (size_t t = 0; t < s.frames.size(); ++t) {
    ClearMotFrame& fr = s.frames[t];
    fr.gt.resize(f.get<std::uint32_t>());
    for (ClearMotGt& g : fr.gt) {
      g.track_id = f.get<std::int32_t>();
      g.ignored = f.get<std::uint8_t>() != 0;
    }
    fr.preds.resize(f.get<std::uint32_t>());
    matched[t].resize(fr.preds.size());
    for (size_t k = 0; k < fr.preds.size(); ++k) {
      fr.preds[k].track_id = f.get<std::int32_t>();
      fr.preds[k].score = f.get<double>();
      fr.preds[k].ignorable = f.get<std::uint8_t>() != 0;
      matched[t][k] = static_cast<char>(f.get<std::uint8_t>());
    }
    fr.iou.assign(fr.gt.size() * fr.preds.size(), kSpilledGatedIou);
    for (std::uint32_t n = f.get<std::uint32_t>(); n > 0; --n) {
      const std::uint32_t c = f.get<std::uint32_t>();
      if (c >= fr.iou.size()) throw Error("clear-mot: a scratch file holds a cell outside its frame");
      fr.iou[c] = f.get<double>();
    }
  }
  s.unevaluated.resize(f.get<std::uint64_t>());
  for (ClearMotPred& p : s.unevaluated) {
    p.track_id = f.get<std::int32_t>();
    p.score = f.get<double>();
  }
  return ClearMotSequenceState(std::move(s), std::move(matched));
}

}  // namespace

ClearMotStream::ClearMotStream(ClearMotOptions options, const std::string& scratch_dir)
    : opt_(options), scratch_dir_(scratch_dir) {}

void ClearMotStream::add(ClearMotSequence sequence) {
  ClearMotSequenceState state(std::move(sequence));
  scratch_scores_.clear();
  state.run(-10000, opt_, first_, &scratch_scores_);  // the unfiltered pass, as evaluate() starts
  tp_scores_.add(scratch_scores_);
  if (!spill_) spill_ = std::make_unique<ScratchFile>(scratch_dir_);
  spill(state, opt_.iou_threshold, *spill_);
  ++sequences_;
}

ClearMotResult ClearMotStream::finish() {
  ClearMotResult res;
  const ClearMotRun first = finish_clear_mot_pass(first_, -10000, 1.0);
  const auto [thresholds, levels] = sweep_thresholds_of_runs(tp_scores_.runs(), first.tp + first.fn, opt_.num_levels);

  // The sweep, a sequence at a time: each sequence runs every threshold in order, into that
  // threshold's totals; its state after the sweep goes to a second spill for the best pass.
  std::vector<ClearMotPassTotals> sweep(thresholds.size());
  auto after_sweep = std::make_unique<ScratchFile>(scratch_dir_);
  if (spill_) spill_->rewind();
  for (long s = 0; s < sequences_; ++s) {
    ClearMotSequenceState state = unspill(*spill_);
    for (size_t k = 0; k < thresholds.size(); ++k) state.run(thresholds[k], opt_, sweep[k]);
    spill(state, opt_.iou_threshold, *after_sweep);
  }
  spill_.reset();

  const double best_threshold = summarise_recall_sweep(
      thresholds, levels, opt_.num_levels,
      [&](size_t k) { return finish_clear_mot_pass(sweep[k], thresholds[k], levels[k]); }, res);

  ClearMotPassTotals best;
  after_sweep->rewind();
  for (long s = 0; s < sequences_; ++s) unspill(*after_sweep).run(best_threshold, opt_, best);
  res.best = finish_clear_mot_pass(best, best_threshold, 1.0);
  return res;
}

}  // namespace nova
