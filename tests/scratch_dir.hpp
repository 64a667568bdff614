#pragma once
// A fresh folder under the system temp dir for one test, removed with all it holds at the end.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace nova::testing {

struct ScratchDir {
  const std::filesystem::path path;
  explicit ScratchDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / ("nova_test_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  // Writes `content` (bytes as given) to path/name and returns that path.
  std::string write(const std::string& name, const std::string& content) const {
    const auto p = path / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
};

}  // namespace nova::testing
