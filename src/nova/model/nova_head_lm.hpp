#pragma once
// A loaded NOVA association model: the Qwen2 decoder, the Geometry Encoder + quality head, the
// tokenizer and the ids the prompt needs. A model directory holds config.json,
// model.safetensors (or shards), tokenizer.json and geo_components.safetensors; an optional
// PEFT adapter directory adds LoRA weights (merged into the base for inference speed).
#include <memory>
#include <string>

#include "nova/model/nova_head.hpp"
#include "nova/model/qwen2_model.hpp"
#include "nova/model/tokenizer.hpp"

namespace nova::model {

struct NovaLm {
  Qwen2ForCausalLM lm{nullptr};
  NovaHead head{nullptr};
  std::shared_ptr<Tokenizer> tokenizer;
  int box_id = -1, yes_id = -1, no_id = -1;  // `<box>`, ` Yes`, ` No`

  // Loads DIR (+ adapter DIR, merged into the weights). Without
  // geo_components.safetensors the head is freshly initialised with `seed` only when
  // allow_missing_geo is set; otherwise that is an error.
  static std::shared_ptr<NovaLm> load(const std::string& model_dir, const std::string& adapter_dir = "",
                                      bool allow_missing_geo = false);
  // Builds from parts (tests, `nova model init`): resolves the special ids and checks them.
  static std::shared_ptr<NovaLm> from_parts(Qwen2ForCausalLM lm, NovaHead head, std::shared_ptr<Tokenizer> tok,
                                            const std::string& where);
};

}  // namespace nova::model
