// nova — open-vocabulary 3D multi-object tracking. Dispatches to the registered subcommands.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "cli.hpp"
#include "lm_module.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"

namespace {

void print_usage() {
  std::printf("usage: nova <command> [options]\n\ncommands:\n");
  for (const auto& [name, cmd] : nova::cli::all_commands("")) std::printf("  %-10s %s\n", name.c_str(), cmd.summary.c_str());
  std::printf("\n`nova <command> --help` describes each command's options.\n");
}

// One error line of at most 300 characters, `prefix` ("nova track: error: ") included: a hostile
// 10 MB field must not become a 10 MB line.
std::string one_short_line(const std::string& prefix, const char* what) {
  std::string s(what);
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  constexpr size_t kMax = 300;
  const size_t room = kMax > prefix.size() + 60 ? kMax - prefix.size() : 60;
  if (s.size() > room) s = s.substr(0, room - 40) + " ... (" + std::to_string(s.size()) + " characters in all)";
  return prefix + s;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc malloc hands MB-sized tensor buffers back to the kernel on every free and faults them in
  // again on the next allocation (~20 % of a training step, ~30 % of the bf16 fast path): serve
  // blocks up to 32 MiB from the heap, trim it only above 1 GiB free, and grow it 256 MiB at a time.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  // A scorer this binary does not hold (`lm`) comes from the language-model module.
  nova::set_scorer_loader([] { return nova::cli::load_lm_module(); });
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  try {
    const nova::cli::Command* cmd = nova::cli::find_command("", argv[1]);
    if (cmd == nullptr) {
      const std::string& why = nova::cli::load_lm_module();
      std::fprintf(stderr, "nova: unknown command '%s' (see nova --help)%s%s\n", argv[1],
                   why.empty() ? "" : "; the language-model commands are unavailable: ", why.c_str());
      return 2;
    }
    return cmd->run(argc - 2, argv + 2);
  } catch (const nova::Error& e) {
    std::fprintf(stderr, "%s\n", one_short_line("nova " + std::string(argv[1]) + ": error: ", e.what()).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "nova %s: error: out of memory\n", argv[1]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", one_short_line("nova " + std::string(argv[1]) + ": error: ", e.what()).c_str());
    return 2;
  }
}
