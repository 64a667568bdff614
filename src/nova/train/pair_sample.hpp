#pragma once
// PairSample — one (track history, candidate) training pair: what the prompt serializer turns
// into "… Question: Is this the same object?\nAnswer:" plus its target (" Yes"/" No" and the
// quality head's IoU target).
#include <cstddef>
#include <string>
#include <vector>

#include "nova/data/detection.hpp"

namespace nova::train {

enum class SampleKind { Positive, HardNegative, LocalNegative, RandomNegative, OnPolicy };
const char* to_string(SampleKind k);

struct PairSample {
  std::vector<Detection> history;  // the track's last ≤ L observations, oldest first (gt_id = track)
  Detection candidate;             // the box asked about (gt_id: its identity, −1 clutter)
  bool same = false;               // target answer: " Yes" when true
  double iou_target = 0;           // 3D IoU of the candidate with the track's GT box at its frame; 0 when not the same
  SampleKind kind = SampleKind::Positive;
  std::size_t sequence = 0;        // index into the miner's sequences
  int track_id = -1;               // the track's ground-truth identity
  int frame = 0;                   // the candidate's frame
};

}  // namespace nova::train
