#pragma once
// SampleMiner — the paper's training pairs (docs/design.md §1.4), streamed.
// An *anchor* is (sequence, track, frame t) where the track has a box at t and at least one
// earlier observation no more than max_history_gap frames back. Each epoch visits every anchor
// once in a seeded shuffled order; the anchor at position p of epoch e yields one sample whose
// kind (positive / hard / local / random negative) and jitter are drawn from SampleRng keyed by
// (seed, e, p) alone, so samples are generated on demand (nothing is materialised beyond the
// anchor index) and any position can be regenerated — resume and data-parallel sharding need that.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/train/mining_config.hpp"
#include "nova/train/pair_sample.hpp"
#include "nova/train/sample_rng.hpp"

namespace nova::train {

class SampleMiner {
 public:
  // Copies what it needs. BoxSource::Detections ties detections to ground truth first
  // (gt_matching); every sequence must have ground truth (nova::Error otherwise).
  SampleMiner(std::vector<Sequence> sequences, const ClassSplit& split, const MiningConfig& config);

  std::size_t num_anchors() const { return anchors_.size(); }
  // Pairs recorded from the tracker (train/on_policy_pairs.hpp), drawn at config.ratio_on_policy.
  // With config.discard_novel, pairs showing a Novel label are dropped.
  void set_on_policy(std::vector<PairSample> pairs);
  std::size_t num_on_policy() const { return on_policy_.size(); }
  const MiningConfig& config() const { return config_; }
  const std::vector<Sequence>& sequences() const { return sequences_; }

  // The order of anchors in an epoch (a permutation of 0..num_anchors−1); identity when
  // `shuffle` is false (validation).
  std::vector<uint32_t> epoch_order(int epoch, bool shuffle = true) const;
  // The sample at `position` of an epoch whose order is `order`.
  PairSample sample(const std::vector<uint32_t>& order, int epoch, std::size_t position) const;

  // Samples in [begin, end) of an epoch, one at a time.
  class Stream {
   public:
    bool next(PairSample& out);
    std::size_t position() const { return position_; }
   private:
    friend class SampleMiner;
    Stream(const SampleMiner& m, int epoch, bool shuffle, std::size_t begin, std::size_t end);
    const SampleMiner* miner_;
    int epoch_;
    std::vector<uint32_t> order_;
    std::size_t position_, end_;
  };
  Stream stream(int epoch, bool shuffle = true, std::size_t begin = 0, std::size_t end = SIZE_MAX) const;

 private:
  struct Observation {
    int frame;
    int pool_index;  // into pools_[seq][frame]
    Box3D gt_box;    // the track's ground-truth box at this frame
  };
  struct TrackObs {
    int track_id;
    std::vector<Observation> obs;  // by frame
  };
  struct Anchor {
    uint32_t seq, track, obs;  // obs >= 1: the candidate observation
  };
  std::vector<Sequence> sequences_;
  ClassSplit split_;
  MiningConfig config_;
  std::vector<std::vector<std::vector<Detection>>> pools_;  // [seq][frame] → candidates at that frame
  std::vector<std::vector<TrackObs>> tracks_;               // [seq] → tracks with observations
  std::vector<Anchor> anchors_;
  std::vector<PairSample> on_policy_;

  Box3D jitter(const Box3D& b, SampleRng& rng) const;
};

}  // namespace nova::train
