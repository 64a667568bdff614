// `nova bench <name>`: runs a benchmark registered with NOVA_SUBCOMMAND("bench", name, ...)
// (kinematic: bench_kinematic.cpp; lm: the language-model scorer's benchmark).
#include <cstdio>
#include <string>

#include "cli.hpp"

namespace {

void print_benchmarks() {
  std::printf("usage: nova bench <benchmark> [options]\n\nbenchmarks:\n");
  for (const auto& [name, cmd] : nova::cli::all_commands("bench"))
    std::printf("  %-12s %s\n", name.c_str(), cmd.summary.c_str());
  std::printf("\n`nova bench <benchmark> --help` describes its options.\n");
}

int run_bench(int argc, char** argv) {
  if (argc < 1 || std::string(argv[0]) == "--help" || std::string(argv[0]) == "-h") {
    print_benchmarks();
    return argc < 1 ? 2 : 0;
  }
  const nova::cli::Command* cmd = nova::cli::find_command("bench", argv[0]);
  if (cmd == nullptr) {
    std::fprintf(stderr, "nova bench: unknown benchmark '%s' (see nova bench --help)\n", argv[0]);
    return 2;
  }
  return cmd->run(argc - 1, argv + 1);
}

}  // namespace

NOVA_COMMAND("bench", "benchmarks: tracker frames/s, scorer throughput (nova bench --help)", run_bench);
