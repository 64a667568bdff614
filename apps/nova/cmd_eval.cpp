// `nova eval --protocol NAME ...`: evaluates tracker output against ground truth. The protocols
// register themselves in group "eval" (eval_kitti.cpp: kitti, v2x; the nuScenes protocol in its
// own file); this command picks one, hands it the remaining options and reports the wall time.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "nova/core/error.hpp"

namespace {

std::string protocol_list() {
  std::string s;
  for (const auto& [name, cmd] : nova::cli::group_registry("eval")) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "(none built)" : s;
}

void print_eval_help() {
  std::printf("usage: nova eval --protocol <name> [options]\n\n"
              "Evaluate tracker results against ground truth. `nova eval --protocol <name> --help`\n"
              "lists that protocol's options.\n\nprotocols:\n");
  for (const auto& [name, cmd] : nova::cli::group_registry("eval"))
    std::printf("  %-10s %s\n", name.c_str(), cmd.summary.c_str());
}

int run_eval(int argc, char** argv) {
  std::string protocol;
  std::vector<char*> rest;
  bool help = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--protocol") {
      if (i + 1 >= argc) throw nova::Error("--protocol needs a value <name>");
      protocol = argv[++i];
    } else if (a.rfind("--protocol=", 0) == 0) {
      protocol = a.substr(11);
    } else {
      help = help || a == "--help" || a == "-h";
      rest.push_back(argv[i]);
    }
  }
  if (protocol.empty()) {
    if (help) {
      print_eval_help();
      return 0;
    }
    throw nova::Error("missing --protocol (one of: " + protocol_list() + ")");
  }
  auto& reg = nova::cli::group_registry("eval");
  const auto it = reg.find(protocol);
  if (it == reg.end())
    throw nova::Error("unknown protocol '" + protocol + "' (one of: " + protocol_list() + ")");
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = it->second.run(static_cast<int>(rest.size()), rest.data());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!help) std::fprintf(stderr, "nova eval: wall time %.3f s\n", wall);
  return rc;
}

}  // namespace

NOVA_COMMAND("eval", "evaluate tracking results (protocols: kitti, v2x, nuscenes)", run_eval);
