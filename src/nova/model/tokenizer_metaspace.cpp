#include "nova/model/tokenizer_metaspace.hpp"

#include <cstdio>

#include "nova/core/error.hpp"
#include "nova/model/json_util.hpp"
#include "nova/model/tokenizer_unicode.hpp"

namespace nova {

std::string byte_fallback_token(uint8_t byte) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "<0x%02X>", byte);
  return buf;
}

std::optional<uint8_t> byte_fallback_byte(std::string_view t) {
  if (t.size() != 6 || t.substr(0, 3) != "<0x" || t[5] != '>') return std::nullopt;
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  const int hi = hex(t[3]), lo = hex(t[4]);
  if (hi < 0 || lo < 0) return std::nullopt;
  return static_cast<uint8_t>(hi * 16 + lo);
}

std::string replace_all(std::string_view text, std::string_view from, std::string_view to) {
  std::string out;
  size_t i = 0;
  while (true) {
    const size_t at = text.find(from, i);
    if (at == std::string_view::npos) break;
    out.append(text.substr(i, at - i)).append(to);
    i = at + from.size();
  }
  out.append(text.substr(i));
  return out;
}

size_t utf8_char_length(std::string_view s, size_t i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
  return i + n <= s.size() ? n : 1;
}

std::vector<std::string> MetaspaceStep::apply(std::string_view text, bool at_input_start) const {
  std::string s = replace_all(text, " ", replacement);
  const bool prepend = prepend_scheme == "always" || (prepend_scheme == "first" && at_input_start);
  if (prepend && s.compare(0, replacement.size(), replacement) != 0) s = replacement + s;
  if (!split) return {s};
  // Cut before every replacement (it begins the next piece, "MergedWithNext").
  std::vector<std::string> out;
  size_t begin = 0;
  for (size_t at = s.find(replacement, 1); at != std::string::npos; at = s.find(replacement, at + 1)) {
    if (at > begin) out.push_back(s.substr(begin, at - begin));
    begin = at;
  }
  if (begin < s.size()) out.push_back(s.substr(begin));
  return out;
}

namespace {

std::string string_pattern(const Json& step, const std::string& where, const std::string& field) {
  const Json& pat = require_member(step, "pattern", where, field);
  require_object(pat, where, field + ".pattern");
  if (!pat.contains("String"))
    throw Error(where + ": field '" + field + ".pattern': only a String pattern is supported (no Regex)");
  const std::string s = json_string(pat["String"], where, field + ".pattern.String");
  if (s.empty()) throw Error(where + ": field '" + field + ".pattern.String': empty");
  return s;
}

}  // namespace

MetaspaceDecoder MetaspaceDecoder::from_json(const Json& decoder, const std::string& where) {
  MetaspaceDecoder d;
  std::vector<std::pair<const Json*, std::string>> list;
  const std::string type = json_string(require_member(decoder, "type", where, "decoder"), where, "decoder.type");
  if (type == "Sequence") {
    const Json& steps = require_member(decoder, "decoders", where, "decoder");
    if (!steps.is_array()) throw Error(where + ": field 'decoder.decoders': expected an array, got " + json_type_name(steps));
    for (size_t i = 0; i < steps.size(); ++i) list.emplace_back(&steps[i], "decoder.decoders[" + std::to_string(i) + "]");
  } else {
    list.emplace_back(&decoder, "decoder");
  }
  for (const auto& [step, field] : list) {
    require_object(*step, where, field);
    const std::string t = json_string(require_member(*step, "type", where, field), where, field + ".type");
    Step s{Step::Kind::Fuse, "", "", 0, 0, true};
    if (t == "Replace") {
      s.kind = Step::Kind::Replace;
      s.from = string_pattern(*step, where, field);
      s.to = json_string(require_member(*step, "content", where, field), where, field + ".content");
    } else if (t == "ByteFallback") {
      s.kind = Step::Kind::ByteFallback;
    } else if (t == "Fuse") {
      s.kind = Step::Kind::Fuse;
    } else if (t == "Strip") {
      s.kind = Step::Kind::Strip;
      s.from = json_string(require_member(*step, "content", where, field), where, field + ".content");
      if (s.from.empty()) throw Error(where + ": field '" + field + ".content': empty");
      s.start = json_uint(require_member(*step, "start", where, field), where, field + ".start");
      s.stop = json_uint(require_member(*step, "stop", where, field), where, field + ".stop");
    } else if (t == "Metaspace") {
      s.kind = Step::Kind::Metaspace;
      s.from = step->contains("replacement") ? json_string((*step)["replacement"], where, field + ".replacement") : kMetaspace;
      const std::string scheme = step->contains("prepend_scheme")
                                     ? json_string((*step)["prepend_scheme"], where, field + ".prepend_scheme")
                                     : "always";
      s.prepend = scheme != "never";
    } else {
      throw Error(where + ": field '" + field + ".type': decoder '" + t +
                  "' is not supported here (Replace, ByteFallback, Fuse, Strip, Metaspace)");
    }
    d.steps_.push_back(std::move(s));
  }
  return d;
}

std::string MetaspaceDecoder::decode(std::vector<std::string> tokens) const {
  for (const Step& s : steps_) {
    std::vector<std::string> next;
    switch (s.kind) {
      case Step::Kind::Replace:
        for (auto& t : tokens) t = replace_all(t, s.from, s.to);
        continue;
      case Step::Kind::ByteFallback: {
        // A run of byte tokens becomes its UTF-8 text (ill-formed bytes → U+FFFD, as a
        // non-fatal UTF-8 decoder does).
        std::string bytes;
        for (auto& t : tokens) {
          if (auto b = byte_fallback_byte(t)) {
            bytes.push_back(static_cast<char>(*b));
            continue;
          }
          if (!bytes.empty()) next.push_back(repair_utf8(bytes)), bytes.clear();
          next.push_back(std::move(t));
        }
        if (!bytes.empty()) next.push_back(repair_utf8(bytes));
        break;
      }
      case Step::Kind::Fuse: {
        std::string all;
        for (const auto& t : tokens) all += t;
        next.push_back(std::move(all));
        break;
      }
      case Step::Kind::Strip:
        for (auto& t : tokens) {
          size_t b = 0, e = t.size();
          for (size_t k = 0; k < s.start && t.compare(b, s.from.size(), s.from) == 0; ++k) b += s.from.size();
          for (size_t k = 0; k < s.stop && e >= b + s.from.size() && t.compare(e - s.from.size(), s.from.size(), s.from) == 0; ++k)
            e -= s.from.size();
          t = t.substr(b, e - b);
        }
        continue;
      case Step::Kind::Metaspace:
        for (size_t i = 0; i < tokens.size(); ++i) {
          tokens[i] = replace_all(tokens[i], s.from, " ");
          if (i == 0 && s.prepend && !tokens[i].empty() && tokens[i][0] == ' ') tokens[i].erase(0, 1);
        }
        continue;
    }
    tokens.swap(next);
  }
  std::string out;
  for (const auto& t : tokens) out += t;
  return out;
}

}  // namespace nova
