#include "nova/track/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/track/gating.hpp"
#include "nova/track/track_mean_scores.hpp"

namespace nova {

bool confirms_by_score(const ClassTrackerConfig& c, const Detection& d) {
  return c.confirm_score && d.score >= *c.confirm_score;
}

double reported_score(const ClassTrackerConfig& c, const Track& t) {
  const double base = c.score == ReportedScore::Mean && t.hits > 0 ? t.score_sum / t.hits : t.last.score;
  return base + c.hit_bonus * std::min(t.credited_hits, static_cast<double>(c.hit_cap));
}

// The track's class after a match labelled `label` (TrackerConfig::track_class).
static void vote_for_label(Track& t, const std::string& label, TrackClassRule rule) {
  if (rule == TrackClassRule::LastDetection) {  // the release: no votes kept
    t.label = label;
    return;
  }
  auto it = std::find_if(t.label_votes.begin(), t.label_votes.end(), [&](const auto& v) { return v.first == label; });
  if (it == t.label_votes.end()) t.label_votes.emplace_back(label, 1);
  else ++it->second;
  if (t.label.empty()) {
    t.label = label;
    return;
  }
  int best = 0;
  for (const auto& [l, n] : t.label_votes)
    if (l == t.label) best = n;
  for (const auto& [l, n] : t.label_votes)
    if (n > best) {  // strictly more: a tie keeps the current class
      best = n;
      t.label = l;
    }
}

std::string changed_associations_line(const std::string& scorer_name, const RunStats& s) {
  if (s.compared_frames == 0) return "";
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.2f", s.compared_matches > 0 ? 100.0 * s.changed_matches / s.compared_matches : 0.0);
  return scorer_name + " changed " + std::to_string(s.changed_matches) + " of " + std::to_string(s.compared_matches) +
         " associations (" + pct + " %)";
}

void RunStats::add(const FrameStats& f) {
  ++frames;
  gated_pairs += f.gated_pairs;
  evaluated_pairs += f.evaluated_pairs;
  matches += f.matches;
  births += f.births;
  if (f.compared) {
    ++compared_frames;
    compared_matches += f.compared_matches;
    changed_matches += f.changed_matches;
  }
  scorer_failures += f.scorer_failed ? 1 : 0;
}

Tracker::Tracker(TrackerConfig config, PairScorer& scorer)
    : config_(std::move(config)), scorer_(scorer), motion_(config_.motion) {}

void Tracker::begin_sequence(const std::string& name) {
  tracks_.clear();
  next_id_ = 1;
  frame_count_ = 0;
  free_slots_.clear();
  next_slot_ = 0;
  motion_.clear();
  scorer_.begin_sequence(name);
}

double Tracker::yes_threshold_for(const std::string& label) const {
  if (auto t = scorer_.yes_threshold(label)) return *t;
  return config_.for_class(label).yes_threshold;
}

void Tracker::new_track(const Detection& det) {
  Track t;
  t.id = next_id_++;
  vote_for_label(t, det.label, config_.track_class);
  t.history.push_back(det);
  t.last = det;
  t.predicted = det.box;
  t.hits = 1;
  t.score_sum = det.score;
  t.credited_hits = 1;
  t.score_confirmed = confirms_by_score(config_.for_class(det.label), det);
  if (!free_slots_.empty()) {
    t.slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    t.slot = next_slot_++;
  }
  motion_.start(t);
  tracks_.push_back(std::move(t));
  ++frame_stats_.births;
}

void Tracker::associate(int frame_index, std::vector<Match>& matches) {
  const int nt = static_cast<int>(track_ptrs_.size()), nd = static_cast<int>(dets_.size());
  matches.clear();
  if (nt == 0 || nd == 0) return;
  compute_gate_mask(track_ptrs_, dets_, config_, gate_);
  frame_stats_.gated_pairs = static_cast<int>(gate_.count());
  if (frame_stats_.gated_pairs == 0) return;

  scores_.reset(nt, nd);
  frame_scored_ = true;
  try {
    ScoreRequest req{frame_index, track_ptrs_, dets_, &gate_};
    scorer_.score(req, scores_);
  } catch (const FatalError&) {
    throw;
  } catch (const std::exception& e) {
    frame_stats_.scorer_failed = true;
    if (run_stats_.first_scorer_error.empty())
      run_stats_.first_scorer_error = "frame " + std::to_string(frame_index) + ": " + e.what();
    return;
  }
  // Rows/cols per assignment group: one group per class (or class group) when the class gate is
  // on (AB3DMOT runs one tracker per class, with its own matching algorithm), else one for all.
  row_group_.resize(nt);
  col_group_.resize(nd);
  for (int r = 0; r < nt; ++r) row_group_[r] = config_.class_gate ? config_.group_of(track_ptrs_[r]->label) : "";
  for (int c = 0; c < nd; ++c) col_group_[c] = config_.class_gate ? config_.group_of(dets_[c].label) : "";
  groups_.clear();
  for (const std::string& g : row_group_)
    if (std::find(groups_.begin(), groups_.end(), g) == groups_.end()) groups_.push_back(g);

  frame_stats_.evaluated_pairs = solve(scores_.p, scores_.evaluated, matches);
  if (scores_.has_reference) {
    // What the prior alone would have matched on the same tracks and detections.
    std::vector<Match> reference;
    solve(scores_.reference_p, scores_.reference_evaluated, reference);
    frame_stats_.compared = true;
    int both = 0;
    for (const Match& m : matches) both += std::find(reference.begin(), reference.end(), m) != reference.end();
    const int made = static_cast<int>(matches.size()), ref = static_cast<int>(reference.size());
    frame_stats_.changed_matches = made + ref - 2 * both;
    frame_stats_.compared_matches = made + ref - both;
  }
}

int Tracker::solve(const std::vector<float>& p_cells, const std::vector<std::uint8_t>& evaluated,
                   std::vector<Match>& matches) {
  const int nt = static_cast<int>(track_ptrs_.size()), nd = static_cast<int>(dets_.size());
  matches.clear();
  int counted = 0;
  std::vector<int> rows, cols;
  std::vector<double> thr(nt);
  for (int r = 0; r < nt; ++r) thr[r] = yes_threshold_for(track_ptrs_[r]->label);
  const bool before = config_.rule == FeasibilityRule::YesThresholdBefore;
  const auto cell = [&](int r, int c) { return static_cast<std::size_t>(r) * nd + c; };

  for (const std::string& g : groups_) {
    rows.clear();
    cols.clear();
    for (int r = 0; r < nt; ++r)
      if (row_group_[r] == g) rows.push_back(r);
    for (int c = 0; c < nd; ++c)
      if (col_group_[c] == g) cols.push_back(c);
    if (rows.empty() || cols.empty()) continue;
    sub_cost_.resize(static_cast<int>(rows.size()), static_cast<int>(cols.size()));
    int feasible = 0;
    for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
      const int r = rows[i];
      for (int j = 0; j < static_cast<int>(cols.size()); ++j) {
        const int c = cols[j];
        if (!gate_.at(r, c) || !evaluated[cell(r, c)]) continue;
        float p = p_cells[cell(r, c)];
        if (!std::isfinite(p)) continue;
        ++counted;
        p = std::clamp(p, 0.0f, 1.0f);
        if (before && p < thr[r]) continue;
        double cost = 1.0 - p;
        if (config_.distance_weight > 0)
          cost += config_.distance_weight * centre_distance_3d(track_ptrs_[r]->predicted, dets_[c].box);
        sub_cost_.at(i, j) = cost;
        ++feasible;
      }
    }
    if (feasible == 0) continue;
    const AssignmentMethod method = config_.class_gate ? config_.for_class(track_ptrs_[rows.front()]->label).assignment
                                                       : config_.defaults.assignment;
    for (auto [i, j] : solve_assignment(sub_cost_, method)) {
      const int r = rows[i], c = cols[j];
      if (!before && p_cells[cell(r, c)] < thr[r]) continue;  // AB3DMOT: threshold after assignment
      matches.emplace_back(r, c);
    }
  }
  return counted;
}

