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
//
// A nested mapping is a table of its own, read through block_key (noise: {p0, q, r}); per-class
// blocks (classes: {label: {...}}) are read by the section with its class table, as
// track/tracker_config.cpp does. Cross-key checks stay with the section, after the table.
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"  // check_known_keys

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
  // "where.key": the `where` of the keys of a mapping under this key.
  std::string inner() const { return where.empty() ? key : where + "." + key; }
};

// The values a number key takes: [min, max], either end open ("> 0", "in [0, 1)").
//   NumberRange{.min = 0, .open_min = true}          > 0
//   NumberRange{.min = 0, .max = 1, .open_max = true}  in [0, 1)
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity(), max = std::numeric_limits<double>::infinity();
  bool open_min = false, open_max = false;
  bool contains(double v) const { return (open_min ? v > min : v >= min) && (open_max ? v < max : v <= max); }
  std::string text() const;  // "in [0, 1]", ">= 0", "> 0", "<= 1", "in [0, 1)"; "" for any number
};

// Reference tables of sections parsed in modules the `nova` binary loads on demand (the LM module
// registers `lm:`), for `nova config keys`: section name → {title line, Markdown table}.
struct ConfigReference {
  std::string title;                   // e.g. "`lm:` — the language-model scorer"
  std::function<std::string()> table;  // the Markdown table
};
std::map<std::string, ConfigReference>& config_reference_registry();

// Readers with nova's one error wording. Numbers are finite.
double read_config_number(const YAML::Node& n, const KeyContext& at, double min_value, double max_value);
double read_config_number(const YAML::Node& n, const KeyContext& at, const NumberRange& range);
long long read_config_integer(const YAML::Node& n, const KeyContext& at, long long min_value, long long max_value);
unsigned long long read_config_unsigned(const YAML::Node& n, const KeyContext& at);  // any 64-bit value >= 0
// An int: "must be in [1, 6]" when both bounds are set, else as read_config_integer words it.
int read_config_int(const YAML::Node& n, const KeyContext& at, int min_value, int max_value);
bool read_config_bool(const YAML::Node& n, const KeyContext& at);
std::string read_config_string(const YAML::Node& n, const KeyContext& at);
// "none" / "None" / ~ as a value.
bool is_none_word(const YAML::Node& n);
std::string format_config_number(double v);  // as the dump prints it (ostream default, 6 digits)
// The keys a section allows, for check_known_keys: its tables' names and the sub-sections its
// parser reads itself, in order.
std::vector<std::string> joined_names(std::initializer_list<std::vector<std::string>> lists);
// A row of a reference table: "| `key` | values | default | doc |\n".
std::string reference_row(const std::string& key, const std::string& values, const std::string& default_text,
                          const std::string& doc);
// The row of a key whose value is a mapping with its own rows below ("key.sub").
std::string block_reference_row(const std::string& key, const std::string& doc);

// A key's value with its type, for writers other than the dump (`nova train` writes its
// settings as JSON): a scalar, a list, or a mapping's keys in table order.
// (A named struct, not std::pair: clang rejects std::pair's traits over the incomplete ConfigValue.)
struct ConfigField;
using ConfigFields = std::vector<ConfigField>;
struct ConfigValue {
  std::variant<bool, long long, unsigned long long, double, std::string, std::vector<std::string>, std::vector<double>,
               ConfigFields>
      v;
};
struct ConfigField {
  ConfigField(std::string name, ConfigValue value) : first(std::move(name)), second(std::move(value)) {}
  std::string first;   // the key
  ConfigValue second;  // its value
};

