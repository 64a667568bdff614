#pragma once
// Typed access to fields of JSON files we did not write (config.json, tokenizer.json, safetensors
// headers, checkpoint indexes). Every failure is a nova::Error with one line naming the file and
// the field path, e.g. "config.json: field 'hidden_size': expected an integer, got string".
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace nova {

using Json = nlohmann::json;

// "string", "integer", "number", "boolean", "object", "array", "null" — for error messages.
std::string json_type_name(const Json& v);

// Parses `text` as JSON; throws "where: invalid JSON: <parser message, at most 120 characters>"
// on malformed text.
Json parse_json_text(std::string_view text, const std::string& where);

// Reads and parses a JSON file; throws when it cannot be read or is malformed.
Json read_json_file(const std::string& path);

// Throws "where: field 'name': expected an object, got ..." unless `v` is an object.
void require_object(const Json& v, const std::string& where, std::string_view field);

// The member `key` of object `obj`; throws "where: missing field 'field.key'" when absent.
// `field` is the path of `obj` itself ("" for the top level), used only in messages.
const Json& require_member(const Json& obj, std::string_view key, const std::string& where, std::string_view field = "");

// Typed reads of one value; `field` names it in messages.
std::string json_string(const Json& v, const std::string& where, std::string_view field);
int64_t json_int(const Json& v, const std::string& where, std::string_view field);  // integral JSON number only
uint64_t json_uint(const Json& v, const std::string& where, std::string_view field);  // integral and >= 0
double json_number(const Json& v, const std::string& where, std::string_view field);  // any finite number
bool json_bool(const Json& v, const std::string& where, std::string_view field);

// "parent.key" (or "key" when parent is empty).
std::string json_field_path(std::string_view parent, std::string_view key);

}  // namespace nova
