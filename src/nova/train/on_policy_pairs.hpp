#pragma once
// On-policy training pairs (ours, on top of the paper's mined pairs): run the tracker the LM will
// refine (the kinematic scorer) over the training sequences and record every (track, candidate)
// pair it would show the LM — the gated pairs its own p accepts — with the track's history exactly
// as the tracker holds it, labelled by ground-truth identity: same = the candidate and the track's
// last detection are tied to the same GT object. So the model learns the decisions it is asked
// at inference (a true continuation with a noisy box, a neighbour inside the gate), not only
// jittered positives against other objects a few metres away.
#include <vector>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/train/pair_sample.hpp"

namespace nova::train {

struct OnPolicyStats {
  long pairs = 0, same = 0;  // recorded pairs, of which true continuations
};

// `sequences` must be tied to ground truth (Detection::gt_id, track/gt_matching.hpp). Tracks each
// with `setup` (its scorer and tracker settings) and returns the pairs; the tracker's decisions are
// its own, untouched by the recording.
// `gated`: every cell inside the tracker's gate that the scorer evaluated, not only those it accepts.
std::vector<PairSample> collect_on_policy_pairs(const std::vector<Sequence>& sequences, ScorerSetup& setup,
                                                OnPolicyStats* stats = nullptr, bool gated = false);

}  // namespace nova::train
