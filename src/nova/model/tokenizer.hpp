#pragma once
// BPE tokenizer read from a Hugging Face tokenizer.json, giving the same ids as the reference
// `tokenizers` library, in one of two kinds:
//  - byte-level BPE (GPT-2 / Qwen2 / Llama-3): added/special tokens (e.g. "<box>") are split out
//    first, the rest is NFC-normalised, pre-tokenized by the configured regex (via PCRE2 with
//    Unicode classes), mapped to byte-level characters and merged by BPE rank;
//  - SentencePiece-style BPE (Llama-2 / Phi-3, tokenizer_metaspace.hpp): after the added tokens,
//    spaces become "▁" (a Prepend + Replace normaliser, or a Metaspace pre-tokenizer), BPE starts
//    from one symbol per character and a character outside the vocabulary falls back to its
//    "<0xNN>" byte tokens; decoding follows the file's decoder chain.
// Encoding caches the BPE result per pre-token, so repeated prompt words cost a hash lookup.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "nova/model/tokenizer_metaspace.hpp"

namespace nova {

class PretokenizerRegex;

// The Qwen2 pre-tokenizer pattern (Split, behavior Isolated), as in Qwen2.5's tokenizer.json.
inline constexpr const char* kQwen2PretokenizerPattern =
    R"((?i:'s|'t|'re|'ve|'m|'ll|'d)|[^\r\n\p{L}\p{N}]?\p{L}+|\p{N}| ?[^\s\p{L}\p{N}]+[\r\n]*|\s*[\r\n]+|\s+(?!\S)|\s+)";

struct AddedToken {
  int id = 0;
  std::string content;
  bool special = true;
  bool lstrip = false, rstrip = false;  // absorb whitespace on that side into the token
  bool single_word = false;             // only match when not inside a word
  bool normalized = false;              // matched on NFC text (true) or on the raw input (false)
};

class Tokenizer {
 public:
  // Reads an HF tokenizer.json (model type BPE; byte-level: ByteLevel pre-tokenizer/decoder,
  // optional NFC normaliser, optional Split regex; SentencePiece-style: Prepend / Replace
  // normalisers or a Metaspace pre-tokenizer, byte_fallback, a Replace / ByteFallback / Fuse /
  // Strip or Metaspace decoder). Merges may be "a b" strings or ["a", "b"] pairs. Every missing,
  // wrong-typed or unsupported field is a one-line nova::Error naming the file and the field.
  static Tokenizer from_file(const std::string& tokenizer_json_path);
  static Tokenizer from_json_text(std::string_view json_text, const std::string& where);
  static Tokenizer from_json(const nlohmann::json& root, const std::string& where);

  // A byte-level BPE with Qwen2's NFC normaliser and pre-tokenizer: `tokens[i]` (byte-level
  // strings) gets id i, `merges` are in rank order, `special_tokens` are appended as added tokens.
  static Tokenizer from_byte_level_bpe(const std::vector<std::string>& tokens,
                                       const std::vector<std::pair<std::string, std::string>>& merges,
                                       const std::vector<std::string>& special_tokens, const std::string& where = "<bpe>");

  // Token ids of `text` (no BOS/EOS or template tokens are added). Ill-formed UTF-8 is repaired
  // (each bad sequence becomes U+FFFD) rather than rejected. Thread-safe.
  std::vector<int> encode(std::string_view text) const;
  // The ids `text` takes as the continuation of preceding plain text (no added token at the join):
  // encode(prefix + text) == encode(prefix) ++ encode_continuation(text) whenever the join is a
  // pre-token boundary that no merge crosses (the prompt's piece joins, right after "\n"). Only
  // a leading plain-text part differs from encode: it is not the start of a text between added
  // tokens, so it gets no Prepend normaliser, no Metaspace "▁" and no ByteLevel prefix space (a
  // SentencePiece-style tokenizer would otherwise write "(none)" as "▁(none)"). Byte-level
  // tokenizers without add_prefix_space give exactly encode(text).
  std::vector<int> encode_continuation(std::string_view text) const;
  // The pre-tokens (raw UTF-8 pieces that BPE merges within) of the text between added tokens,
  // after repair and normalisation — what a BPE trainer counts.
  std::vector<std::string> pre_tokenize(std::string_view text) const;
  // The token strings of encode(text) (vocabulary form, e.g. "ĠYes" or "▁Yes"), for inspection.
  std::vector<std::string> tokenize(std::string_view text) const;
  // Text of the ids: byte-level tokens back to bytes (ill-formed UTF-8 becomes U+FFFD, like HF),
  // added tokens as their content; SentencePiece-style ones through the file's decoder chain.
  // Throws nova::Error for ids outside the vocabulary.
  std::string decode(const std::vector<int>& ids) const;

