#pragma once
// A folder under the system temp directory, named after the process, removed (with what is in it)
// when the object goes out of scope — for commands that need scratch files (benchmarks).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace nova::cli {

class ScopedTempDir {
 public:
  explicit ScopedTempDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
  ~ScopedTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace nova::cli
