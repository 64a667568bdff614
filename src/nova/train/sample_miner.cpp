#include "nova/train/sample_miner.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/track/gt_matching.hpp"

namespace nova::train {

const char* to_string(SampleKind k) {
  switch (k) {
    case SampleKind::Positive: return "positive";
    case SampleKind::HardNegative: return "hard";
    case SampleKind::LocalNegative: return "local";
    case SampleKind::RandomNegative: return "random";
    case SampleKind::OnPolicy: return "on_policy";
  }
  return "?";
}

namespace {
// Sub-stream tags of SampleRng keys.
constexpr uint64_t kShuffleStream = 1, kSampleStream = 2;
}  // namespace

SampleMiner::SampleMiner(std::vector<Sequence> sequences, const ClassSplit& split, const MiningConfig& config)
    : sequences_(std::move(sequences)), split_(split), config_(config) {
  if (config_.history_length < 1) throw Error("train.history_length: must be >= 1");
  if (config_.hard_k < 1) throw Error("train.hard_k: must be >= 1");
  const std::array<double, 4> ratios{config_.ratio_positive, config_.ratio_hard, config_.ratio_local,
                                     config_.ratio_random};
  double sum = 0;
  for (double r : ratios) {
    if (!(r >= 0)) throw Error("train: sample ratios must be >= 0");
    sum += r;
  }
  if (!(sum > 0)) throw Error("train: sample ratios sum to 0");
  if (config_.ratio_positive <= 0 || sum - config_.ratio_positive <= 0)
    throw Error("train: need a positive ratio > 0 and at least one negative ratio > 0");

  pools_.resize(sequences_.size());
  tracks_.resize(sequences_.size());
  for (size_t s = 0; s < sequences_.size(); ++s) {
    Sequence& seq = sequences_[s];
    if (!seq.has_gt)
      throw Error("sequence " + seq.name + ": no ground truth (training needs labels, e.g. label_02/" + seq.name +
                  ".txt)");
    if (config_.source == BoxSource::Detections)
      tie_sequence_to_gt(seq, config_.match_metric, config_.match_iou, config_.match_distance,
                         config_.match_same_class);
    auto& pool = pools_[s];
    pool.resize(seq.frames.size());
    std::map<int, size_t> track_index;  // GT id → index in tracks_[s]
    for (size_t t = 0; t < seq.frames.size(); ++t) {
      static const std::vector<GtObject> kNone;
      const auto& gt = t < seq.gt.size() ? seq.gt[t] : kNone;
      std::map<int, const GtObject*> gt_by_id;
      std::set<int> novel_ids;  // GT objects of a Novel class (config.discard_novel)
      for (const auto& g : gt) {
        if (g.track_id < 0 || g.label.empty() || !split_.is_known(g.label)) continue;
        if (config_.discard_novel && split_.group(g.label) == ClassGroup::Novel) {
          novel_ids.insert(g.track_id);
          continue;
        }
        gt_by_id[g.track_id] = &g;
      }
      if (config_.source == BoxSource::Detections) {
        pool[t] = seq.frames[t].detections;
        if (config_.discard_novel)
          std::erase_if(pool[t], [&](const Detection& d) {
            return novel_ids.count(d.gt_id) != 0 || split_.group(d.label) == ClassGroup::Novel;
          });
      } else {
        for (const auto& [id, g] : gt_by_id) {
          Detection d;
          d.frame = static_cast<int>(t);
          d.box = g->box;
          d.score = config_.gt_score;
          d.label = g->label;
          d.raw_label = g->type;
          d.gt_id = id;
          pool[t].push_back(d);
        }
      }
      for (size_t i = 0; i < pool[t].size(); ++i) {
        Detection& d = pool[t][i];
        d.frame = static_cast<int>(t);
        if (d.gt_id < 0) continue;
        auto g = gt_by_id.find(d.gt_id);
        if (g == gt_by_id.end()) {  // matched to a GT row of a class outside the split
          d.gt_id = -1;
          continue;
        }
        auto [it, fresh] = track_index.try_emplace(d.gt_id, tracks_[s].size());
        if (fresh) tracks_[s].push_back(TrackObs{d.gt_id, {}});
        tracks_[s][it->second].obs.push_back(Observation{static_cast<int>(t), static_cast<int>(i), g->second->box});
      }
    }
    for (uint32_t k = 0; k < tracks_[s].size(); ++k) {
      const auto& obs = tracks_[s][k].obs;
      for (uint32_t o = 1; o < obs.size(); ++o)
        if (obs[o].frame - obs[o - 1].frame <= config_.max_history_gap)
          anchors_.push_back(Anchor{static_cast<uint32_t>(s), k, o});
    }
  }
}

void SampleMiner::set_on_policy(std::vector<PairSample> pairs) {
  if (config_.discard_novel) {
    auto novel = [&](const Detection& d) { return split_.group(d.label) == ClassGroup::Novel; };
    std::erase_if(pairs, [&](const PairSample& p) {
      return novel(p.candidate) || std::any_of(p.history.begin(), p.history.end(), novel);
    });
  }
  on_policy_ = std::move(pairs);
}

std::vector<uint32_t> SampleMiner::epoch_order(int epoch, bool shuffle) const {
  std::vector<uint32_t> order(anchors_.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  if (!shuffle) return order;
  SampleRng rng(stream_key(config_.seed, kShuffleStream, static_cast<uint64_t>(epoch)));
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.uniform_index(i)]);  // Fisher–Yates
  return order;
}

