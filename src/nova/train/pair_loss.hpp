#pragma once
// The training forward of a batch of pairs (docs/design.md §1.2–1.4): each pair's prompt is tokenized,
// right-padded to the batch's longest, `<box>` embeddings replaced by the Geometry Encoder's
// output, run through the decoder with a causal + padding mask, and scored at its last prompt
// token. Loss = CE over the full vocabulary against " Yes"/" No" + quality_weight · MSE of the
// quality head (on the candidate's box embedding) against the IoU target.
// The same numbers as the inference scorer's one-prompt path (a test checks p_yes).
#include <vector>

#include <torch/torch.h>

#include "nova/data/class_split.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/prompt.hpp"
#include "nova/train/pair_sample.hpp"

namespace nova::train {

struct PairLoss {
  torch::Tensor loss;   // scalar: ce + w · mse
  torch::Tensor ce;     // scalar, mean over the batch
  torch::Tensor mse;    // scalar, mean over the batch
  torch::Tensor p_yes;  // [B] softmax over (No, Yes) logits, detached
};

// Tokenized prompts of a batch (kept separate so callers can reuse tokenization).
struct PromptBatch {
  torch::Tensor ids;        // [B, T] int64, right-padded
  torch::Tensor lengths;    // [B] int64
  torch::Tensor slot_index; // [S] int64, flat indices b·T + t of the `<box>` tokens
  torch::Tensor features;   // [S, 9] f32, in slot order
  torch::Tensor candidate_slot;  // [B] int64, row in `features` of each pair's candidate box
  torch::Tensor target_ids; // [B] int64, ` Yes` or ` No`
  torch::Tensor iou_target; // [B] f32
};

PromptBatch make_prompt_batch(const model::NovaLm& m, const std::vector<PairSample>& batch,
                              const ClassSplit& split, const model::PromptOptions& opt);

PairLoss pair_loss(model::NovaLm& m, const PromptBatch& b, double quality_weight, bool bf16);

}  // namespace nova::train
