#pragma once
// The `nova` command line: a registry of subcommands and a small flag parser with --help.
// Each subcommand lives in its own cmd_<name>.cpp and registers itself with NOVA_COMMAND.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace nova::cli {

// Declarative flags: add them, parse argv, read values. "--flag value" and "--flag=value".
class Args {
 public:
  Args(std::string command, std::string summary);
  Args& flag(const std::string& name, const std::string& help);  // boolean switch
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               std::optional<std::string> default_value = std::nullopt, bool required = false);
  // Returns false when --help was asked (help printed to stdout). Throws nova::Error on bad flags.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;            // given on the command line (or has a default)
  std::string get(const std::string& name) const;     // value or default; throws if absent
  double get_double(const std::string& name) const;
  int get_int(const std::string& name) const;
  bool get_flag(const std::string& name) const;
  std::string help() const;

 private:
  struct Spec {
    std::string name, value_name, help;
    std::optional<std::string> default_value;
    bool required = false, is_flag = false;
  };
  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::map<std::string, std::string> values_;
  const Spec* find(const std::string& name) const;
};

using CommandFn = std::function<int(int argc, char** argv)>;
struct Command {
  std::string name, summary;
  CommandFn run;
};
std::map<std::string, Command>& registry();
struct Registrar {
  Registrar(const std::string& name, const std::string& summary, CommandFn fn);
};

// Second-level registries, e.g. group "eval" holds the protocols ("kitti", "nuscenes"), group
// "bench" the benchmarks ("kinematic", "lm"). A command looks its sub-name up here, so a new
// protocol or benchmark is one new file with NOVA_SUBCOMMAND and no edit elsewhere.
std::map<std::string, Command>& group_registry(const std::string& group);
struct GroupRegistrar {
  GroupRegistrar(const std::string& group, const std::string& name, const std::string& summary, CommandFn fn);
};

// The command `name` of `group` ("" for top level), loading the language-model module
// (lm_module.hpp) when it is not built into the binary itself; nullptr when it exists nowhere.
const Command* find_command(const std::string& group, const std::string& name);
// Every command of `group`, the language-model module's included (loaded for the listing).
const std::map<std::string, Command>& all_commands(const std::string& group);

// Runs a registered command in-process — group "" for a top-level command ("train"), else a
// sub-command ("eval", "kitti") — with its arguments only, as main passes them. Returns its exit
// code; throws nova::Error when the command is not built into this binary.
int run_command(const std::string& group, const std::string& name, std::vector<std::string> args);

}  // namespace nova::cli

#define NOVA_CONCAT_INNER(a, b) a##b
#define NOVA_CONCAT(a, b) NOVA_CONCAT_INNER(a, b)
#define NOVA_COMMAND(name, summary, fn) \
  static ::nova::cli::Registrar NOVA_CONCAT(nova_cmd_registrar_, __LINE__)(name, summary, fn)
#define NOVA_SUBCOMMAND(group, name, summary, fn) \
  static ::nova::cli::GroupRegistrar NOVA_CONCAT(nova_subcmd_registrar_, __LINE__)(group, name, summary, fn)
