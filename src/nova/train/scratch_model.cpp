#include "nova/train/scratch_model.hpp"

#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/model/bpe_trainer.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/geo_components.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/prompt.hpp"

namespace nova::train {

void write_scratch_model(const std::string& dir, const ScratchArch& arch, const ClassSplit& split, uint64_t seed) {
  // Every label the prompts can show (hybrid on and off) is in the corpus.
  Tokenizer tok = train_byte_level_bpe(model::prompt_corpus(split, arch.corpus_max_frame), arch.vocab_size,
                                       {model::kBoxToken});
  Qwen2Config c;
  c.vocab_size = tok.vocab_size();
  c.hidden_size = arch.hidden_size;
  c.intermediate_size = arch.intermediate_size;
  c.num_hidden_layers = arch.num_layers;
  c.num_attention_heads = arch.num_heads;
  c.num_key_value_heads = arch.num_kv_heads;
  c.head_dim = arch.hidden_size / arch.num_heads;
  c.rope_theta = 10000;
  c.tie_word_embeddings = true;
  c.max_position_embeddings = 1024;
  validate_qwen2_config(c, "train.scratch");
  torch::manual_seed(seed);
  model::Qwen2ForCausalLM lm(c);
  {
    // Hugging Face's Qwen2 initialisation: N(0, 0.02) weights, zero biases, unit RMSNorm gains.
    torch::NoGradGuard ng;
    for (auto& p : lm->named_parameters()) {
      const std::string& n = p.key();
      if (n.size() >= 11 && n.compare(n.size() - 11, 11, "norm.weight") == 0)
        p.value().fill_(1.0);
      else if (n.size() >= 4 && n.compare(n.size() - 4, 4, "bias") == 0)
        p.value().zero_();
      else
        p.value().normal_(0.0, 0.02);
    }
  }
  model::GeoComponents head(c.hidden_size);
  // Build through from_parts so the special ids are checked before anything is written.
  auto m = model::NovaLm::from_parts(lm, head, std::make_shared<Tokenizer>(tok), dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create: " + ec.message());
  model::save_qwen2(m->lm, dir);
  m->tokenizer->save(dir + "/tokenizer.json");
  model::save_geo_components(m->geo, dir + "/" + model::kGeoComponentsFile);
}

}  // namespace nova::train