// One frame, as the paper's §III loop (docs/design.md §1.5): each stage below is one call.
const std::vector<TrackedObject>& Tracker::step(const Frame& frame) {
  frame_stats_ = FrameStats{};
  ++frame_count_;
  out_.clear();
  select_detections(frame);
  frame_scored_ = false;
  std::vector<Match> matches;
  predict_tracks();
  associate(frame.index, matches);
  frame_stats_.matches = static_cast<int>(matches.size());
  std::vector<char> det_matched(dets_.size(), 0);
  update_tracks(matches, det_matched);
  prune_tracks();
  spawn_tracks(det_matched);
  report_tracks(frame.index);
  frame_stats_.reported = static_cast<int>(out_.size());
  run_stats_.add(frame_stats_);
  return out_;
}

// 1. The detections that take part at all: at or above their class's detection threshold.
void Tracker::select_detections(const Frame& frame) {
  dets_.clear();
  frame_stats_.detections = static_cast<int>(frame.detections.size());
  for (const Detection& d : frame.detections) {
    if (!(d.score >= config_.for_class(d.label).detection_threshold)) continue;
    dets_.push_back(d);
    dets_.back().frame = frame.index;
  }
  frame_stats_.used_detections = static_cast<int>(dets_.size());
}

// 2. Every live track's box for this frame (Track::predicted), from the motion model.
void Tracker::predict_tracks() {
  track_ptrs_.clear();
  for (Track& t : tracks_) {
    t.predicted = motion_.predict(t);
    track_ptrs_.push_back(&t);
  }
  frame_stats_.tracks = static_cast<int>(track_ptrs_.size());
}

