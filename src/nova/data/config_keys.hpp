#pragma once
// ConfigKeys — a section's keys defined once: name, value type and range (or enum words), one line
// of documentation, how to read it into the settings struct and how to write it back. One table
// drives parsing (unknown keys are errors), validation and the error wording ("path: where.key:
// message"), the effective-settings dump printed at the start of a run, and the reference page
// (`nova config keys`, docs/config_reference.md). Defaults are the struct's own initialisers: the
// table writes a default-constructed struct to show them.
//
//   const ConfigKeys<ClassTrackerConfig> kClassKeys = {
//       number_key<ClassTrackerConfig>("hit_bonus", [](auto& c) -> double& { return c.hit_bonus; },
//                                      0, kNoMax, "score units per hit added to reported scores"),
//       enum_key<ClassTrackerConfig, AssignmentMethod>("assignment", ..., {{"hungarian", ...}, {"greedy", ...}}, "..."),
//   };
//   kClassKeys.apply(node, path, "tracker", config);     // reads the keys present
//   kClassKeys.write(config, "  ")                        // "  hit_bonus: 0\n  assignment: hungarian\n"
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nova/core/error.hpp"

namespace nova {

constexpr double kNoMax = std::numeric_limits<double>::infinity();

// Where a key is read, for error messages.
struct KeyContext {
  const std::string& path;   // the file
  const std::string& where;  // the section, e.g. "tracker" or "lm.tracker.classes.car"
  const std::string& key;
  Error error(const std::string& message) const {
    return Error(path + ": " + (where.empty() ? "" : where + ".") + key + ": " + message);
  }
};

// Reference tables of sections parsed in modules the `nova` binary loads on demand (the LM module
// registers `lm:`), for `nova config keys`: section name → {title line, Markdown table}.
struct ConfigReference {
  std::string title;                   // e.g. "`lm:` — the language-model scorer"
  std::function<std::string()> table;  // the Markdown table
};
std::map<std::string, ConfigReference>& config_reference_registry();

// Readers with nova's one error wording.
double read_config_number(const YAML::Node& n, const KeyContext& at, double min_value, double max_value);
long long read_config_integer(const YAML::Node& n, const KeyContext& at, long long min_value, long long max_value);
bool read_config_bool(const YAML::Node& n, const KeyContext& at);
std::string read_config_string(const YAML::Node& n, const KeyContext& at);
// "none" / "None" / ~ as a value.
bool is_none_word(const YAML::Node& n);
std::string format_config_number(double v);  // as the dump prints it (ostream default, 6 digits)

template <class Config>
struct ConfigKey {
  std::string name;
  std::string values;  // the type and range or the words, e.g. "number >= 0", "hungarian | greedy"
  std::string doc;     // one line: what the key does (units in brackets)
  std::function<void(const YAML::Node&, const KeyContext&, Config&)> read;
  // The value as written in a preset; nullopt = left out of the dump (e.g. an empty list).
  std::function<std::optional<std::string>(const Config&)> write;
};

template <class Config>
class ConfigKeys {
 public:
  ConfigKeys(std::initializer_list<ConfigKey<Config>> keys) : keys_(keys) {}

  const std::vector<ConfigKey<Config>>& keys() const { return keys_; }
  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (const auto& k : keys_) v.push_back(k.name);
    return v;
  }
  bool has(const std::string& name) const {
    for (const auto& k : keys_)
      if (k.name == name) return true;
    return false;
  }
  // Reads every key of the table present in `node` (a mapping; other keys are the caller's).
  void apply(const YAML::Node& node, const std::string& path, const std::string& where, Config& config) const {
    for (const auto& k : keys_) {
      const YAML::Node v = node[k.name];
      if (!v) continue;
      k.read(v, KeyContext{path, where, k.name}, config);
    }
  }
  // "indent key: value\n" per key, in table order.
  std::string write(const Config& config, const std::string& indent) const {
    std::string out;
    for (const auto& k : keys_)
      if (auto v = k.write(config)) out += indent + k.name + ": " + *v + "\n";
    return out;
  }
  // Markdown table rows "| `key` | values | default | doc |" (defaults from Config{}).
  std::string reference_rows(const std::string& prefix = "") const {
    const Config defaults{};
    std::string out;
    for (const auto& k : keys_) {
      const auto d = k.write(defaults);
      out += "| `" + prefix + k.name + "` | " + k.values + " | " + (d ? "`" + *d + "`" : "(none)") + " | " + k.doc + " |\n";
    }
    return out;
  }

