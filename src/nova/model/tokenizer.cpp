#include "nova/model/tokenizer.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <mutex>
#include <queue>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"
#include "nova/model/tokenizer_byte_level.hpp"
#include "nova/model/tokenizer_regex.hpp"
#include "nova/model/tokenizer_unicode.hpp"

namespace nova {

namespace {

// Ids above this are refused: id_to_token_ is indexed by id, so a hostile file must not be able
// to ask for a multi-gigabyte table.
constexpr int64_t kMaxTokenId = 10'000'000;

// GPT-2's pre-tokenizer, used by a ByteLevel step with use_regex = true.
constexpr const char* kGpt2Pattern = R"('s|'t|'re|'ve|'m|'ll|'d| ?\p{L}+| ?\p{N}+| ?[^\s\p{L}\p{N}]+|\s+(?!\S)|\s+)";

std::string show(std::string_view s) {  // a token in an error message: quoted, control bytes escaped, cut
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < 60; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + (s.size() > 60 ? "...'" : "'");
}

bool is_space_byte(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
bool is_word_byte(unsigned char c) { return c >= 0x80 || std::isalnum(c) || c == '_'; }

std::string escape_regex_literal(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

int parse_token_id(const Json& v, const std::string& where, const std::string& field) {
  const int64_t id = json_int(v, where, field);
  if (id < 0 || id > kMaxTokenId)
    throw Error(where + ": field '" + field + "': token id " + std::to_string(id) + " out of range [0, " + std::to_string(kMaxTokenId) + "]");
  return static_cast<int>(id);
}

bool optional_bool(const Json& obj, const char* key, bool fallback, const std::string& where, const std::string& field) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return fallback;
  return json_bool(*it, where, json_field_path(field, key));
}

}  // namespace

// Per-pre-token BPE results. Guarded by a mutex so one Tokenizer can serve several threads; a
// copy of a Tokenizer starts with an empty cache.
struct Tokenizer::WordCache {
  std::mutex mu;
  std::unordered_map<std::string, std::vector<int>> words;
  static constexpr size_t kCapacity = 1 << 17;
};

Tokenizer::Tokenizer() : cache_(std::make_unique<WordCache>()) {}
Tokenizer::~Tokenizer() = default;
Tokenizer::Tokenizer(Tokenizer&&) noexcept = default;
Tokenizer& Tokenizer::operator=(Tokenizer&&) noexcept = default;

Tokenizer::Tokenizer(const Tokenizer& o)
    : vocab_(o.vocab_), id_to_token_(o.id_to_token_), has_vocab_id_(o.has_vocab_id_), merges_(o.merges_),
      merge_rank_(o.merge_rank_), byte_level_(o.byte_level_), byte_fallback_(o.byte_fallback_), fuse_unk_(o.fuse_unk_),
      unk_id_(o.unk_id_), ignore_merges_(o.ignore_merges_), unk_token_(o.unk_token_), norm_steps_(o.norm_steps_),
      pre_steps_(o.pre_steps_), metaspace_decoder_(o.metaspace_decoder_), normalizer_json_(o.normalizer_json_), pre_tokenizer_json_(o.pre_tokenizer_json_),
      post_processor_json_(o.post_processor_json_), decoder_json_(o.decoder_json_), added_(o.added_),
      added_by_content_(o.added_by_content_), added_by_id_(o.added_by_id_), added_by_first_byte_(o.added_by_first_byte_),
      cache_(std::make_unique<WordCache>()) {
  std::copy(std::begin(o.byte_ids_), std::end(o.byte_ids_), byte_ids_);
}

Tokenizer& Tokenizer::operator=(const Tokenizer& o) {
  if (this != &o) *this = Tokenizer(o);
  return *this;
}

// ---- loading -----------------------------------------------------------------------------------

Tokenizer Tokenizer::from_file(const std::string& path) { return from_json_text(read_text_file(path), path); }

Tokenizer Tokenizer::from_json_text(std::string_view text, const std::string& where) {
  return from_json(parse_json_text(text, where), where);
}

// model.type / dropout / prefixes / byte_fallback / fuse_unk / ignore_merges / unk_token: what BPE
// of the tokenizer's kind allows (byte fallback: SentencePiece-style only).
void Tokenizer::read_model_options(const Json& model, const std::string& where) {
  if (auto it = model.find("type"); it != model.end()) {
    const std::string type = json_string(*it, where, "model.type");
    if (type != "BPE") throw Error(where + ": field 'model.type': '" + type + "' is not supported (only BPE)");
  }
  if (auto it = model.find("dropout"); it != model.end() && !it->is_null() && json_number(*it, where, "model.dropout") != 0.0)
    throw Error(where + ": field 'model.dropout': BPE dropout is not supported");
  for (const char* key : {"continuing_subword_prefix", "end_of_word_suffix"}) {
    auto it = model.find(key);
    if (it != model.end() && !it->is_null() && !json_string(*it, where, json_field_path("model", key)).empty())
      throw Error(where + ": field 'model." + key + "': not supported by byte-level BPE (must be empty)");
  }
  byte_fallback_ = optional_bool(model, "byte_fallback", false, where, "model");
  if (byte_fallback_ && byte_level_)
    throw Error(where + ": field 'model.byte_fallback': not supported (byte-level BPE needs none)");
  fuse_unk_ = optional_bool(model, "fuse_unk", false, where, "model");
  ignore_merges_ = optional_bool(model, "ignore_merges", false, where, "model");
  if (auto it = model.find("unk_token"); it != model.end()) {
    if (!it->is_null()) json_string(*it, where, "model.unk_token");
    unk_token_ = *it;
  }
}

// model.vocab: token → id, ids unique; every byte has its byte-level token.
void Tokenizer::read_vocab(const Json& model, const std::string& where) {
  const Json& vocab = require_member(model, "vocab", where, "model");
  require_object(vocab, where, "model.vocab");
  int max_id = -1;
  vocab_.reserve(vocab.size());
  for (auto it = vocab.begin(); it != vocab.end(); ++it) {
    // Fast path for the common case; the field name is only built for an error message.
    const int id = it->is_number_unsigned() && it->get<uint64_t>() <= static_cast<uint64_t>(kMaxTokenId)
                       ? static_cast<int>(it->get<uint64_t>())
                       : parse_token_id(*it, where, "model.vocab." + it.key());
    vocab_.emplace(it.key(), id);
    max_id = std::max(max_id, id);
  }
  id_to_token_.assign(static_cast<size_t>(max_id + 1), std::string());
  has_vocab_id_.assign(static_cast<size_t>(max_id + 1), 0);
  for (const auto& [tok, id] : vocab_) {
    if (has_vocab_id_[id])
      throw Error(where + ": field 'model.vocab': id " + std::to_string(id) + " is used by both " + show(id_to_token_[id]) +
                  " and " + show(tok));
    id_to_token_[id] = tok;
    has_vocab_id_[id] = 1;
  }
  if (!byte_level_) {
    read_sentencepiece_symbols(where);
    return;
  }
  const auto& alphabet = byte_level_alphabet();
  for (int b = 0; b < 256; ++b) {
    std::string ch;
    append_utf8(ch, alphabet[b]);
    auto it = vocab_.find(ch);
    if (it == vocab_.end()) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", b);
      throw Error(where + ": field 'model.vocab': no byte-level token " + show(ch) + " for byte " + buf +
                  " (only byte-level BPE vocabularies are supported)");
    }
    byte_ids_[b] = it->second;
  }
}

// SentencePiece-style: the unknown token (when named) and, with byte_fallback, one "<0xNN>" token
// per byte.
void Tokenizer::read_sentencepiece_symbols(const std::string& where) {
  if (unk_token_.is_string()) {
    auto it = vocab_.find(unk_token_.get<std::string>());
    if (it == vocab_.end())
      throw Error(where + ": field 'model.unk_token': " + show(unk_token_.get<std::string>()) + " is not in the vocabulary");
    unk_id_ = it->second;
  }
  if (!byte_fallback_) return;
  for (int b = 0; b < 256; ++b) {
    const std::string t = byte_fallback_token(static_cast<uint8_t>(b));
    auto it = vocab_.find(t);
    if (it == vocab_.end())
      throw Error(where + ": field 'model.vocab': no byte-fallback token " + show(t) + " (model.byte_fallback is true)");
    byte_ids_[b] = it->second;
  }
}

// model.merges: "left right" strings or [left, right] pairs, ranked by position.
void Tokenizer::read_merges(const Json& model, const std::string& where) {
  const Json& merges = require_member(model, "merges", where, "model");
  if (!merges.is_array()) throw Error(where + ": field 'model.merges': expected an array, got " + json_type_name(merges));
  merges_.reserve(merges.size());
  merge_rank_.reserve(merges.size());
  for (size_t r = 0; r < merges.size(); ++r) {
    const auto field = [r] { return "model.merges[" + std::to_string(r) + "]"; };  // built only for errors
    const Json& m = merges[r];
    std::string left, right;
    if (m.is_string()) {
      const std::string& s = m.get_ref<const std::string&>();
      const size_t sp = s.find(' ');
      if (sp == std::string::npos || sp == 0 || sp + 1 == s.size() || s.find(' ', sp + 1) != std::string::npos)
        throw Error(where + ": field '" + field() + "': expected \"left right\" (one space), got " + show(s));
      left = s.substr(0, sp);
      right = s.substr(sp + 1);
    } else if (m.is_array()) {
      if (m.size() != 2 || !m[0].is_string() || !m[1].is_string())
        throw Error(where + ": field '" + field() + "': expected a pair of strings [\"left\", \"right\"]");
      left = m[0].get<std::string>();
      right = m[1].get<std::string>();
    } else {
      throw Error(where + ": field '" + field() + "': expected a string or a pair of strings, got " + json_type_name(m));
    }
    auto li = vocab_.find(left), ri = vocab_.find(right), mi = vocab_.find(left + right);
    if (li == vocab_.end()) throw Error(where + ": field '" + field() + "': " + show(left) + " is not in the vocabulary");
    if (ri == vocab_.end()) throw Error(where + ": field '" + field() + "': " + show(right) + " is not in the vocabulary");
    if (mi == vocab_.end()) throw Error(where + ": field '" + field() + "': merged token " + show(left + right) + " is not in the vocabulary");
    const uint64_t key = (static_cast<uint64_t>(li->second) << 32) | static_cast<uint32_t>(ri->second);
    // A repeated pair keeps its first (best) rank, as the reference does.
    merge_rank_.emplace(key, std::make_pair(static_cast<int>(r), mi->second));
    merges_.emplace_back(li->second, ri->second);
  }
}

// added_tokens: content, id and matching flags of each; contents and ids unique.
void Tokenizer::read_added_tokens(const Json& list, const std::string& where) {
  if (!list.is_array()) throw Error(where + ": field 'added_tokens': expected an array, got " + json_type_name(list));
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string field = "added_tokens[" + std::to_string(i) + "]";
    const Json& a = list[i];
    require_object(a, where, field);
    AddedToken tok;
    tok.id = parse_token_id(require_member(a, "id", where, field), where, field + ".id");
    tok.content = json_string(require_member(a, "content", where, field), where, field + ".content");
    if (tok.content.empty()) throw Error(where + ": field '" + field + ".content': empty");
    if (!is_valid_utf8(tok.content)) throw Error(where + ": field '" + field + ".content': not valid UTF-8");
    tok.special = optional_bool(a, "special", false, where, field);
    tok.lstrip = optional_bool(a, "lstrip", false, where, field);
    tok.rstrip = optional_bool(a, "rstrip", false, where, field);
    tok.single_word = optional_bool(a, "single_word", false, where, field);
    tok.normalized = optional_bool(a, "normalized", !tok.special, where, field);
    if (added_by_content_.count(tok.content))
      throw Error(where + ": field '" + field + "': duplicate added token " + show(tok.content));
    if (added_by_id_.count(tok.id))
      throw Error(where + ": field '" + field + "': id " + std::to_string(tok.id) + " already used by another added token");
    added_by_content_.emplace(tok.content, added_.size());
    added_by_id_.emplace(tok.id, added_.size());
    added_.push_back(std::move(tok));
  }
}

