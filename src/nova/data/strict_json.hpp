#pragma once
// JSON as nova's readers accept it: well-formed, and no object with the same key twice (nlohmann
// keeps the last one silently, so a duplicated "translation" or "sample_token" would be read as
// whichever came later). Used by the nuScenes, V2X and per-sequence JSON readers.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace nova {

// Parses `text` read from `path`; throws nova::Error "path: ..." (one line) on malformed JSON or
// a duplicate key, naming the key and the byte offset where the duplicate starts.
nlohmann::json parse_json_strict(std::string_view text, const std::string& path);

}  // namespace nova
