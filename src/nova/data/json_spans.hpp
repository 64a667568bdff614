#pragma once
// The records of a large JSON file found as byte spans, without building the file's tree: a
// nuScenes table (a top-level array of records) or a result file ({"meta": …, "results": {token:
// [boxes], …}}). The file is read in 1 MiB chunks; only the record being scanned is held. The
// scanner checks the structure around the records (brackets, commas, colons, keys, nothing after
// the end) and the brackets inside them; each record's text is then parsed strictly by the caller
// (strict_json.hpp), which catches everything else. A span can be read back later (read_span),
// so that a reader keeps spans, not records, and parses a scene's records when it is asked for.
// Errors are nova::Error "path: malformed JSON at byte N" (N counts from 1, as nlohmann does).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace nova {

struct JsonSpan {
  std::uint64_t offset = 0;  // first byte of the value in the file
  std::uint64_t length = 0;  // bytes
};

// fn(index, span, text) for each element of the top-level array, in order. A top level that is
// not an array is "path: expected a JSON array of records".
void scan_json_array(const std::string& path,
                     const std::function<void(std::size_t index, const JsonSpan& span, std::string_view text)>& fn);

// A top-level object: on_member(key, text) for each member, except the member named `descend`
// when its value is an object: then on_inner(key, span, text) for each of that object's members,
// and after them on_member(descend, "") (an empty text: "it was there, its members were streamed").
// A key repeated at either level is "path: duplicate key \"k\" in one JSON object". A top level
// that is not an object is "path: expected a JSON object".
void scan_json_object(const std::string& path, const std::string& descend,
                      const std::function<void(const std::string& key, std::string_view text)>& on_member,
                      const std::function<void(const std::string& key, const JsonSpan& span, std::string_view text)>& on_inner);

// The text of a span scanned earlier from `path` (the file must not have changed).
std::string read_span(const std::string& path, const JsonSpan& span);

}  // namespace nova