 private:
  std::vector<ConfigKey<Config>> keys_;
};

// ---- Key makers. `get` is a callable Config& -> T& (a lambda naming the field). ----

template <class Config, class Get>
ConfigKey<Config> number_key(std::string name, Get get, double min_value, double max_value, std::string doc) {
  std::string values = "number";
  if (min_value > -kNoMax && max_value < kNoMax) values += " in [" + format_config_number(min_value) + ", " + format_config_number(max_value) + "]";
  else if (min_value > -kNoMax) values += " >= " + format_config_number(min_value);
  return {std::move(name), values, std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_number(n, at, min_value, max_value); },
          [=](const Config& c) -> std::optional<std::string> { return format_config_number(get(const_cast<Config&>(c))); }};
}

template <class Config, class Get>
ConfigKey<Config> int_key(std::string name, Get get, int min_value, std::string doc) {
  return {std::move(name), "integer >= " + std::to_string(min_value), std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) {
            get(c) = static_cast<int>(read_config_integer(n, at, min_value, std::numeric_limits<int>::max()));
          },
          [=](const Config& c) -> std::optional<std::string> { return std::to_string(get(const_cast<Config&>(c))); }};
}

template <class Config, class Get>
ConfigKey<Config> bool_key(std::string name, Get get, std::string doc) {
  return {std::move(name), "true \\| false", std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_bool(n, at); },
          [=](const Config& c) -> std::optional<std::string> { return get(const_cast<Config&>(c)) ? "true" : "false"; }};
}

// A string; `empty_word` is written for an empty value (e.g. "none").
template <class Config, class Get>
ConfigKey<Config> string_key(std::string name, Get get, std::string values, std::string empty_word, std::string doc) {
  return {std::move(name), std::move(values), std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_string(n, at); },
          [=](const Config& c) -> std::optional<std::string> {
            const std::string& v = get(const_cast<Config&>(c));
            return v.empty() ? empty_word : v;
          }};
}

template <class Config, class T, class Get>
ConfigKey<Config> enum_key(std::string name, Get get, std::vector<std::pair<std::string, T>> words, std::string doc) {
  std::string values;
  for (const auto& [w, _] : words) values += (values.empty() ? "" : " \\| ") + w;
  std::string expected;
  for (std::size_t i = 0; i < words.size(); ++i)
    expected += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i].first;
  return {std::move(name), values, std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) {
            const std::string s = read_config_string(n, at);
            for (const auto& [w, v] : words)
              if (w == s) {
                get(c) = v;
                return;
              }
            throw at.error("expected " + expected + ", got '" + s + "'");
          },
          [=](const Config& c) -> std::optional<std::string> {
            const T v = get(const_cast<Config&>(c));
            for (const auto& [w, x] : words)
              if (x == v) return w;
            return "?";
          }};
}

// A number or a word meaning "off" (`none`, or e.g. `kept`), held as std::optional<double>.
// `min_value` (exclusive; -kNoMax = any) and `unit` (e.g. "[m]") shape the error wording.
template <class Config, class Get>
ConfigKey<Config> optional_number_key(std::string name, Get get, std::string off_word, double min_value,
                                      std::string unit, std::string doc) {
  std::string values = "number";
  if (min_value > -kNoMax) values += " > " + format_config_number(min_value);
  values += " \\| " + off_word;
  return {std::move(name), values, std::move(doc),
          [=](const YAML::Node& n, const KeyContext& at, Config& c) {
            std::optional<double>& v = get(c);
            if ((off_word == "none" && is_none_word(n)) || (n.IsScalar() && n.Scalar() == off_word)) {
              v.reset();
              return;
            }
            const double x = read_config_number(n, at, -kNoMax, kNoMax);
            if (!(x > min_value))
              throw at.error("must be > " + format_config_number(min_value) + (unit.empty() ? "" : " " + unit) + " or " + off_word);
            v = x;
          },
          [=](const Config& c) -> std::optional<std::string> {
            const std::optional<double>& v = get(const_cast<Config&>(c));
            return v ? format_config_number(*v) : off_word;
          }};
}

}  // namespace nova
