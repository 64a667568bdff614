#include "nova/model/json_util.hpp"

#include <cmath>
#include <limits>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova {

std::string json_type_name(const Json& v) {
  switch (v.type()) {
    case Json::value_t::string: return "string";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned: return "integer";
    case Json::value_t::number_float: return "number";
    case Json::value_t::boolean: return "boolean";
    case Json::value_t::object: return "object";
    case Json::value_t::array: return "array";
    case Json::value_t::null: return "null";
    default: return "non-JSON value";
  }
}

Json parse_json_text(std::string_view text, const std::string& where) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    // nlohmann's messages are single-line: "[json.exception.parse_error.101] parse error at line 1, ...",
    // but they quote the token last read, which a hostile file can make any length: cut to 120.
    throw Error(where + ": invalid JSON: " + std::string(e.what()).substr(0, 120));
  }
}

Json read_json_file(const std::string& path) { return parse_json_text(read_text_file(path), path); }

std::string json_field_path(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

static Error type_error(const Json& v, const std::string& where, std::string_view field, std::string_view expected) {
  if (field.empty()) return Error(where + ": expected " + std::string(expected) + ", got " + json_type_name(v));
  return Error(where + ": field '" + std::string(field) + "': expected " + std::string(expected) + ", got " +
               json_type_name(v));
}

void require_object(const Json& v, const std::string& where, std::string_view field) {
  if (!v.is_object()) throw type_error(v, where, field, "an object");
}

const Json& require_member(const Json& obj, std::string_view key, const std::string& where, std::string_view field) {
  require_object(obj, where, field);
  auto it = obj.find(key);
  if (it == obj.end()) throw Error(where + ": missing field '" + json_field_path(field, key) + "'");
  return *it;
}

std::string json_string(const Json& v, const std::string& where, std::string_view field) {
  if (!v.is_string()) throw type_error(v, where, field, "a string");
  return v.get<std::string>();
}

int64_t json_int(const Json& v, const std::string& where, std::string_view field) {
  if (v.is_number_unsigned()) {  // checked first: is_number_integer() is true for unsigned too
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      throw Error(where + ": field '" + std::string(field) + "': integer out of range");
    return static_cast<int64_t>(u);
  }
  if (v.is_number_integer()) return v.get<int64_t>();
  throw type_error(v, where, field, "an integer");
}

uint64_t json_uint(const Json& v, const std::string& where, std::string_view field) {
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    if (i < 0) throw Error(where + ": field '" + std::string(field) + "': expected a non-negative integer, got " + std::to_string(i));
    return static_cast<uint64_t>(i);
  }
  throw type_error(v, where, field, "a non-negative integer");
}

double json_number(const Json& v, const std::string& where, std::string_view field) {
  if (!v.is_number()) throw type_error(v, where, field, "a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Error(where + ": field '" + std::string(field) + "': not finite");
  return d;
}

bool json_bool(const Json& v, const std::string& where, std::string_view field) {
  if (!v.is_boolean()) throw type_error(v, where, field, "a boolean");
  return v.get<bool>();
}

}  // namespace nova