// normalizer: none, or NFC, Prepend and Replace (a String pattern) steps, alone or in a Sequence.
void Tokenizer::read_normalizer(const Json& root, const std::string& where) {
  normalizer_json_ = root.contains("normalizer") ? root["normalizer"] : Json();
  std::vector<std::pair<const Json*, std::string>> norms;
  if (!normalizer_json_.is_null()) norms.emplace_back(&normalizer_json_, "normalizer");
  while (!norms.empty()) {
    auto [n, field] = norms.back();
    norms.pop_back();
    const std::string type = json_string(require_member(*n, "type", where, field), where, field + ".type");
    if (type == "NFC") {
      norm_steps_.push_back({NormStep::Kind::NFC, "", ""});
    } else if (type == "Prepend") {
      norm_steps_.push_back({NormStep::Kind::Prepend, json_string(require_member(*n, "prepend", where, field), where, field + ".prepend"), ""});
    } else if (type == "Replace") {
      const Json& pat = require_member(*n, "pattern", where, field);
      require_object(pat, where, field + ".pattern");
      if (!pat.contains("String"))
        throw Error(where + ": field '" + field + ".pattern': only a String pattern is supported (no Regex)");
      const std::string from = json_string(pat["String"], where, field + ".pattern.String");
      if (from.empty()) throw Error(where + ": field '" + field + ".pattern.String': empty");
      norm_steps_.push_back({NormStep::Kind::Replace, from,
                             json_string(require_member(*n, "content", where, field), where, field + ".content")});
    } else if (type == "Sequence") {
      const Json& list = require_member(*n, "normalizers", where, field);
      if (!list.is_array()) throw Error(where + ": field '" + field + ".normalizers': expected an array, got " + json_type_name(list));
      for (size_t i = list.size(); i-- > 0;) norms.emplace_back(&list[i], field + ".normalizers[" + std::to_string(i) + "]");
    } else {
      throw Error(where + ": field '" + field + ".type': normalizer '" + type + "' is not supported (NFC, Prepend, Replace)");
    }
  }
}

