#include "progress_line.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace nova::cli {

ProgressLine::ProgressLine(std::string title, long total, std::string unit, bool enabled)
    : title_(std::move(title)), unit_(std::move(unit)), total_(total),
      live_(enabled && total > 0 && isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(long done, const std::string& what) {
  if (!live_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total_ && std::chrono::duration<double>(now - last_draw_).count() < 0.2) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;  // [units/s]
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;  // [s]
  char eta_text[32] = "?";
  if (std::isfinite(eta)) std::snprintf(eta_text, sizeof eta_text, "%.0f s", eta);
  std::fprintf(stderr, "\r%s: %ld/%ld %s (%3.0f %%), %.0f %s/s, ETA %s, %s\033[K", title_.c_str(), done, total_,
               unit_.c_str(), 100.0 * static_cast<double>(done) / static_cast<double>(total_), rate, unit_.c_str(),
               eta_text, what.c_str());
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!live_ || !drawn_) return;
  std::fputs("\r\033[K", stderr);  // the summary lines that follow replace it
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace nova::cli
