#include "nova/api/lm_module_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace nova {
namespace {

namespace fs = std::filesystem;

// The folder of the shared library this function is compiled into (libnova_api.so).
fs::path this_library_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&this_library_dir), &info) == 0 || info.dli_fname == nullptr) return ".";
  return fs::path(info.dli_fname).parent_path();
}

std::string try_load() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("NOVA_LM_MODULE"); env && *env) {
    candidates.emplace_back(env);
  } else {
    const fs::path dir = this_library_dir();
    candidates = {dir / "apps" / "nova" / "libnova_lm.so", dir / "nova" / "libnova_lm.so"};
  }
  std::string looked;
  for (const fs::path& p : candidates) {
    std::error_code ec;
    looked += (looked.empty() ? "" : ", ") + p.string();
    if (fs::is_regular_file(p, ec)) return open_lm_module(p.string());
  }
  return "the language-model module libnova_lm.so was not found (looked for " + looked +
         "; set NOVA_LM_MODULE to its path)";
}

}  // namespace

std::string open_lm_module(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    return "the language-model module libnova_lm.so is missing (looked for " + path + ")";
  // RTLD_GLOBAL: libtorch's own plugins resolve against what the module brought in.
  if (dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    const char* why = dlerror();
    return "cannot load the language-model module " + path + ": " + (why ? why : "unknown error");
  }
  return "";
}

const std::string& load_lm_module_for_api() {
  static const std::string outcome = try_load();
  return outcome;
}

}  // namespace nova
