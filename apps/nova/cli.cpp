#include "cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "lm_module.hpp"
#include "nova/core/error.hpp"

namespace nova::cli {

Args::Args(std::string command, std::string summary) : command_(std::move(command)), summary_(std::move(summary)) {}

Args& Args::flag(const std::string& name, const std::string& help) {
  specs_.push_back({name, "", help, std::nullopt, false, true});
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   std::optional<std::string> default_value, bool required) {
  specs_.push_back({name, value_name, help, std::move(default_value), required, false});
  return *this;
}

const Args::Spec* Args::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

bool Args::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(help().c_str(), stdout);
      return false;
    }
    if (a.rfind("--", 0) != 0) throw Error("unexpected argument '" + a + "' (see --help)");
    std::string name = a.substr(2), value;
    bool has_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Spec* s = find(name);
    if (!s) throw Error("unknown option '--" + name + "' (see --help)");
    if (s->is_flag) {
      if (has_value) throw Error("--" + name + " takes no value");
      values_[name] = "1";
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) throw Error("--" + name + " needs a value <" + s->value_name + ">");
      value = argv[++i];
    }
    values_[name] = value;
  }
  for (const auto& s : specs_)
    if (s.required && !values_.count(s.name))
      throw Error("missing required option --" + s.name + " (see --help)");
  return true;
}

bool Args::has(const std::string& name) const {
  const Spec* s = find(name);
  NOVA_ASSERT(s != nullptr);
  return values_.count(name) || s->default_value.has_value();
}

std::string Args::get(const std::string& name) const {
  const Spec* s = find(name);
  NOVA_ASSERT(s != nullptr);
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  if (s->default_value) return *s->default_value;
  throw Error("option --" + name + " is required here");
}

double Args::get_double(const std::string& name) const {
  const std::string v = get(name);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') throw Error("--" + name + ": not a number: '" + v.substr(0, 60) + "'");
  if (!std::isfinite(d)) throw Error("--" + name + ": must be a finite number, got '" + v.substr(0, 60) + "'");
  return d;
}

int Args::get_int(const std::string& name) const {
  const std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  const long long d = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') throw Error("--" + name + ": not an integer: '" + v.substr(0, 60) + "'");
  // Never cut to 32 bits: --epochs 99999999999 must not run 1215752191 epochs.
  if (errno == ERANGE || d > std::numeric_limits<int>::max() || d < std::numeric_limits<int>::min())
    throw Error("--" + name + ": " + v.substr(0, 60) + " is out of range (at most " +
                std::to_string(std::numeric_limits<int>::max()) + ")");
  return static_cast<int>(d);
}

bool Args::get_flag(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::help() const {
  std::string h = "usage: nova " + command_ + " [options]\n\n" + summary_ + "\n\noptions:\n";
  for (const auto& s : specs_) {
    std::string left = "  --" + s.name + (s.is_flag ? "" : " <" + s.value_name + ">");
    if (left.size() < 30) left.resize(30, ' ');
    else left += "\n" + std::string(30, ' ');
    h += left + s.help;
    if (s.default_value) h += " (default: " + *s.default_value + ")";
    if (s.required) h += " (required)";
    h += "\n";
  }
  h += "  --help                      show this help\n";
  return h;
}

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> r;
  return r;
}

Registrar::Registrar(const std::string& name, const std::string& summary, CommandFn fn) {
  registry()[name] = Command{name, summary, std::move(fn)};
}

std::map<std::string, Command>& group_registry(const std::string& group) {
  static std::map<std::string, std::map<std::string, Command>> r;
  return r[group];
}

GroupRegistrar::GroupRegistrar(const std::string& group, const std::string& name, const std::string& summary,
                               CommandFn fn) {
  group_registry(group)[name] = Command{name, summary, std::move(fn)};
}

const Command* find_command(const std::string& group, const std::string& name) {
  auto& r = group.empty() ? registry() : group_registry(group);
  auto it = r.find(name);
  if (it == r.end() && load_lm_module().empty()) it = r.find(name);
  return it == r.end() ? nullptr : &it->second;
}

const std::map<std::string, Command>& all_commands(const std::string& group) {
  load_lm_module();  // a failure only means its commands are not listed
  return group.empty() ? registry() : group_registry(group);
}

int run_command(const std::string& group, const std::string& name, std::vector<std::string> args) {
  const Command* cmd = find_command(group, name);
  if (cmd == nullptr) {
    const std::string& why = load_lm_module();
    throw Error("command '" + (group.empty() ? name : group + " " + name) + "' is not built into this binary" +
                (why.empty() ? "" : " (" + why + ")"));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::fflush(stdout);  // keep the caller's output before the command's
  return cmd->run(static_cast<int>(argv.size()), argv.data());
}

}  // namespace nova::cli
