#pragma once
// NovaLm — a loaded NOVA association model: the Qwen2 decoder, the Geometry Encoder + quality head
// (geo_components.hpp), the tokenizer and the ids the prompt needs. Inference shares one NovaLm
// read-only (`std::shared_ptr<const NovaLm>`): whatever a scorer changes per call lives in its
// PairScoringSession (pair_scoring_session.hpp), never here; training is the one writer. A model directory holds config.json,
// model.safetensors (or shards), tokenizer.json and geo_components.safetensors; an optional
// PEFT adapter directory adds LoRA weights (merged into the base for inference speed).
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "nova/model/geo_components.hpp"
#include "nova/model/qwen2_model.hpp"
#include "nova/model/tokenizer.hpp"

namespace nova::model {

// The id of the decision token `answer` (" Yes" / " No") where the model answers: right after the
// prompt's final "Answer:". A byte-level tokenizer gives " Yes" alone the same id; a
// SentencePiece-style one writes " Yes" alone as "▁" "▁Yes" but "Answer: Yes" as … "▁Yes".
// Throws "where: tokenizer: ..." when the answer takes more than one token there.
int decision_token_id(const Tokenizer& tok, std::string_view answer, const std::string& where);

struct NovaLm {
  Qwen2ForCausalLM lm{nullptr};
  GeoComponents geo{nullptr};  // the Geometry Encoder and the quality head
  std::shared_ptr<Tokenizer> tokenizer;
  int box_id = -1, yes_id = -1, no_id = -1;  // `<box>`, ` Yes`, ` No`
  std::string source;                         // the model directory it was loaded from (for errors)

  // Loads DIR (+ adapter DIR, merged into the weights). Without
  // geo_components.safetensors the encoder and head are freshly initialised with `seed` only when
  // allow_missing_geo is set; otherwise that is an error.
  static std::shared_ptr<NovaLm> load(const std::string& model_dir, const std::string& adapter_dir = "",
                                      bool allow_missing_geo = false);
  // Builds from parts (tests, `nova model init`): resolves the special ids and checks them.
  static std::shared_ptr<NovaLm> from_parts(Qwen2ForCausalLM lm, GeoComponents geo, std::shared_ptr<Tokenizer> tok,
                                            const std::string& where);

  // The decoder with every weight cast to bf16 once, made on the first call and then kept (half
  // the fp32 decoder's memory again). bf16 scoring runs on it directly, as Hugging Face's
  // torch_dtype=bfloat16 does — no autocast, which re-casts each fp32 weight on every call.
  // `lm` must not change afterwards (scoring only; training uses autocast). Thread-safe.
  Qwen2ForCausalLM bf16_decoder() const;

 private:
  // A cache of `lm`, not new state: made once, then the same for every caller.
  mutable std::mutex bf16_mutex_;
  mutable Qwen2ForCausalLM bf16_{nullptr};
};

}  // namespace nova::model