// 3. Matched tracks take their detection (history, class vote, counters, motion update); the
// others age by one miss.
void Tracker::update_tracks(const std::vector<Match>& matches, std::vector<char>& det_matched) {
  std::vector<char> track_matched(track_ptrs_.size(), 0);
  for (auto [r, c] : matches) {
    Track& t = *track_ptrs_[r];
    const Detection& d = dets_[c];
    t.history.push_back(d);
    if (static_cast<int>(t.history.size()) > config_.history_length)
      t.history.erase(t.history.begin(), t.history.end() - config_.history_length);
    t.last = d;
    vote_for_label(t, d.label, config_.track_class);
    ++t.hits;
    t.misses = 0;
    t.score_sum += d.score;
    const ClassTrackerConfig& cc = config_.for_class(t.label);  // the class after the vote
    const float judged = scores_.confidence_at(r, c);
    t.credited_hits += cc.hit_credit == HitCredit::PYes && std::isfinite(judged)
                           ? std::clamp(static_cast<double>(judged), 0.0, 1.0)
                           : 1.0;
    t.score_confirmed = t.score_confirmed || confirms_by_score(cc, d);
    motion_.update(t, d.box);
    track_matched[r] = det_matched[c] = 1;
  }
  for (std::size_t r = 0; r < track_ptrs_.size(); ++r) {
    Track& t = *track_ptrs_[r];
    ++t.age;
    if (track_matched[r]) continue;
    ++t.misses;
  }
}

// 4. Tracks with misses > max_age are removed (before births, so their slots can be reused).
void Tracker::prune_tracks() {
  for (Track& t : tracks_) {
    if (t.misses > config_.for_class(t.label).max_age) {
      t.state = TrackState::Removed;
      free_slots_.push_back(t.slot);
      ++frame_stats_.removals;
    }
  }
  std::erase_if(tracks_, [](const Track& t) { return t.state == TrackState::Removed; });
}

// 5. Unmatched detections at or above their birth threshold start tracks (unless the scorer
// vetoed them this frame).
void Tracker::spawn_tracks(const std::vector<char>& det_matched) {
  for (std::size_t c = 0; c < dets_.size(); ++c) {
    if (det_matched[c]) continue;
    const Detection& d = dets_[c];
    if (!(d.score >= config_.for_class(d.label).birth_threshold) || !is_valid_box(d.box)) continue;
    if (frame_scored_ && !scores_.may_start_track(static_cast<int>(c))) continue;
    new_track(d);
  }
}

// 6. The frame's output: confirmed tracks (and lost ones where the class emits them), with the
// class's score rule; tentative ones during AB3DMOT's warm-up frames.
void Tracker::report_tracks(int frame_index) {
  for (Track& t : tracks_) {
    const ClassTrackerConfig& cc = config_.for_class(t.label);
    const bool confirmed = t.hits >= cc.min_hits || t.score_confirmed;
    const bool reportable = confirmed || (config_.warmup_output && frame_count_ <= cc.min_hits);
    if (t.misses == 0) t.state = confirmed ? TrackState::Active : TrackState::Tentative;
    else t.state = confirmed ? TrackState::Lost : TrackState::Tentative;
    if (!reportable) continue;
    if (t.misses > 0 && !cc.emit_lost) continue;
    TrackedObject o;
    o.track_id = t.id;
    o.det = t.last;
    o.det.label = t.label;  // the track's class (track_class), not necessarily the last detection's
    o.det.frame = frame_index;
    o.det.box = motion_.reported_box(t);
    o.det.score = reported_score(cc, t);
    if (t.misses > 0 && cc.lost_score) o.det.score = *cc.lost_score;
    out_.push_back(std::move(o));
  }
}

SequenceResult Tracker::run(const Sequence& sequence) {
  begin_sequence(sequence.name);
  SequenceResult res;
  res.name = sequence.name;
  res.frames.resize(sequence.frames.size());
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) res.frames[i] = step(sequence.frames[i]);
  if (config_.output_score == OutputScore::TrackMean) write_track_mean_scores(res);
  return res;
}

}  // namespace nova
