#include "lm_module.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace nova::cli {
namespace {

std::filesystem::path binary_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

std::string try_load() {
#ifndef NOVA_WITH_TORCH
  return "this nova was built without libtorch (NOVA_WITH_TORCH=OFF), so it has no language-model module";
#else
  const std::string path = lm_module_path();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return "the language-model module libnova_lm.so is missing (looked for " + path + ")";
  // RTLD_GLOBAL: libtorch's own plugins resolve against what the module brought in.
  if (dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    const char* why = dlerror();
    return "cannot load the language-model module " + path + ": " + (why ? why : "unknown error");
  }
  return "";
#endif
}

}  // namespace

std::string lm_module_path() {
  const auto dir = binary_dir();
  const auto beside = dir / "libnova_lm.so";
  std::error_code ec;
  if (std::filesystem::exists(beside, ec)) return beside.string();
  const auto installed = dir.parent_path() / "lib" / "nova" / "libnova_lm.so";
  if (std::filesystem::exists(installed, ec)) return installed.string();
  return beside.string();
}

const std::string& load_lm_module() {
  static const std::string outcome = try_load();
  return outcome;
}

}  // namespace nova::cli
