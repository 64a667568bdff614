#pragma once
// nova::Error — the one exception type for bad input, I/O and config problems.
// Its message is a single line with context, e.g. "0003.txt:17: expected 15 fields, got 9".
// The CLI prints it and exits with code 2. Invariants use NOVA_ASSERT (a bug, not bad input).
#include <stdexcept>
#include <string>

namespace nova {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// An error that must end the whole run, not only the frame it happened in — a model whose output
// is NaN would otherwise be skipped frame after frame. The tracker lets it through where it counts
// other scorer failures and goes on.
class FatalError : public Error {
 public:
  using Error::Error;
};

// "path:line: message" (line <= 0 omits the line).
Error error_at(const std::string& path, long line, const std::string& message);

[[noreturn]] void assert_fail(const char* expr, const char* file, int line);

}  // namespace nova

#define NOVA_ASSERT(cond) ((cond) ? (void)0 : ::nova::assert_fail(#cond, __FILE__, __LINE__))