  std::optional<int> token_id(std::string_view token) const;  // exact vocab/added-token lookup, e.g. "<box>", "ĠYes"
  std::optional<std::string> id_to_token(int id) const;       // its vocabulary string or added content
  int vocab_size() const;                                     // max id + 1 over vocab and added tokens
  void add_special_token(const std::string& content);         // appends an id when absent
  const std::vector<AddedToken>& added_tokens() const { return added_; }
  size_t num_merges() const { return merges_.size(); }
  bool byte_level() const { return byte_level_; }  // false: SentencePiece-style

  void save(const std::string& path) const;  // HF-compatible tokenizer.json (atomic)
  std::string to_json_text() const;          // what save() writes

  Tokenizer(const Tokenizer&);
  Tokenizer& operator=(const Tokenizer&);
  Tokenizer(Tokenizer&&) noexcept;
  Tokenizer& operator=(Tokenizer&&) noexcept;
  ~Tokenizer();

 private:
  Tokenizer();
  struct PreStep {
    enum class Kind { Split, ByteLevel, Metaspace } kind;
    std::shared_ptr<const PretokenizerRegex> regex;  // Split pattern, or GPT-2's for ByteLevel with use_regex
    bool add_prefix_space = false;
    std::shared_ptr<const MetaspaceStep> metaspace;  // Metaspace
  };
  struct NormStep {  // one normaliser, in file order
    enum class Kind { NFC, Prepend, Replace } kind;
    std::string text, replacement;  // Prepend: text; Replace: text → replacement
  };
  struct Segment {
    std::string_view text;
    int added_id = -1;  // >= 0: this segment is that added token
  };
  struct WordCache;

  // Parts of from_json, in file order (each validates its own fields).
  void read_model_options(const nlohmann::json& model, const std::string& where);
  void read_vocab(const nlohmann::json& model, const std::string& where);
  void read_sentencepiece_symbols(const std::string& where);
  void read_merges(const nlohmann::json& model, const std::string& where);
  void read_added_tokens(const nlohmann::json& list, const std::string& where);
  void read_normalizer(const nlohmann::json& root, const std::string& where);
  void read_pre_tokenizer(const nlohmann::json& root, const std::string& where);
  void read_decoder(const nlohmann::json& root, const std::string& where);
  void index_added_tokens();
  std::vector<Segment> split_added(std::string_view text, bool normalized_pass) const;
  std::string normalize(std::string_view text, bool continues_text = false) const;
  void pretokenize(std::string_view text, bool at_input_start, bool continues_text,
                   std::vector<std::string>& pieces) const;
  void initial_symbols(const std::string& piece, std::vector<int>& sym) const;
  void bpe_word(const std::string& piece, std::vector<int>& out) const;
  void encode_into(std::string_view text, bool continuation, std::vector<int>& out) const;
  // `continuation`: text continues preceding plain text (encode_continuation).
  template <class OnAdded, class OnPiece>
  void walk(std::string_view text, bool continuation, OnAdded&& on_added, OnPiece&& on_piece) const;

  // model
  std::unordered_map<std::string, int> vocab_;  // byte-level token string -> id
  std::vector<std::string> id_to_token_;        // by id ("" where only an added token or nothing has that id)
  std::vector<char> has_vocab_id_;
  std::vector<std::pair<int, int>> merges_;     // rank -> (left id, right id)
  std::unordered_map<uint64_t, std::pair<int, int>> merge_rank_;  // (left << 32 | right) -> (rank, merged id)
  int byte_ids_[256] = {};  // byte-level: each byte's token; SentencePiece-style: its "<0xNN>" token
  bool byte_level_ = true;
  bool byte_fallback_ = false, fuse_unk_ = false;  // SentencePiece-style only
  int unk_id_ = -1;
  bool ignore_merges_ = false;
  nlohmann::json unk_token_;  // kept for save()
  // pipeline
  std::vector<NormStep> norm_steps_;
  std::vector<PreStep> pre_steps_;
  std::shared_ptr<const MetaspaceDecoder> metaspace_decoder_;  // SentencePiece-style
  nlohmann::json normalizer_json_, pre_tokenizer_json_, post_processor_json_, decoder_json_;  // written back by save()
  // added tokens
  std::vector<AddedToken> added_;
  std::unordered_map<std::string, size_t> added_by_content_;
  std::unordered_map<int, size_t> added_by_id_;
  std::vector<std::vector<size_t>> added_by_first_byte_;  // [256] -> indices into added_, longest first
  std::unique_ptr<WordCache> cache_;
};

}  // namespace nova
