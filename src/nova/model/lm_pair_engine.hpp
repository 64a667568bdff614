#pragma once
// LmPairEngine — p_yes for (track history, candidate) pairs with a loaded NovaLm (docs/design.md
// §1.2, §2.1). It shares the model read-only and keeps what its calls change in a
// PairScoringSession (pair_scoring_session.hpp): the cached header KV and the reused buffers.
// Two paths that must agree to float tolerance (a test):
//  * score_one — the reference: one prompt per pair, a plain causal forward, full LM head.
//  * score_batch — the fast path: every pair of a call in as few forwards as the token budget
//    allows. The fixed header is encoded once (its KV cache is kept for the engine's life); each
//    track's history is encoded once per call and shared by all of its candidates: one row holds
//    [history | candidate 1 | candidate 2 | …] with a block attention mask (a candidate sees the
//    header, its track's history and itself, causally) and candidate positions continuing right
//    after the history, exactly where they sit in the one-pair prompt. Only the ` Yes` / ` No`
//    rows of the LM head are evaluated. The batch layout is planned as plain data first
//    (batch_plan.hpp), then each planned forward is filled and run.
// Torch-free header (pimpl) so the tracker glue and the CLI stay light to compile.
#include <memory>
#include <span>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/model/batch_plan.hpp"  // PairRef
#include "nova/model/prompt.hpp"

namespace nova::model {

struct NovaLm;

struct ScorerOptions {
  PromptOptions prompt;
  bool bf16 = false;        // score on the bf16 copy of the decoder (weights cast once); fp32 is the reference
  int threads = 0;          // torch intra-op threads; <= 0: all hardware threads
  int max_tokens_per_forward = 6144;  // rows × padded row length budget of one fast forward
  int max_candidates_per_row = 48;    // a track with more candidates gets several rows
};


// Work done since reset_counters(): for GFLOP/s figures.
struct ScorerCounters {
  long long pairs = 0, forwards = 0, tokens = 0;  // tokens: positions computed (padding included)
  double flops = 0;                               // matmul FLOPs (linear layers, attention, LM head)
};

class LmPairEngine {
 public:
  LmPairEngine(std::shared_ptr<const NovaLm> model, ClassSplit split, ScorerOptions options = {});
  ~LmPairEngine();
  LmPairEngine(const LmPairEngine&) = delete;
  LmPairEngine& operator=(const LmPairEngine&) = delete;

  float score_one(std::span<const Detection> history, const Detection& candidate);
  // p_yes for every pair, in pair order, into `p` (resized).
  void score_batch(std::span<const std::span<const Detection>> histories, std::span<const Detection> candidates,
                   std::span<const PairRef> pairs, std::vector<float>& p);

  const ScorerOptions& options() const;
  void set_bf16(bool on);
  const ScorerCounters& counters() const;
  void reset_counters();
  const NovaLm& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nova::model
