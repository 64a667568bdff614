#include "nova/data/config_keys.hpp"

namespace nova {
namespace {
std::string shown(const YAML::Node& n) {
  if (!n.IsScalar()) return "?";
  const std::string& s = n.Scalar();
  return s.size() <= 60 ? s : s.substr(0, 57) + "...";  // a hostile 10 MB value is not echoed whole
}
}  // namespace

std::map<std::string, ConfigReference>& config_reference_registry() {
  static std::map<std::string, ConfigReference> r;
  return r;
}

std::vector<std::string> joined_names(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> out;
  for (const auto& l : lists) out.insert(out.end(), l.begin(), l.end());
  return out;
}

std::string NumberRange::text() const {
  const bool lo = min > -kNoMax, hi = max < kNoMax;
  if (lo && hi)
    return std::string("in ") + (open_min ? "(" : "[") + format_config_number(min) + ", " + format_config_number(max) +
           (open_max ? ")" : "]");
  if (lo) return (open_min ? "> " : ">= ") + format_config_number(min);
  if (hi) return (open_max ? "< " : "<= ") + format_config_number(max);
  return "";
}

namespace config_keys_detail {
std::string integer_range_text(int min_value, int max_value) {
  const bool lo = min_value > std::numeric_limits<int>::min(), hi = max_value < std::numeric_limits<int>::max();
  if (lo && hi) return "in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
  if (lo) return ">= " + std::to_string(min_value);
  if (hi) return "<= " + std::to_string(max_value);
  return "";
}
}  // namespace config_keys_detail

std::string reference_row(const std::string& key, const std::string& values, const std::string& default_text,
                          const std::string& doc) {
  return "| `" + key + "` | " + values + " | " + default_text + " | " + doc + " |\n";
}

std::string block_reference_row(const std::string& key, const std::string& doc) {
  return reference_row(key, "mapping", "(keys below)", doc);
}

std::string format_config_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool is_none_word(const YAML::Node& n) {
  return n.IsNull() || (n.IsScalar() && (n.Scalar() == "none" || n.Scalar() == "None"));
}

double read_config_number(const YAML::Node& n, const KeyContext& at, const NumberRange& range) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw at.error("expected a number, got '" + shown(n) + "'");
  }
  if (!std::isfinite(v)) throw at.error("must be finite");
  if (!range.contains(v)) throw at.error("must be " + range.text());
  return v;
}

double read_config_number(const YAML::Node& n, const KeyContext& at, double min_value, double max_value) {
  return read_config_number(n, at, NumberRange{.min = min_value, .max = max_value});
}

long long read_config_integer(const YAML::Node& n, const KeyContext& at, long long min_value, long long max_value) {
  long long v = 0;
  try {
    v = n.as<long long>();  // 64-bit, so a huge value is reported as too large, not cut to 32 bits
  } catch (const YAML::Exception&) {
    throw at.error("expected an integer, got '" + shown(n) + "'");
  }
  if (v < min_value) throw at.error("must be >= " + std::to_string(min_value));
  if (v > max_value) throw at.error("must be <= " + std::to_string(max_value));
  return v;
}

int read_config_int(const YAML::Node& n, const KeyContext& at, int min_value, int max_value) {
  const bool both = min_value > std::numeric_limits<int>::min() && max_value < std::numeric_limits<int>::max();
  const long long v = read_config_integer(n, at, both ? std::numeric_limits<long long>::min() : min_value,
                                          both ? std::numeric_limits<long long>::max() : max_value);
  if (v < min_value || v > max_value)
    throw at.error("must be " + config_keys_detail::integer_range_text(min_value, max_value));
  return static_cast<int>(v);
}

unsigned long long read_config_unsigned(const YAML::Node& n, const KeyContext& at) {
  try {
    return n.as<unsigned long long>();
  } catch (const YAML::Exception&) {
    throw at.error("expected an integer >= 0, got '" + shown(n) + "'");
  }
}

bool read_config_bool(const YAML::Node& n, const KeyContext& at) {
  if (n.IsScalar() && (n.Scalar() == "1" || n.Scalar() == "0")) return n.Scalar() == "1";  // `--scorer-opt bf16=0`
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw at.error("expected true or false, got '" + shown(n) + "'");
  }
}

std::string read_config_string(const YAML::Node& n, const KeyContext& at) {
  if (!n.IsScalar()) throw at.error("expected a string");
  return n.Scalar();
}

}  // namespace nova