// pre_tokenizer: Split (Isolated regex) and ByteLevel steps, possibly in a Sequence (byte-level
// BPE), or none / Metaspace (SentencePiece-style BPE: then the "▁" replacement must come from the
// normaliser or the Metaspace step). Decides which kind the tokenizer is.
void Tokenizer::read_pre_tokenizer(const Json& root, const std::string& where) {
  pre_tokenizer_json_ = root.contains("pre_tokenizer") ? root["pre_tokenizer"] : Json();
  std::vector<std::pair<const Json*, std::string>> stack;
  if (!pre_tokenizer_json_.is_null()) stack.emplace_back(&pre_tokenizer_json_, "pre_tokenizer");
  bool has_byte_level = false, has_metaspace = false;
  while (!stack.empty()) {
    auto [p, field] = stack.back();
    stack.pop_back();
    const std::string type = json_string(require_member(*p, "type", where, field), where, field + ".type");
    if (type == "Sequence") {
      const Json& list = require_member(*p, "pretokenizers", where, field);
      if (!list.is_array()) throw Error(where + ": field '" + field + ".pretokenizers': expected an array, got " + json_type_name(list));
      for (size_t i = list.size(); i-- > 0;) stack.emplace_back(&list[i], field + ".pretokenizers[" + std::to_string(i) + "]");
    } else if (type == "Split") {
      const Json& pat = require_member(*p, "pattern", where, field);
      require_object(pat, where, field + ".pattern");
      std::string regex;
      if (pat.contains("Regex")) regex = json_string(pat["Regex"], where, field + ".pattern.Regex");
      else if (pat.contains("String")) regex = escape_regex_literal(json_string(pat["String"], where, field + ".pattern.String"));
      else throw Error(where + ": missing field '" + field + ".pattern.Regex'");
      const std::string behavior = json_string(require_member(*p, "behavior", where, field), where, field + ".behavior");
      if (behavior != "Isolated")
        throw Error(where + ": field '" + field + ".behavior': '" + behavior + "' is not supported (only Isolated)");
      if (optional_bool(*p, "invert", false, where, field)) throw Error(where + ": field '" + field + ".invert': true is not supported");
      PreStep s{PreStep::Kind::Split, std::make_shared<const PretokenizerRegex>(regex, where + ": field '" + field + ".pattern'"), false, nullptr};
      pre_steps_.push_back(std::move(s));
    } else if (type == "ByteLevel") {
      has_byte_level = true;
      PreStep s{PreStep::Kind::ByteLevel, nullptr, optional_bool(*p, "add_prefix_space", true, where, field), nullptr};
      if (optional_bool(*p, "use_regex", true, where, field)) s.regex = std::make_shared<const PretokenizerRegex>(kGpt2Pattern, where);
      pre_steps_.push_back(std::move(s));
    } else if (type == "Metaspace") {
      has_metaspace = true;
      auto m = std::make_shared<MetaspaceStep>();
      if (p->contains("replacement")) m->replacement = json_string((*p)["replacement"], where, field + ".replacement");
      if (m->replacement.empty()) throw Error(where + ": field '" + field + ".replacement': empty");
      if (p->contains("prepend_scheme")) {
        m->prepend_scheme = json_string((*p)["prepend_scheme"], where, field + ".prepend_scheme");
        if (m->prepend_scheme != "always" && m->prepend_scheme != "first" && m->prepend_scheme != "never")
          throw Error(where + ": field '" + field + ".prepend_scheme': '" + m->prepend_scheme +
                      "' is not one of always, first, never");
      } else if (!optional_bool(*p, "add_prefix_space", true, where, field)) {
        m->prepend_scheme = "never";  // the older form of the option
      }
      m->split = optional_bool(*p, "split", true, where, field);
      PreStep s{PreStep::Kind::Metaspace, nullptr, false, std::move(m)};
      pre_steps_.push_back(std::move(s));
    } else {
      throw Error(where + ": field '" + field + ".type': pre-tokenizer '" + type +
                  "' is not supported (Split, ByteLevel, Metaspace, Sequence)");
    }
  }
  if (has_byte_level && has_metaspace)
    throw Error(where + ": field 'pre_tokenizer': both ByteLevel and Metaspace steps (one kind of BPE only)");
  byte_level_ = has_byte_level;
  if (byte_level_) return;
  // SentencePiece-style: spaces must become "▁" somewhere, and nothing but Metaspace may split.
  const bool replaces_spaces = has_metaspace || std::any_of(norm_steps_.begin(), norm_steps_.end(), [](const NormStep& n) {
                                 return n.kind == NormStep::Kind::Replace && n.text == " " && n.replacement == kMetaspace;
                               });
  if (!replaces_spaces)
    throw Error(where + ": field 'pre_tokenizer': no ByteLevel step and no metaspace (\"▁\") replacement of spaces "
                "(only byte-level or SentencePiece-style BPE tokenizers are supported)");
  for (const PreStep& st : pre_steps_)
    if (st.kind != PreStep::Kind::Metaspace)
      throw Error(where + ": field 'pre_tokenizer': a Split step in a SentencePiece-style tokenizer is not supported");
}

