#pragma once
// Sends stdout to /dev/null while alive: a command that runs others (crossval runs eval, ablate
// runs crossval) prints one table of its own instead of theirs.
#include <cstdio>

#include <fcntl.h>
#include <unistd.h>

namespace nova::cli {

class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = dup(1);
    const int null_fd = open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null_fd >= 0) dup2(null_fd, 1);
    if (null_fd >= 0) close(null_fd);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      dup2(saved_, 1);
      close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace nova::cli
