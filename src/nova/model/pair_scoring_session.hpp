#pragma once
// PairScoringSession — the mutable half of an LmPairEngine (lm_pair_engine.hpp): everything its
// calls change, kept apart from the shared, read-only NovaLm (as llama.cpp keeps a context apart
// from its model). It holds
//   * the fixed prompt header's KV cache, encoded once per dtype and reused by every forward;
//   * the candidate-section token cache (one entry per (label, frame));
//   * the fast path's buffers (ids, positions, masks, `<box>` slots), sized to the largest call;
//   * the work counters.
// Nothing in it depends on which sequence is scored, so p_yes does not depend on the order
// sequences come in. One session per engine; a session is not shared between threads.
// Internal to model/ (it includes torch); users see LmPairEngine.
#include <torch/torch.h>

#include <array>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/model/batch_plan.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/lm_pair_engine.hpp"

namespace nova::model {

class PairScoringSession {
 public:
  // `model`, `split` and `options` are the owning engine's and outlive the session; `options`
  // may change between calls (set_bf16), the session follows.
  PairScoringSession(const NovaLm& model, const ClassSplit& split, const ScorerOptions& options);

  // The decoder of the current mode: fp32 (the reference) or the model's bf16 copy.
  Qwen2ForCausalLM decoder() const;

  // ---- The fast path's steps, in call order (LmPairEngine::score_batch). ----
  BatchPlan plan;  // the current call's grouping, rows and forwards (batch_plan.hpp)
  // Tokenizes each history that has pairs once and each pair's candidate section; fills the
  // section lengths plan_rows needs (history_tokens / pair_tokens).
  void tokenize_sections(std::span<const std::span<const Detection>> histories, std::span<const Detection> candidates,
                         std::span<const PairRef> pairs);
  const std::vector<int>& history_tokens() const { return hist_tokens_; }
  const std::vector<int>& pair_tokens() const { return pair_tokens_; }
  // Encodes the header into its KV cache if the dtype changed since (or never done).
  void ensure_header();
  // Fills ids / positions / block-layout masks / `<box>` slots of one planned forward.
  void fill_forward(const PlannedForward& f, std::span<const std::span<const Detection>> histories,
                    std::span<const Detection> candidates, std::span<const PairRef> pairs);
  // Runs it on the cached header KV; writes p_yes of its pairs into p (indexed by pair).
  void run_forward(const PlannedForward& f, std::vector<float>& p);

  // ---- The reference path (LmPairEngine::score_one). ----
  // p_yes of one whole prompt (header included), read from the full vocabulary's logits.
  float run_single_prompt(const std::vector<int>& tokens, std::span<const std::array<float, kBoxFeatures>> boxes);

  ScorerCounters counters;

 private:
  struct CandidateIds {  // tokenized candidate section for one (label, frame), box-token mode
    std::string label;
    int frame = 0;
    std::vector<int> ids;
  };

  const std::vector<int>& candidate_ids(const Detection& c);
  // Records the `<box>` positions of `toks` (row offset `base`) and their features, in order.
  void add_slots(const std::vector<int>& toks, int64_t base, const std::array<float, kBoxFeatures>* f, size_t nf,
                 size_t& used);
  // Token embeddings [B, R, d] with the Geometry Encoder's outputs in the `<box>` slots.
  torch::Tensor embed_with_boxes(const torch::Tensor& ids_t, int64_t B, int64_t R);
  double attention_flops(double queries, double keys) const;
  float checked(float p_yes) const;  // p_yes, or a FatalError if NaN

  const NovaLm& m_;
  const ClassSplit& split_;
  const ScorerOptions& opt_;
  std::vector<int> header_ids_;
  torch::Tensor no_yes_;                // [2] int64: {id(" No"), id(" Yes")}
  double linear_flops_ = 0, geo_flops_ = 0;  // per token / per box
  KVCache header_kv_;                   // [1, kvH, n_header, hd] per layer
  int header_kv_mode_ = -1;             // 0 fp32, 1 bf16, -1 not computed

  std::vector<std::vector<int>> hist_ids_;
  std::vector<std::vector<std::array<float, kBoxFeatures>>> hist_feats_;
  std::deque<CandidateIds> cand_cache_;  // deque: references stay valid while it grows
  std::vector<const std::vector<int>*> cand_ids_;
  std::vector<std::vector<int>> cand_text_ids_;  // text-geometry mode: per pair
  std::vector<int> hist_tokens_, pair_tokens_;
  std::vector<int64_t> ids_, pos_, slot_idx_, last_idx_;
  std::vector<float> hist_bias_, ctx_bias_, slot_bias_;  // the forward's BlockLayout masks
  std::vector<float> feats_;
  std::vector<int> out_pair_;
};

}  // namespace nova::model