// post_processor is kept as written; decoder: none or ByteLevel (byte-level BPE), the
// SentencePiece chain (tokenizer_metaspace.hpp) otherwise.
void Tokenizer::read_decoder(const Json& root, const std::string& where) {
  post_processor_json_ = root.contains("post_processor") ? root["post_processor"] : Json();
  decoder_json_ = root.contains("decoder") ? root["decoder"] : Json();
  if (!byte_level_) {
    if (decoder_json_.is_null()) throw Error(where + ": missing field 'decoder' (a SentencePiece-style tokenizer needs one)");
    require_object(decoder_json_, where, "decoder");
    metaspace_decoder_ = std::make_shared<MetaspaceDecoder>(MetaspaceDecoder::from_json(decoder_json_, where));
  } else if (!decoder_json_.is_null()) {
    const std::string type = json_string(require_member(decoder_json_, "type", where, "decoder"), where, "decoder.type");
    if (type != "ByteLevel") throw Error(where + ": field 'decoder.type': decoder '" + type + "' is not supported (only ByteLevel)");
  }
}

// A tokenizer.json as Hugging Face `tokenizers` writes it; only what byte-level or
// SentencePiece-style BPE needs is accepted, anything else is an error naming the field. The
// pipeline is read first: it decides the kind, which decides what the model section must hold.
Tokenizer Tokenizer::from_json(const Json& root, const std::string& where) {
  if (!root.is_object()) throw Error(where + ": expected a JSON object, got " + json_type_name(root));
  Tokenizer t;
  const Json& model = require_member(root, "model", where);
  require_object(model, where, "model");
  t.read_normalizer(root, where);
  t.read_pre_tokenizer(root, where);
  t.read_model_options(model, where);
  t.read_vocab(model, where);
  t.read_merges(model, where);
  if (auto it = root.find("added_tokens"); it != root.end() && !it->is_null()) t.read_added_tokens(*it, where);
  t.read_decoder(root, where);
  t.index_added_tokens();
  return t;
}

