#pragma once
// A live progress line for long commands (`nova track` over many sequences): on a terminal it
// redraws one stderr line in place, at most 5 times a second (done/total, rate, ETA); in logs and
// CI (stderr not a terminal) it prints nothing, so logs keep only the commands' summaries.
#include <chrono>
#include <string>

namespace nova::cli {

class ProgressLine {
 public:
  // `unit` names what is counted ("frames"); disabled (or not a terminal): every call is a no-op.
  ProgressLine(std::string title, long total, std::string unit, bool enabled);
  ~ProgressLine();  // ends the line (finish)
  // `done` units of `total` finished; `what` says what is being worked on ("sequence 0007").
  void update(long done, const std::string& what);
  void finish();

 private:
  std::string title_, unit_;
  long total_;
  bool live_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace nova::cli
