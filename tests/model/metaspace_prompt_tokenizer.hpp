#pragma once
// A small SentencePiece-style tokenizer (the Llama-2 / Phi-3 kind) for NOVA prompts, built in the
// tests so they need no downloaded file: printable ASCII and "▁" are characters, anything else
// (the prompt's "\n" included, as in Llama-2's vocabulary) falls back to <0xNN> byte tokens, the
// merges are trained greedily on prompts of both geometry modes, and `<box>` is an added special
// token. `style` picks how spaces become "▁": Llama-2's and Phi-3's Prepend + Replace normaliser
// (no pre-tokenizer), or a Metaspace pre-tokenizer (prepend_scheme "first" or "always", split).
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nova/data/class_split.hpp"
#include "nova/model/prompt.hpp"
#include "nova/model/tokenizer.hpp"

namespace nova::testing {

enum class MetaspaceStyle { PrependNormalizer, MetaspaceFirst, MetaspaceAlways };

// Prompt texts (with their answers) for training the merges: the box-token corpus plus the same
// kind of prompts in text-geometry mode, so "Box:[", digits and "(none)" get merged too.
inline std::vector<std::string> metaspace_training_texts(const ClassSplit& split) {
  std::vector<std::string> texts = model::prompt_corpus(split, 40);
  model::PromptOptions text_mode;
  text_mode.geometry = model::GeometryMode::Text;
  for (int f = 0; f < 30; ++f) {
    std::vector<Detection> hist;
    for (int k = 0; k < f % 4; ++k) {
      Detection d;
      d.frame = f - 3 + k;
      d.label = "car";
      d.box = {1.5 * k - 2.25, 0.5 * f, -0.75, 4.0, 1.8, 1.5, 0.1 * k};
      d.score = 0.9;
      hist.push_back(d);
    }
    Detection c;
    c.frame = f;
    c.label = f % 2 ? "pedestrian" : "cyclist";
    c.box = {-3.5 + f, 2.0, 0.25, 0.8, 0.6, 1.7, -0.5};
    c.score = 0.5;
    texts.push_back(model::serialize_prompt(hist, c, split, text_mode) + (f % 2 ? model::kYesToken : model::kNoToken));
  }
  return texts;
}

inline std::shared_ptr<Tokenizer> metaspace_prompt_tokenizer(const ClassSplit& split, MetaspaceStyle style,
                                                             int n_merges = 400) {
  using Json = nlohmann::json;
  const std::string ms = kMetaspace;
  // Training words: texts between `<box>` and line breaks, spaces as "▁", cut before each "▁" —
  // so no merge ever joins across a line break or ends before a "▁", as in SentencePiece.
  std::map<std::vector<std::string>, int> words;
  for (const std::string& text : metaspace_training_texts(split)) {
    std::string s;
    for (char ch : text) s += ch == ' ' ? ms : std::string(1, ch);
    size_t i = 0;
    std::vector<std::string> word;
    auto flush = [&] {
      if (!word.empty()) ++words[word];
      word.clear();
    };
    while (i < s.size()) {
      if (s.compare(i, 5, model::kBoxToken) == 0 || s[i] == '\n') {
        flush();
        i += s[i] == '\n' ? 1 : 5;
      } else if (s.compare(i, ms.size(), ms) == 0) {
        flush();
        word.push_back(ms);
        i += ms.size();
      } else {
        word.push_back(std::string(1, s[i++]));
      }
    }
    flush();
  }
  Json vocab = Json::object();
  int next_id = 0;
  vocab["<unk>"] = next_id++;
  for (int b = 0; b < 256; ++b) vocab[byte_fallback_token(uint8_t(b))] = next_id++;
  vocab[ms] = next_id++;
  for (int c = 0x21; c < 0x7f; ++c) vocab[std::string(1, char(c))] = next_id++;
  Json merges = Json::array();
  for (int m = 0; m < n_merges; ++m) {
    std::map<std::pair<std::string, std::string>, int> pairs;
    for (const auto& [w, n] : words)
      for (size_t k = 0; k + 1 < w.size(); ++k) pairs[{w[k], w[k + 1]}] += n;
    const std::pair<std::string, std::string>* best = nullptr;
    int best_n = 0;
    for (const auto& [p, n] : pairs)  // the most frequent pair, the first in order among equals
      if (n > best_n) best = &p, best_n = n;
    if (!best) break;
    const auto [a, b] = *best;
    merges.push_back(Json::array({a, b}));
    if (!vocab.contains(a + b)) vocab[a + b] = next_id++;
    std::map<std::vector<std::string>, int> merged;
    for (const auto& [w, n] : words) {
      std::vector<std::string> out;
      for (size_t k = 0; k < w.size(); ++k) {
        if (k + 1 < w.size() && w[k] == a && w[k + 1] == b) out.push_back(a + b), ++k;
        else out.push_back(w[k]);
      }
      merged[out] += n;
    }
    words.swap(merged);
  }
  Json j = {{"version", "1.0"},
            {"added_tokens", Json::array({Json{{"id", 0}, {"content", "<unk>"}, {"single_word", false}, {"lstrip", false},
                                               {"rstrip", false}, {"normalized", false}, {"special", true}}})},
            {"model", {{"type", "BPE"}, {"unk_token", "<unk>"}, {"fuse_unk", true}, {"byte_fallback", true},
                       {"vocab", vocab}, {"merges", merges}}}};
  if (style == MetaspaceStyle::PrependNormalizer) {
    j["normalizer"] = {{"type", "Sequence"},
                       {"normalizers", Json::array({Json{{"type", "Prepend"}, {"prepend", ms}},
                                                    Json{{"type", "Replace"}, {"pattern", {{"String", " "}}}, {"content", ms}}})}};
    j["pre_tokenizer"] = nullptr;
    j["decoder"] = {{"type", "Sequence"},
                    {"decoders", Json::array({Json{{"type", "Replace"}, {"pattern", {{"String", ms}}}, {"content", " "}},
                                              Json{{"type", "ByteFallback"}}, Json{{"type", "Fuse"}},
                                              Json{{"type", "Strip"}, {"content", " "}, {"start", 1}, {"stop", 0}}})}};
  } else {
    const std::string scheme = style == MetaspaceStyle::MetaspaceFirst ? "first" : "always";
    j["normalizer"] = nullptr;
    j["pre_tokenizer"] = {{"type", "Metaspace"}, {"replacement", ms}, {"prepend_scheme", scheme}, {"split", true}};
    j["decoder"] = {{"type", "Sequence"},
                    {"decoders", Json::array({Json{{"type", "ByteFallback"}}, Json{{"type", "Fuse"}},
                                              Json{{"type", "Metaspace"}, {"replacement", ms}, {"prepend_scheme", scheme}}})}};
  }
  auto tok = std::make_shared<Tokenizer>(Tokenizer::from_json_text(j.dump(), "metaspace_prompt_tokenizer"));
  tok->add_special_token(model::kBoxToken);
  return tok;
}

}  // namespace nova::testing