void Tokenizer::index_added_tokens() {
  added_by_first_byte_.assign(256, {});
  for (size_t i = 0; i < added_.size(); ++i)
    added_by_first_byte_[static_cast<unsigned char>(added_[i].content[0])].push_back(i);
  for (auto& v : added_by_first_byte_)
    std::stable_sort(v.begin(), v.end(), [&](size_t a, size_t b) { return added_[a].content.size() > added_[b].content.size(); });
  std::lock_guard<std::mutex> lock(cache_->mu);
  cache_->words.clear();
}

// ---- encoding ----------------------------------------------------------------------------------

// Splits out the added tokens of one kind (raw-text or normalised-text matching): leftmost
// match first, the longest one at a position wins (Hugging Face's leftmost-longest rule).
std::vector<Tokenizer::Segment> Tokenizer::split_added(std::string_view text, bool normalized_pass) const {
  std::vector<Segment> out;
  size_t plain_start = 0, i = 0;
  while (i < text.size()) {
    const auto& cands = added_by_first_byte_[static_cast<unsigned char>(text[i])];
    const AddedToken* hit = nullptr;
    for (size_t idx : cands) {
      const AddedToken& a = added_[idx];
      if (a.normalized != normalized_pass || text.compare(i, a.content.size(), a.content) != 0) continue;
      if (a.single_word) {
        const bool before = i > 0 && is_word_byte(static_cast<unsigned char>(text[i - 1]));
        const size_t e = i + a.content.size();
        const bool after = e < text.size() && is_word_byte(static_cast<unsigned char>(text[e]));
        if (before || after) continue;
      }
      hit = &a;
      break;
    }
    if (!hit) {
      ++i;
      continue;
    }
    size_t b = i, e = i + hit->content.size();
    if (hit->lstrip)
      while (b > plain_start && is_space_byte(static_cast<unsigned char>(text[b - 1]))) --b;
    if (hit->rstrip)
      while (e < text.size() && is_space_byte(static_cast<unsigned char>(text[e]))) ++e;
    if (b > plain_start) out.push_back({text.substr(plain_start, b - plain_start), -1});
    out.push_back({text.substr(b, e - b), hit->id});
    plain_start = i = e;
  }
  if (plain_start < text.size()) out.push_back({text.substr(plain_start), -1});
  return out;
}

// `continues_text`: the text is the tail of a longer text between added tokens, whose Prepend
// was applied once at that text's start, before this part.
std::string Tokenizer::normalize(std::string_view text, bool continues_text) const {
  std::string s(text);
  for (const NormStep& n : norm_steps_) {
    switch (n.kind) {
      case NormStep::Kind::NFC: s = nfc_normalize(s); break;
      case NormStep::Kind::Prepend: if (!s.empty() && !continues_text) s = n.text + s; break;  // an empty text stays empty
      case NormStep::Kind::Replace: s = replace_all(s, n.text, n.replacement); break;
    }
  }
  return s;
}

// `at_input_start`: the text begins the whole input (no added token before it), for Metaspace's
// prepend_scheme "first". `continues_text`: the text is the tail of a longer text between added
// tokens, so a first step that prefixes its whole input ("▁", a space) must not prefix it; a
// later step's pieces start at the earlier steps' cuts, prefixed alike in the longer text.
void Tokenizer::pretokenize(std::string_view text, bool at_input_start, bool continues_text,
                            std::vector<std::string>& pieces) const {
  pieces.clear();
  pieces.emplace_back(text);
  std::vector<std::string> next;
  for (size_t k = 0; k < pre_steps_.size(); ++k) {
    const PreStep& step = pre_steps_[k];
    const bool no_prefix = continues_text && k == 0;
    next.clear();
    for (const std::string& p : pieces) {
      if (step.kind == PreStep::Kind::Metaspace) {
        const MetaspaceStep* ms = step.metaspace.get();
        MetaspaceStep unprefixed;
        if (no_prefix && ms->prepend_scheme != "never") {
          unprefixed = *ms;
          unprefixed.prepend_scheme = "never";
          ms = &unprefixed;
        }
        for (auto& v : ms->apply(p, at_input_start)) next.push_back(std::move(v));
      } else if (step.kind == PreStep::Kind::ByteLevel && step.add_prefix_space && !no_prefix &&
                 (p.empty() || p[0] != ' ')) {
        const std::string spaced = " " + p;
        if (step.regex) for (auto v : step.regex->split_isolated(spaced)) next.emplace_back(v);
        else next.push_back(spaced);
      } else if (step.regex) {
        for (auto v : step.regex->split_isolated(p)) next.emplace_back(v);
      } else {
        next.push_back(p);
      }
    }
    pieces.swap(next);
  }
}

