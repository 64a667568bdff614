#pragma once
// Checked field access for the nuScenes JSON files (tables, detection results, tracking
// submissions): every failure is one line naming the file and the field, e.g.
// "v1.0-mini/sample.json: record 12: field 'timestamp': expected an integer".
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace nova::nujson {

using nlohmann::json;

// Streams a file holding a JSON array of records (a table): fn(record, index) per element, one
// record's tree in memory at a time, the file read in chunks (json_spans.hpp).
void for_each_record(const std::string& path, const std::function<void(const json& record, std::size_t index)>& fn);
// One record's text (a span of `path` starting at byte `offset`), parsed strictly (strict_json.hpp:
// malformed JSON or a duplicate key → "path: ..."), Python's bare NaN / Infinity read as null.
json parse_record(std::string_view text, const std::string& path, std::uint64_t offset);

// Where a value sits: file plus a field path such as "results.<token>[3]" or "record 12".
struct Where {
  const std::string& path;
  std::string at;  // prefix for the field name
};

const json& member(const json& obj, const char* key, const Where& w);
std::string get_string(const json& obj, const char* key, const Where& w);
// Strings that the devkit may write as null (e.g. empty prev/next are ""; some tables use null).
std::string get_string_or_empty(const json& obj, const char* key, const Where& w);
std::int64_t get_int(const json& obj, const char* key, const Where& w);
bool get_bool(const json& obj, const char* key, const Where& w);
double get_finite(const json& obj, const char* key, const Where& w);
template <size_t N>
std::array<double, N> get_finite_array(const json& obj, const char* key, const Where& w);
std::vector<std::string> get_string_list(const json& obj, const char* key, const Where& w);

// Serializes with full double precision and writes atomically.
void write_json_file(const std::string& path, const json& j);

}  // namespace nova::nujson
