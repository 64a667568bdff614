#include "lm_module.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "nova/api/lm_module_loader.hpp"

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
  return open_lm_module(lm_module_path());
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