// The symbols BPE starts from. Byte-level: one per byte. SentencePiece-style: one per character
// in the vocabulary; any other character as its "<0xNN>" byte tokens (byte_fallback), else the
// unknown token (consecutive ones fused with fuse_unk), as the reference's BPE model does.
void Tokenizer::initial_symbols(const std::string& piece, std::vector<int>& sym) const {
  sym.clear();
  if (byte_level_) {
    for (unsigned char c : piece) sym.push_back(byte_ids_[c]);
    return;
  }
  for (size_t i = 0; i < piece.size();) {
    const size_t n = utf8_char_length(piece, i);
    auto it = vocab_.find(piece.substr(i, n));
    if (it != vocab_.end()) {
      sym.push_back(it->second);
    } else if (byte_fallback_) {
      for (size_t k = 0; k < n; ++k) sym.push_back(byte_ids_[static_cast<unsigned char>(piece[i + k])]);
    } else {
      if (unk_id_ < 0) throw Error("tokenizer: " + show(piece.substr(i, n)) + " is not in the vocabulary and there is no unk_token");
      if (!(fuse_unk_ && !sym.empty() && sym.back() == unk_id_)) sym.push_back(unk_id_);
    }
    i += n;
  }
}

// BPE of one pre-token: start from its initial symbols and repeatedly merge the adjacent pair of
// lowest rank (leftmost among equals), as the reference's priority queue does.
void Tokenizer::bpe_word(const std::string& piece, std::vector<int>& out) const {
  {
    std::lock_guard<std::mutex> lock(cache_->mu);
    auto it = cache_->words.find(piece);
    if (it != cache_->words.end()) {
      out.insert(out.end(), it->second.begin(), it->second.end());
      return;
    }
  }
  std::vector<int> ids;
  if (ignore_merges_) {
    auto it = vocab_.find(byte_level_ ? bytes_to_byte_level(piece) : piece);
    if (it != vocab_.end()) ids.push_back(it->second);
  }
  if (ids.empty()) {
    std::vector<int> sym;
    initial_symbols(piece, sym);
    const int n = static_cast<int>(sym.size());
    std::vector<int> prev(n), next(n);
    for (int k = 0; k < n; ++k) {
      prev[k] = k - 1;
      next[k] = k + 1 < n ? k + 1 : -1;
    }
    struct Cand {
      int rank, pos, left, right;  // pair (left, right) starting at symbol slot pos
      bool operator>(const Cand& o) const { return rank != o.rank ? rank > o.rank : pos > o.pos; }
    };
    std::priority_queue<Cand, std::vector<Cand>, std::greater<Cand>> heap;
    auto push = [&](int pos) {
      if (pos < 0 || next[pos] < 0) return;
      const int r = next[pos];
      auto it = merge_rank_.find((static_cast<uint64_t>(sym[pos]) << 32) | static_cast<uint32_t>(sym[r]));
      if (it != merge_rank_.end()) heap.push({it->second.first, pos, sym[pos], sym[r]});
    };
    for (int k = 0; k + 1 < n; ++k) push(k);
    std::vector<char> alive(n, 1);
    while (!heap.empty()) {
      const Cand c = heap.top();
      heap.pop();
      // Skip stale entries: a side was merged away or changed since the pair was queued.
      if (!alive[c.pos] || sym[c.pos] != c.left || next[c.pos] < 0 || sym[next[c.pos]] != c.right) continue;
      const int r = next[c.pos];
      sym[c.pos] = merge_rank_.at((static_cast<uint64_t>(c.left) << 32) | static_cast<uint32_t>(c.right)).second;
      alive[r] = 0;
      next[c.pos] = next[r];
      if (next[r] >= 0) prev[next[r]] = c.pos;
      push(prev[c.pos]);
      push(c.pos);
    }
    for (int k = n > 0 ? 0 : -1; k >= 0; k = next[k]) ids.push_back(sym[k]);
  }
  out.insert(out.end(), ids.begin(), ids.end());
  std::lock_guard<std::mutex> lock(cache_->mu);
  if (cache_->words.size() >= WordCache::kCapacity) cache_->words.clear();
  cache_->words.emplace(piece, std::move(ids));
}