template <class Config>
struct ConfigKey {
  std::string name;
  std::string values;  // the type and range or the words, e.g. "number >= 0", "hungarian | greedy"
  std::string doc;     // one line: what the key does (units in brackets)
  std::function<void(const YAML::Node&, const KeyContext&, Config&)> read;
  // The value as written in a preset; nullopt = left out of the dump (e.g. an empty list).
  std::function<std::optional<std::string>(const Config&)> write;
  // The value with its type (nullptr: none, the key is left out of ConfigKeys::values).
  std::function<ConfigValue(const Config&)> value = nullptr;
  // A mapping's own reference rows, under "prefix" (e.g. "noise."), from the defaults given.
  std::function<std::string(const Config& defaults, const std::string& prefix)> rows = nullptr;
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
  // Reads `node`, a mapping of this table's keys only (any other key is an error).
  void apply_block(const YAML::Node& node, const std::string& path, const std::string& where, Config& config) const {
    check_known_keys(node, path, where, names());
    apply(node, path, where, config);
  }
  // "indent key: value\n" per key, in table order.
  std::string write(const Config& config, const std::string& indent) const {
    std::string out;
    for (const auto& k : keys_)
      if (auto v = k.write(config)) out += indent + k.name + ": " + *v + "\n";
    return out;
  }
  // "key: value, key: value" in table order: the inside of a flow mapping.
  std::string write_inline(const Config& config) const {
    std::string out;
    for (const auto& k : keys_)
      if (auto v = k.write(config)) out += (out.empty() ? "" : ", ") + k.name + ": " + *v;
    return out;
  }
  // The typed values of the keys that have one, in table order.
  ConfigFields values(const Config& config) const {
    ConfigFields out;
    for (const auto& k : keys_)
      if (k.value) out.emplace_back(k.name, k.value(config));
    return out;
  }
  // Markdown table rows "| `key` | values | default | doc |" (defaults from Config{} unless given);
  // a mapping's row is followed by its keys' rows ("prefix.key.sub").
  std::string reference_rows(const std::string& prefix = "", const Config& defaults = Config{}) const {
    std::string out;
    for (const auto& k : keys_) {
      if (k.rows) {
        out += block_reference_row(prefix + k.name, k.doc) + k.rows(defaults, prefix + k.name + ".");
        continue;
      }
      const auto d = k.write(defaults);
      out += reference_row(prefix + k.name, k.values, d ? "`" + *d + "`" : "(none)", k.doc);
    }
    return out;
  }

 private:
  std::vector<ConfigKey<Config>> keys_;
};

// ---- Key makers. `get` is a callable Config& -> T& (a lambda naming the field). ----

namespace config_keys_detail {
template <class T>
struct FixedSize : std::integral_constant<std::size_t, 0> {};  // a std::vector: any length
template <class T, std::size_t N>
struct FixedSize<std::array<T, N>> : std::integral_constant<std::size_t, N> {};

// A field's value as a ConfigValue: bool, signed or unsigned integer, number, string, lists.
template <class T>
ConfigValue value_of(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return {v};
  else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) return {static_cast<long long>(v)};
  else if constexpr (std::is_integral_v<T>) return {static_cast<unsigned long long>(v)};
  else if constexpr (std::is_floating_point_v<T>) return {static_cast<double>(v)};
  else if constexpr (std::is_convertible_v<T, std::string>) return {std::string(v)};
  else if constexpr (std::is_convertible_v<typename T::value_type, std::string>)
    return {std::vector<std::string>(v.begin(), v.end())};
  else return {std::vector<double>(v.begin(), v.end())};
}

template <class Config, class Get>
auto value_hook(Get get) {
  return [=](const Config& c) { return value_of(get(const_cast<Config&>(c))); };
}

// "[a, b, c]" with each element as `format` writes it.
template <class List, class Format>
std::string list_text(const List& list, Format format) {
  std::string o = "[";
  for (std::size_t i = 0; i < list.size(); ++i) o += (i ? ", " : "") + format(list[i]);
  return o + "]";
}

std::string integer_range_text(int min_value, int max_value);  // "in [1, 6]", ">= 0", "<= 9", "" (any int)
}  // namespace config_keys_detail

