#pragma once
// JSON as nova's readers accept it: well-formed, and no object with the same key twice (nlohmann
// keeps the last one silently, so a duplicated "translation" or "sample_token" would be read as
// whichever came later). Used by the nuScenes, V2X and per-sequence JSON readers.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace nova {

// Parses `text` read from `path`; throws nova::Error "path: ..." (one line) on malformed JSON or
// a duplicate key, naming the key and the byte offset where the duplicate starts. `base_offset`:
// where `text` starts in the file (a record's span, json_spans.hpp), added to the byte reported.
nlohmann::json parse_json_strict(std::string_view text, const std::string& path, std::uint64_t base_offset = 0);

}  // namespace nova