// The whole pipeline up to BPE: calls on_added(id) for each added token and on_piece(bytes) for
// each pre-token, in text order.
template <class OnAdded, class OnPiece>
void Tokenizer::walk(std::string_view raw, bool continuation, OnAdded&& on_added, OnPiece&& on_piece) const {
  // Ill-formed UTF-8 would make the Unicode regex undefined: repair it first.
  std::string repaired;
  std::string_view text = raw;
  if (!is_ascii(raw) && !is_valid_utf8(raw)) {
    repaired = repair_utf8(raw);
    text = repaired;
  }
  std::vector<std::string> pieces;
  for (const Segment& seg : split_added(text, /*normalized_pass=*/false)) {
    if (seg.added_id >= 0) {
      on_added(seg.added_id);
      continue;
    }
    // A continuation's leading plain text is inside the text the preceding part began.
    const bool leading = seg.text.data() == text.data();
    const bool continues = continuation && leading;
    const std::string norm = normalize(seg.text, continues);
    for (const Segment& sub : split_added(norm, /*normalized_pass=*/true)) {
      if (sub.added_id >= 0) {
        on_added(sub.added_id);
        continue;
      }
      const bool first_sub = sub.text.data() == norm.data();
      pretokenize(sub.text, leading && !continuation && first_sub, continues && first_sub, pieces);
      for (const std::string& p : pieces)
        if (!p.empty()) on_piece(p);
    }
  }
}

void Tokenizer::encode_into(std::string_view text, bool continuation, std::vector<int>& out) const {
  walk(text, continuation, [&](int id) { out.push_back(id); }, [&](const std::string& p) { bpe_word(p, out); });
}

std::vector<std::string> Tokenizer::pre_tokenize(std::string_view text) const {
  std::vector<std::string> out;
  walk(text, false, [](int) {}, [&](const std::string& p) { out.push_back(p); });
  return out;
}

std::vector<int> Tokenizer::encode(std::string_view text) const {
  std::vector<int> out;
  out.reserve(text.size() / 3 + 4);
  encode_into(text, false, out);
  return out;
}

std::vector<int> Tokenizer::encode_continuation(std::string_view text) const {
  std::vector<int> out;
  out.reserve(text.size() / 3 + 4);
  encode_into(text, true, out);
  return out;
}

std::vector<std::string> Tokenizer::tokenize(std::string_view text) const {
  std::vector<std::string> out;
  for (int id : encode(text)) out.push_back(*id_to_token(id));
  return out;
}

// ---- decoding and lookups ------------------------------------------------------------------------

std::string Tokenizer::decode(const std::vector<int>& ids) const {
  if (!byte_level_) {
    std::vector<std::string> tokens;
    for (int id : ids) {
      auto a = added_by_id_.find(id);
      if (a != added_by_id_.end()) {
        tokens.push_back(added_[a->second].content);
        continue;
      }
      if (id < 0 || static_cast<size_t>(id) >= has_vocab_id_.size() || !has_vocab_id_[id])
        throw Error("tokenizer: decode: token id " + std::to_string(id) + " is not in the vocabulary");
      tokens.push_back(id_to_token_[id]);
    }
    return metaspace_decoder_->decode(std::move(tokens));
  }
  std::string out, bytes;
  for (int id : ids) {
    auto a = added_by_id_.find(id);
    if (a != added_by_id_.end()) {
      out += repair_utf8(bytes);
      bytes.clear();
      out += added_[a->second].content;
      continue;
    }
    if (id < 0 || static_cast<size_t>(id) >= has_vocab_id_.size() || !has_vocab_id_[id])
      throw Error("tokenizer: decode: token id " + std::to_string(id) + " is not in the vocabulary");
    bytes += byte_level_to_bytes(id_to_token_[id]);
  }
  out += repair_utf8(bytes);
  return out;
}

std::optional<int> Tokenizer::token_id(std::string_view token) const {
  const std::string key(token);
  if (auto a = added_by_content_.find(key); a != added_by_content_.end()) return added_[a->second].id;
  if (auto v = vocab_.find(key); v != vocab_.end()) return v->second;
  return std::nullopt;
}

std::optional<std::string> Tokenizer::id_to_token(int id) const {
  if (auto a = added_by_id_.find(id); a != added_by_id_.end()) return added_[a->second].content;
  if (id >= 0 && static_cast<size_t>(id) < has_vocab_id_.size() && has_vocab_id_[id]) return id_to_token_[id];
  return std::nullopt;
}

int Tokenizer::vocab_size() const {
  int n = static_cast<int>(has_vocab_id_.size());
  for (const AddedToken& a : added_) n = std::max(n, a.id + 1);
  return n;
}

void Tokenizer::add_special_token(const std::string& content) {
  if (content.empty()) throw Error("tokenizer: add_special_token: empty token");
  if (!is_valid_utf8(content)) throw Error("tokenizer: add_special_token: not valid UTF-8");
  if (added_by_content_.count(content)) return;
  AddedToken a;
  a.content = content;
  // A string already in the vocabulary keeps its id (as Hugging Face's add_special_tokens does),
  // but is from now on split out before BPE.
  auto v = vocab_.find(content);
  a.id = v != vocab_.end() ? v->second : vocab_size();
  added_by_content_.emplace(a.content, added_.size());
  added_by_id_.emplace(a.id, added_.size());
  added_.push_back(std::move(a));
  index_added_tokens();
}