template <class Config, class Get>
ConfigKey<Config> number_key(std::string name, Get get, NumberRange range, std::string doc) {
  const std::string text = range.text();
  ConfigKey<Config> k{std::move(name), text.empty() ? "number" : "number " + text, std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_number(n, at, range); },
                      [=](const Config& c) -> std::optional<std::string> { return format_config_number(get(const_cast<Config&>(c))); }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

template <class Config, class Get>
ConfigKey<Config> number_key(std::string name, Get get, double min_value, double max_value, std::string doc) {
  return number_key<Config>(std::move(name), get, NumberRange{.min = min_value, .max = max_value}, std::move(doc));
}

// An integer in [min_value, max_value]; the int limits leave that side unbounded.
template <class Config, class Get>
ConfigKey<Config> int_key(std::string name, Get get, int min_value, int max_value, std::string doc) {
  using T = std::remove_reference_t<decltype(get(std::declval<Config&>()))>;
  const std::string text = config_keys_detail::integer_range_text(min_value, max_value);
  ConfigKey<Config> k{std::move(name), text.empty() ? "integer" : "integer " + text, std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        get(c) = static_cast<T>(read_config_int(n, at, min_value, max_value));
                      },
                      [=](const Config& c) -> std::optional<std::string> { return std::to_string(get(const_cast<Config&>(c))); }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

// An integer >= min_value (and <= the int limit).
template <class Config, class Get>
ConfigKey<Config> int_key(std::string name, Get get, int min_value, std::string doc) {
  return int_key<Config>(std::move(name), get, min_value, std::numeric_limits<int>::max(), std::move(doc));
}

// A 64-bit unsigned integer (e.g. a seed), any value >= 0.
template <class Config, class Get>
ConfigKey<Config> uint64_key(std::string name, Get get, std::string doc) {
  ConfigKey<Config> k{std::move(name), "integer >= 0", std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_unsigned(n, at); },
                      [=](const Config& c) -> std::optional<std::string> { return std::to_string(get(const_cast<Config&>(c))); }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

template <class Config, class Get>
ConfigKey<Config> bool_key(std::string name, Get get, std::string doc) {
  ConfigKey<Config> k{std::move(name), "true \\| false", std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_bool(n, at); },
                      [=](const Config& c) -> std::optional<std::string> { return get(const_cast<Config&>(c)) ? "true" : "false"; }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

// A string; `empty_word` is written for an empty value (e.g. "none"); "" leaves it out.
template <class Config, class Get>
ConfigKey<Config> string_key(std::string name, Get get, std::string values, std::string empty_word, std::string doc) {
  ConfigKey<Config> k{std::move(name), std::move(values), std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) { get(c) = read_config_string(n, at); },
                      [=](const Config& c) -> std::optional<std::string> {
                        const std::string& v = get(const_cast<Config&>(c));
                        if (v.empty() && empty_word.empty()) return std::nullopt;
                        return v.empty() ? empty_word : v;
                      }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

// A list of strings (std::vector<std::string>); written as [a, b].
template <class Config, class Get>
ConfigKey<Config> string_list_key(std::string name, Get get, std::string doc) {
  ConfigKey<Config> k{std::move(name), "list of strings", std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        if (!n.IsSequence()) throw at.error("expected a list of strings");
                        std::vector<std::string> out;
                        for (std::size_t i = 0; i < n.size(); ++i) {
                          const std::string key = at.key + "[" + std::to_string(i) + "]";
                          out.push_back(read_config_string(n[i], KeyContext{at.path, at.where, key}));
                        }
                        get(c) = std::move(out);
                      },
                      [=](const Config& c) -> std::optional<std::string> {
                        return config_keys_detail::list_text(get(const_cast<Config&>(c)), [](const std::string& s) { return s; });
                      }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

// A list of numbers in `range`: a std::vector<double> (any length) or a std::array<double, N>
// (exactly N). An element's error names it: "noise.q[3]: must be > 0".
template <class Config, class Get>
ConfigKey<Config> number_list_key(std::string name, Get get, NumberRange range, std::string doc) {
  using List = std::remove_reference_t<decltype(get(std::declval<Config&>()))>;
  constexpr std::size_t fixed = config_keys_detail::FixedSize<List>::value;
  const std::string text = range.text();
  const std::string what = fixed ? std::to_string(fixed) + " numbers" : "list of numbers";
  ConfigKey<Config> k{std::move(name), what + (text.empty() ? "" : " " + text), std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        if (!n.IsSequence()) throw at.error(fixed ? "expected a list of " + what : "expected a " + what);
                        if (fixed && n.size() != fixed)
                          throw at.error("expected " + std::to_string(fixed) + " values, got " + std::to_string(n.size()));
                        List out{};
                        if constexpr (!fixed) out.resize(n.size());
                        for (std::size_t i = 0; i < n.size(); ++i) {
                          const std::string key = at.key + "[" + std::to_string(i) + "]";
                          out[i] = read_config_number(n[i], KeyContext{at.path, at.where, key}, range);
                        }
                        get(c) = out;
                      },
                      [=](const Config& c) -> std::optional<std::string> {
                        return config_keys_detail::list_text(get(const_cast<Config&>(c)), format_config_number);
                      }};
  k.value = config_keys_detail::value_hook<Config>(get);
  return k;
}

template <class Config, class T, class Get>
ConfigKey<Config> enum_key(std::string name, Get get, std::vector<std::pair<std::string, T>> words, std::string doc) {
  std::string values;
  for (const auto& [w, _] : words) values += (values.empty() ? "" : " \\| ") + w;
  std::string expected;
  for (std::size_t i = 0; i < words.size(); ++i)
    expected += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i].first;
  auto word_of = [=](const Config& c) -> std::string {
    const T v = get(const_cast<Config&>(c));
    for (const auto& [w, x] : words)
      if (x == v) return w;
    return "?";
  };
  ConfigKey<Config> k{std::move(name), values, std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        const std::string s = read_config_string(n, at);
                        for (const auto& [w, v] : words)
                          if (w == s) {
                            get(c) = v;
                            return;
                          }
                        throw at.error("expected " + expected + ", got '" + s + "'");
                      },
                      [=](const Config& c) -> std::optional<std::string> { return word_of(c); }};
  k.value = [=](const Config& c) { return ConfigValue{word_of(c)}; };
  return k;
}

// An enum's words from its own to_string (found by argument-dependent lookup), in the order given.
template <class T>
std::vector<std::pair<std::string, T>> enum_words(std::initializer_list<T> values) {
  std::vector<std::pair<std::string, T>> words;
  for (T v : values) words.emplace_back(to_string(v), v);
  return words;
}

// A number or a word meaning "off" (`none`, or e.g. `kept`), held as std::optional<double>.
// `min_value` (exclusive; -kNoMax = any) and `unit` (e.g. "[m]") shape the error wording.
template <class Config, class Get>
ConfigKey<Config> optional_number_key(std::string name, Get get, std::string off_word, double min_value,
                                      std::string unit, std::string doc) {
  std::string values = "number";
  if (min_value > -kNoMax) values += " > " + format_config_number(min_value);
  values += " \\| " + off_word;
  ConfigKey<Config> k{std::move(name), values, std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        std::optional<double>& v = get(c);
                        if ((off_word == "none" && is_none_word(n)) || (n.IsScalar() && n.Scalar() == off_word)) {
                          v.reset();
                          return;
                        }
                        const double x = read_config_number(n, at, -kNoMax, kNoMax);
                        if (!(x > min_value))
                          throw at.error("must be > " + format_config_number(min_value) + (unit.empty() ? "" : " " + unit) +
                                         " or " + off_word);
                        v = x;
                      },
                      [=](const Config& c) -> std::optional<std::string> {
                        const std::optional<double>& v = get(const_cast<Config&>(c));
                        return v ? format_config_number(*v) : off_word;
                      }};
  k.value = [=](const Config& c) {
    const std::optional<double>& v = get(const_cast<Config&>(c));
    return v ? ConfigValue{*v} : ConfigValue{off_word};
  };
  return k;
}

// A mapping read by a table of its own (its unknown keys are errors), e.g. `noise: {p0, q, r}`;
// `get` names the struct it fills. Written as a flow mapping; its reference rows follow its own.
template <class Config, class Sub, class Get>
ConfigKey<Config> block_key(std::string name, Get get, ConfigKeys<Sub> keys, std::string doc) {
  ConfigKey<Config> k{std::move(name), "mapping", std::move(doc),
                      [=](const YAML::Node& n, const KeyContext& at, Config& c) {
                        keys.apply_block(n, at.path, at.inner(), get(c));
                      },
                      [=](const Config& c) -> std::optional<std::string> {
                        return "{" + keys.write_inline(get(const_cast<Config&>(c))) + "}";
                      }};
  k.value = [=](const Config& c) { return ConfigValue{keys.values(get(const_cast<Config&>(c)))}; };
  k.rows = [=](const Config& defaults, const std::string& prefix) {
    return keys.reference_rows(prefix, get(const_cast<Config&>(defaults)));
  };
  return k;
}

}  // namespace nova
