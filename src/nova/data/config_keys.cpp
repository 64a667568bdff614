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

std::string format_config_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool is_none_word(const YAML::Node& n) {
  return n.IsNull() || (n.IsScalar() && (n.Scalar() == "none" || n.Scalar() == "None"));
}

double read_config_number(const YAML::Node& n, const KeyContext& at, double min_value, double max_value) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw at.error("expected a number, got '" + shown(n) + "'");
  }
  if (!std::isfinite(v)) throw at.error("must be finite");
  if (min_value > -kNoMax && max_value < kNoMax && (v < min_value || v > max_value))
    throw at.error("must be in [" + format_config_number(min_value) + ", " + format_config_number(max_value) + "]");
  if (v < min_value) throw at.error("must be >= " + format_config_number(min_value));
  if (v > max_value) throw at.error("must be <= " + format_config_number(max_value));
  return v;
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
