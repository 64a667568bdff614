#include "nova/model/nova_lm.hpp"

#include <algorithm>
#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/model/checkpoint.hpp"
#include "nova/model/lora_adapter.hpp"
#include "nova/model/prompt.hpp"

namespace nova::model {
namespace fs = std::filesystem;

int decision_token_id(const Tokenizer& tok, std::string_view answer, const std::string& where) {
  // The prompt ends with this cue and the model's next token is the answer.
  const std::string cue = "Answer:";
  const std::vector<int> before = tok.encode(cue), with = tok.encode(cue + std::string(answer));
  const bool one_more = with.size() == before.size() + 1 && std::equal(before.begin(), before.end(), with.begin());
  if (!one_more)
    throw Error(where + ": tokenizer: \"" + std::string(answer) + "\" after \"" + cue + "\" must be one token, got " +
                std::to_string(with.size() >= before.size() ? with.size() - before.size() : with.size()));
  return with.back();
}

std::shared_ptr<NovaLm> NovaLm::from_parts(Qwen2ForCausalLM lm, GeoComponents geo, std::shared_ptr<Tokenizer> tok,
                                           const std::string& where) {
  auto m = std::make_shared<NovaLm>();
  m->lm = lm;
  m->geo = geo;
  m->tokenizer = tok;
  // A stock Qwen2.5 tokenizer lacks `<box>`; the method adds it as one special token (id 151665).
  if (!tok->token_id(kBoxToken)) tok->add_special_token(kBoxToken);
  m->box_id = *tok->token_id(kBoxToken);
  m->yes_id = decision_token_id(*tok, kYesToken, where);
  m->no_id = decision_token_id(*tok, kNoToken, where);
  const int V = lm->config.vocab_size;
  for (int id : {m->box_id, m->yes_id, m->no_id})
    if (id < 0 || id >= V)
      throw Error(where + ": tokenizer id " + std::to_string(id) + " is outside the model's vocabulary (" +
                  std::to_string(V) + ")");
  if (geo->d_model != lm->config.hidden_size)
    throw Error(where + ": geometry encoder width " + std::to_string(geo->d_model) + " != hidden_size " +
                std::to_string(lm->config.hidden_size));
  lm->eval();
  geo->eval();
  return m;
}

Qwen2ForCausalLM NovaLm::bf16_decoder() const {
  std::lock_guard<std::mutex> lock(bf16_mutex_);
  if (!bf16_) bf16_ = cast_decoder(lm, torch::kBFloat16);
  return bf16_;
}

std::shared_ptr<NovaLm> NovaLm::load(const std::string& model_dir, const std::string& adapter_dir,
                                     bool allow_missing_geo) {
  if (!fs::is_directory(model_dir)) throw Error(model_dir + ": not a model directory");
  // An ensemble (assoc/lm/model_ensemble.hpp) is read by the LM scorer only; elsewhere one member is meant.
  if (fs::exists(fs::path(model_dir) / "ensemble.json") && !fs::exists(fs::path(model_dir) / "config.json"))
    throw Error(model_dir + ": an ensemble of models (ensemble.json); here give one member's directory inside it");
  auto lm = load_qwen2(model_dir);
  if (!adapter_dir.empty()) {
    load_lora_adapter(lm, adapter_dir);
    merge_lora(lm);
  }
  GeoComponents geo_parts(lm->config.hidden_size);
  // A trained adapter carries its own encoder/head next to it; otherwise the model directory's.
  std::string geo = (fs::path(model_dir) / kGeoComponentsFile).string();
  if (!adapter_dir.empty() && fs::exists(fs::path(adapter_dir) / kGeoComponentsFile))
    geo = (fs::path(adapter_dir) / kGeoComponentsFile).string();
  if (fs::exists(geo)) load_geo_components(geo_parts, geo);
  else if (!allow_missing_geo) throw Error(geo + ": missing (the Geometry Encoder weights)");
  auto tok = std::make_shared<Tokenizer>(Tokenizer::from_file((fs::path(model_dir) / "tokenizer.json").string()));
  auto m = from_parts(lm, geo_parts, tok, model_dir);
  m->source = model_dir + (adapter_dir.empty() ? "" : " + adapter " + adapter_dir);
  return m;
}

}  // namespace nova::model