Box3D SampleMiner::jitter(const Box3D& b, SampleRng& rng) const {
  Box3D j = b;
  j.x += config_.jitter_centre * rng.normal();
  j.y += config_.jitter_centre * rng.normal();
  j.z += config_.jitter_centre * rng.normal();
  constexpr double kMinSize = 0.05;  // [m] a jittered size never collapses
  j.l = std::max(kMinSize, j.l + config_.jitter_size * rng.normal());
  j.w = std::max(kMinSize, j.w + config_.jitter_size * rng.normal());
  j.h = std::max(kMinSize, j.h + config_.jitter_size * rng.normal());
  j.yaw += config_.jitter_yaw * rng.normal();
  return j;
}

PairSample SampleMiner::sample(const std::vector<uint32_t>& order, int epoch, std::size_t position) const {
  NOVA_ASSERT(position < order.size());
  const Anchor& a = anchors_[order[position]];
  SampleRng rng(stream_key(config_.seed, kSampleStream, static_cast<uint64_t>(epoch), position));
  const TrackObs& track = tracks_[a.seq][a.track];
  const Observation& cand_obs = track.obs[a.obs];
  const auto& pool = pools_[a.seq][cand_obs.frame];

  PairSample s;
  s.sequence = a.seq;
  s.track_id = track.track_id;
  s.frame = cand_obs.frame;
  // History: the last ≤ L observations before the candidate, stopping at a gap longer than the
  // tracker would survive.
  const int L = config_.history_length;
  int first = static_cast<int>(a.obs) - 1;
  while (first > 0 && static_cast<int>(a.obs) - first < L &&
         track.obs[first].frame - track.obs[first - 1].frame <= config_.max_history_gap)
    --first;
  for (int o = first; o < static_cast<int>(a.obs); ++o) {
    Detection d = pools_[a.seq][track.obs[o].frame][track.obs[o].pool_index];
    // GT boxes are perfect; the history a tracker holds is noisy, so GT-only training jitters it too.
    if (config_.source == BoxSource::GroundTruth) d.box = jitter(d.box, rng);
    s.history.push_back(d);
  }
  const Box3D& track_box = s.history.back().box;

  // Other identities at the candidate frame (clutter included), nearest to the track first.
  std::vector<std::pair<double, int>> others;
  for (size_t i = 0; i < pool.size(); ++i)
    if (pool[i].gt_id != track.track_id)
      others.emplace_back(centre_distance_3d(pool[i].box, track_box), static_cast<int>(i));
  std::sort(others.begin(), others.end());
  size_t n_local = 0;
  while (n_local < others.size() && others[n_local].first <= config_.local_radius) ++n_local;

  // Kind by ratio among the kinds this anchor can produce.
  std::array<double, 5> w{config_.ratio_positive, others.empty() ? 0.0 : config_.ratio_hard,
                          n_local == 0 ? 0.0 : config_.ratio_local, others.empty() ? 0.0 : config_.ratio_random,
                          on_policy_.empty() ? 0.0 : config_.ratio_on_policy};
  const double total = w[0] + w[1] + w[2] + w[3] + w[4];
  double u = rng.uniform() * total;
  int kind = 0;
  while (kind < 4 && (u >= w[kind] || w[kind] == 0)) {
    u -= w[kind];
    ++kind;
  }
  while (w[kind] == 0) --kind;  // rounding at the top end
  s.kind = static_cast<SampleKind>(kind);

  switch (s.kind) {
    case SampleKind::Positive: {
      s.candidate = pool[cand_obs.pool_index];
      s.candidate.box = jitter(s.candidate.box, rng);
      s.same = true;
      s.iou_target = iou_3d(s.candidate.box, cand_obs.gt_box);
      break;
    }
    case SampleKind::HardNegative: {
      const size_t k = std::min<size_t>(static_cast<size_t>(config_.hard_k), others.size());
      s.candidate = pool[others[rng.uniform_index(k)].second];
      break;
    }
    case SampleKind::LocalNegative:
      s.candidate = pool[others[rng.uniform_index(n_local)].second];
      break;
    case SampleKind::RandomNegative:
      s.candidate = pool[others[rng.uniform_index(others.size())].second];
      break;
    case SampleKind::OnPolicy:
      return on_policy_[rng.uniform_index(on_policy_.size())];  // as the tracker asked it, no jitter
  }
  if (!s.same) {
    s.iou_target = 0;
    // GT-source negatives are jittered like everything else from GT, so "jittered" is no cue.
    if (config_.source == BoxSource::GroundTruth) s.candidate.box = jitter(s.candidate.box, rng);
  }
  return s;
}

SampleMiner::Stream::Stream(const SampleMiner& m, int epoch, bool shuffle, std::size_t begin, std::size_t end)
    : miner_(&m), epoch_(epoch), order_(m.epoch_order(epoch, shuffle)), position_(begin),
      end_(std::min(end, order_.size())) {}

bool SampleMiner::Stream::next(PairSample& out) {
  if (position_ >= end_) return false;
  out = miner_->sample(order_, epoch_, position_);
  ++position_;
  return true;
}

SampleMiner::Stream SampleMiner::stream(int epoch, bool shuffle, std::size_t begin, std::size_t end) const {
  return Stream(*this, epoch, shuffle, begin, end);
}

}  // namespace nova::train