// ---- saving ------------------------------------------------------------------------------------

std::string Tokenizer::to_json_text() const {
  using OJson = nlohmann::ordered_json;
  auto ordered = [](const Json& j) { return OJson::parse(j.dump()); };
  OJson root;
  root["version"] = "1.0";
  root["truncation"] = nullptr;
  root["padding"] = nullptr;
  std::vector<const AddedToken*> added;
  for (const AddedToken& a : added_) added.push_back(&a);
  std::stable_sort(added.begin(), added.end(), [](const AddedToken* x, const AddedToken* y) { return x->id < y->id; });
  OJson list = OJson::array();
  for (const AddedToken* a : added) {
    OJson o;
    o["id"] = a->id;
    o["content"] = a->content;
    o["single_word"] = a->single_word;
    o["lstrip"] = a->lstrip;
    o["rstrip"] = a->rstrip;
    o["normalized"] = a->normalized;
    o["special"] = a->special;
    list.push_back(std::move(o));
  }
  root["added_tokens"] = std::move(list);
  root["normalizer"] = ordered(normalizer_json_);
  root["pre_tokenizer"] = ordered(pre_tokenizer_json_);
  root["post_processor"] = ordered(post_processor_json_);
  root["decoder"] = ordered(decoder_json_);
  // The model section is assembled as text: ordered_json looks keys up linearly, which is
  // quadratic for a 150k-entry vocabulary.
  std::string model = "{\n  \"type\": \"BPE\",\n  \"dropout\": null,\n  \"unk_token\": " + unk_token_.dump() +
                      ",\n  \"continuing_subword_prefix\": \"\",\n  \"end_of_word_suffix\": \"\",\n  \"fuse_unk\": " +
                      std::string(fuse_unk_ ? "true" : "false") + ",\n  \"byte_fallback\": " +
                      std::string(byte_fallback_ ? "true" : "false") + ",\n" +
                      // Only when set: older tokenizers versions do not know the field (Qwen2.5's file omits it).
                      std::string(ignore_merges_ ? "  \"ignore_merges\": true,\n" : "") + "  \"vocab\": {";
  bool first = true;
  for (size_t id = 0; id < id_to_token_.size(); ++id) {
    if (!has_vocab_id_[id]) continue;
    model += first ? "\n   " : ",\n   ";
    model += Json(id_to_token_[id]).dump() + ": " + std::to_string(id);
    first = false;
  }
  model += "\n  },\n  \"merges\": [";
  // "a b" strings (readable by every tokenizers version) unless a token holds a space.
  bool pairs = false;
  for (const auto& [l, r] : merges_)
    if (id_to_token_[l].find(' ') != std::string::npos || id_to_token_[r].find(' ') != std::string::npos) pairs = true;
  for (size_t k = 0; k < merges_.size(); ++k) {
    const std::string& l = id_to_token_[merges_[k].first];
    const std::string& r = id_to_token_[merges_[k].second];
    model += k ? ",\n   " : "\n   ";
    model += pairs ? Json::array({l, r}).dump() : Json(l + " " + r).dump();
  }
  model += "\n  ]\n }";
  root["model"] = "@MODEL@";
  std::string text = root.dump(1);
  const size_t at = text.rfind("\"@MODEL@\"");
  NOVA_ASSERT(at != std::string::npos);
  text.replace(at, 9, model);
  return text + "\n";
}

void Tokenizer::save(const std::string& path) const { write_file_atomic(path, to_json_text()); }

// ---- programmatic construction (BPE trainer) ---------------------------------------------------------

Tokenizer Tokenizer::from_byte_level_bpe(const std::vector<std::string>& tokens,
                                         const std::vector<std::pair<std::string, std::string>>& merges,
                                         const std::vector<std::string>& special_tokens, const std::string& where) {
  Json root;
  Json vocab = Json::object();
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (vocab.contains(tokens[i])) throw Error(where + ": duplicate token " + show(tokens[i]));
    vocab[tokens[i]] = i;
  }
  Json m = Json::array();
  for (const auto& [l, r] : merges) m.push_back(Json::array({l, r}));
  root["model"] = {{"type", "BPE"}, {"vocab", std::move(vocab)}, {"merges", std::move(m)}};
  Json added = Json::array();
  for (size_t i = 0; i < special_tokens.size(); ++i)
    added.push_back({{"id", tokens.size() + i}, {"content", special_tokens[i]}, {"single_word", false}, {"lstrip", false},
                     {"rstrip", false}, {"normalized", false}, {"special", true}});
  root["added_tokens"] = std::move(added);
  root["normalizer"] = {{"type", "NFC"}};
  root["pre_tokenizer"] = {
      {"type", "Sequence"},
      {"pretokenizers",
       Json::array({Json{{"type", "Split"}, {"pattern", {{"Regex", kQwen2PretokenizerPattern}}}, {"behavior", "Isolated"}, {"invert", false}},
                    Json{{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", false}, {"use_regex", false}}})}};
  root["post_processor"] = {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", false}, {"use_regex", false}};
  root["decoder"] = {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", false}, {"use_regex", false}};
  return from_json(root, where);
}

}  // namespace nova
