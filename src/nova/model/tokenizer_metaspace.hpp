#pragma once
// The pieces of SentencePiece-style BPE tokenizer.json files (Llama-2, Phi-3): words carry their
// leading space as the metaspace "▁" (U+2581) instead of GPT-2's byte-level "Ġ", characters
// missing from the vocabulary fall back to one "<0xNN>" token per UTF-8 byte, and decoding runs a
// chain of small steps (Replace "▁" → " ", ByteFallback, Fuse, Strip, or one Metaspace decoder).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace nova {

inline constexpr const char* kMetaspace = "\xE2\x96\x81";  // "▁" U+2581

// "<0x0A>" for byte 0x0a (upper-case hex, as SentencePiece writes them).
std::string byte_fallback_token(uint8_t byte);
// The byte of a "<0xNN>" token, nullopt for any other string.
std::optional<uint8_t> byte_fallback_byte(std::string_view token);

// Every occurrence of `from` (non-empty) replaced by `to`.
std::string replace_all(std::string_view text, std::string_view from, std::string_view to);

// Length in bytes of the UTF-8 character starting at s[i] (valid UTF-8 assumed; 1 for a stray byte).
size_t utf8_char_length(std::string_view s, size_t i);

// Hugging Face's Metaspace pre-tokenizer: spaces become `replacement`, which is prepended when
// prepend_scheme is "always" (or "first" and the text starts the input) and the text does not
// already start with it; with split, pieces are cut before each replacement.
struct MetaspaceStep {
  std::string replacement = kMetaspace;
  std::string prepend_scheme = "always";  // "always" | "first" | "never"
  bool split = true;
  std::vector<std::string> apply(std::string_view text, bool at_input_start) const;
};

// A tokenizer.json decoder of the SentencePiece family, read from its JSON ("Sequence" of
// Replace / ByteFallback / Fuse / Strip, or Metaspace); unsupported steps are one-line errors
// naming the field. decode() maps token strings (vocabulary strings or added-token contents) to text.
class MetaspaceDecoder {
 public:
  static MetaspaceDecoder from_json(const nlohmann::json& decoder, const std::string& where);
  std::string decode(std::vector<std::string> tokens) const;

 private:
  struct Step {
    enum class Kind { Replace, ByteFallback, Fuse, Strip, Metaspace } kind;
    std::string from, to;       // Replace: pattern → content; Strip: the character; Metaspace: replacement
    size_t start = 0, stop = 0;  // Strip
    bool prepend = true;         // Metaspace: the first token's prepended space is removed
  };
  std::vector<Step> steps_;
};

}  // namespace nova
