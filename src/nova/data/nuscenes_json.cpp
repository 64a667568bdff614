#include "nova/data/nuscenes_json.hpp"

#include <cmath>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/json_spans.hpp"
#include "nova/data/strict_json.hpp"

namespace nova::nujson {

namespace {
std::string field_name(const Where& w, const char* key) {
  return w.path + ": " + (w.at.empty() ? "" : w.at + ": ") + "field '" + key + "'";
}
}  // namespace

// Python's json module writes NaN / Infinity / -Infinity as bare literals, which are not JSON.
// They become null here so the field check can report "not finite" with the field's name.
std::string replace_non_finite_literals(const std::string& in) {
  std::string out;
  out.reserve(in.size());
  bool in_string = false;
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < in.size()) out += in[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (in.compare(i, 3, "NaN") == 0) { out += "null"; i += 2; continue; }
    if (in.compare(i, 9, "-Infinity") == 0) { out += "null"; i += 8; continue; }
    if (in.compare(i, 8, "Infinity") == 0) { out += "null"; i += 7; continue; }
    out += c;
  }
  return out;
}

void for_each_record(const std::string& path, const std::function<void(const json& record, std::size_t index)>& fn) {
  scan_json_array(path, [&](std::size_t i, const JsonSpan& span, std::string_view text) {
    fn(parse_record(text, path, span.offset), i);
  });
}

json parse_record(std::string_view text, const std::string& path, std::uint64_t offset) {
  return parse_json_strict(replace_non_finite_literals(std::string(text)), path, offset);
}

const json& member(const json& obj, const char* key, const Where& w) {
  if (!obj.is_object()) throw Error(w.path + ": " + (w.at.empty() ? "" : w.at + ": ") + "expected a JSON object");
  auto it = obj.find(key);
  if (it == obj.end()) throw Error(field_name(w, key) + ": missing");
  return *it;
}

std::string get_string(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (!v.is_string()) throw Error(field_name(w, key) + ": expected a string");
  return v.get<std::string>();
}

std::string get_string_or_empty(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (v.is_null()) return "";
  if (!v.is_string()) throw Error(field_name(w, key) + ": expected a string or null");
  return v.get<std::string>();
}

std::int64_t get_int(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (!v.is_number_integer()) throw Error(field_name(w, key) + ": expected an integer");
  return v.get<std::int64_t>();
}

bool get_bool(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (!v.is_boolean()) throw Error(field_name(w, key) + ": expected true or false");
  return v.get<bool>();
}

double get_finite(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (v.is_null()) throw Error(field_name(w, key) + ": not finite (NaN, Infinity or null)");
  if (!v.is_number()) throw Error(field_name(w, key) + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Error(field_name(w, key) + ": not finite");
  return d;
}

template <size_t N>
std::array<double, N> get_finite_array(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (!v.is_array() || v.size() != N)
    throw Error(field_name(w, key) + ": expected an array of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) {
    if (v[i].is_null()) throw Error(field_name(w, key) + ": element " + std::to_string(i) + " is not finite");
    if (!v[i].is_number()) throw Error(field_name(w, key) + ": element " + std::to_string(i) + " is not a number");
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw Error(field_name(w, key) + ": element " + std::to_string(i) + " is not finite");
  }
  return out;
}
template std::array<double, 2> get_finite_array<2>(const json&, const char*, const Where&);
template std::array<double, 3> get_finite_array<3>(const json&, const char*, const Where&);
template std::array<double, 4> get_finite_array<4>(const json&, const char*, const Where&);

std::vector<std::string> get_string_list(const json& obj, const char* key, const Where& w) {
  const json& v = member(obj, key, w);
  if (!v.is_array()) throw Error(field_name(w, key) + ": expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string()) throw Error(field_name(w, key) + ": expected an array of strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

void write_json_file(const std::string& path, const json& j) {
  // dump() prints doubles with the shortest representation that round-trips exactly.
  write_file_atomic(path, j.dump() + "\n");
}

}  // namespace nova::nujson
