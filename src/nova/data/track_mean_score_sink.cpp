#include "nova/data/track_mean_score_sink.hpp"

#include <algorithm>
#include <cmath>

#include "nova/core/error.hpp"
#include "nova/data/track_mean_rounding.hpp"

namespace nova {
namespace {

constexpr std::uint64_t kReclaimBytes = 4 << 20;  // an emptied spool larger than this is truncated

void put_object(ScratchFile& f, const TrackedObject& o) {
  const Detection& d = o.det;
  f.put(static_cast<std::int32_t>(o.track_id));
  f.put(static_cast<std::int32_t>(d.frame));
  f.put(d.box);
  f.put(d.score);
  f.put_string(d.label);
  f.put_string(d.raw_label);
  f.put(static_cast<std::uint8_t>(d.box2d.has_value()));
  if (d.box2d) f.put(*d.box2d);
  f.put(d.alpha);
  f.put(static_cast<std::int32_t>(d.gt_id));
}

void get_object(ScratchFile& f, TrackedObject& o) {
  Detection& d = o.det;
  o.track_id = f.get<std::int32_t>();
  d.frame = f.get<std::int32_t>();
  d.box = f.get<Box3D>();
  d.score = f.get<double>();
  d.label = f.get_string();
  d.raw_label = f.get_string();
  d.box2d.reset();
  if (f.get<std::uint8_t>()) d.box2d = f.get<Box2D>();
  d.alpha = f.get<double>();
  d.gt_id = f.get<std::int32_t>();
}

}  // namespace

TrackMeanScoreSink::TrackMeanScoreSink(ResultSink& inner, double step) : inner_(inner), step_(step) {
  if (!(step > 0) || !std::isfinite(step)) throw Error("track-mean scores: step must be > 0");
}

void TrackMeanScoreSink::begin_sequence(const std::string& name) {
  if (!spool_) spool_ = std::make_unique<ScratchFile>(inner_.scratch_dir());
  spool_->rewrite();
  frames_in_ = frames_out_ = 0;
  head_read_ = false;
  tracks_.clear();
  live_.clear();
  inner_.begin_sequence(name);
}

void TrackMeanScoreSink::add_frame(const std::vector<TrackedObject>& objects) {
  spool_->put(static_cast<std::uint64_t>(objects.size()));
  for (const TrackedObject& o : objects) {
    put_object(*spool_, o);
    const Key key{o.det.label, o.track_id};
    auto [it, fresh] = tracks_.try_emplace(key);
    TrackScores& t = it->second;
    if (t.ended) throw Error("track-mean scores: track " + std::to_string(o.track_id) + " reported after it ended");
    if (fresh) live_[o.track_id].push_back(key);
    t.total += o.det.score;  // in frame order, as write_track_mean_scores sums
    ++t.count;
    t.last_frame = frames_in_;
  }
  ++frames_in_;
}

void TrackMeanScoreSink::end_tracks_except(const std::vector<int>& alive_ids) {
  std::vector<int> alive = alive_ids;
  std::sort(alive.begin(), alive.end());
  for (auto it = live_.begin(); it != live_.end();) {
    if (std::binary_search(alive.begin(), alive.end(), it->first)) {
      ++it;
      continue;
    }
    for (const Key& key : it->second) {
      TrackScores& t = tracks_.at(key);
      t.ended = true;
      t.mean = rounded_track_mean(t.total, t.count, step_);
    }
    it = live_.erase(it);
  }
  write_ready_frames();
}

void TrackMeanScoreSink::write_ready_frames() {
  while (frames_out_ < frames_in_) {
    if (!head_read_) {
      head_.resize(spool_->get<std::uint64_t>());
      for (TrackedObject& o : head_) get_object(*spool_, o);
      head_read_ = true;
    }
    for (const TrackedObject& o : head_)
      if (!tracks_.at({o.det.label, o.track_id}).ended) return;  // waits for a track still alive
    for (TrackedObject& o : head_) o.det.score = tracks_.at({o.det.label, o.track_id}).mean;
    for (const TrackedObject& o : head_) {  // a track whose last box this was is done with
      const auto it = tracks_.find({o.det.label, o.track_id});
      if (it != tracks_.end() && it->second.last_frame == frames_out_) tracks_.erase(it);
    }
    inner_.add_frame(head_);
    head_read_ = false;
    ++frames_out_;
  }
  if (spool_->size() > kReclaimBytes) spool_->rewrite();  // every spooled frame passed on
}

void TrackMeanScoreSink::end_sequence() {
  end_tracks_except({});
  inner_.end_sequence();
}

}  // namespace nova
