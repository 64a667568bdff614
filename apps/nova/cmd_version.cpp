// `nova version`: prints the version and which optional parts were built.
#include <cstdio>

#include "cli.hpp"
#include "lm_module.hpp"
#include "nova/version.hpp"

namespace {
int run_version(int argc, char** argv) {
  nova::cli::Args args("version", "Print nova's version and build options.");
  if (!args.parse(argc, argv)) return 0;
#ifdef NOVA_WITH_TORCH
  // Only looked for, not loaded: `version` must start as fast as any command that needs no tensor.
  std::printf("nova %s (language-model scorer: built, loaded on demand from %s)\n", nova::kVersion,
              nova::cli::lm_module_path().c_str());
#else
  std::printf("nova %s (language-model scorer: not built, libtorch missing)\n", nova::kVersion);
#endif
  return 0;
}
}  // namespace

NOVA_COMMAND("version", "print version and build options", run_version);
