#pragma once
/// \file Progress of long jobs on stderr: on a terminal one line rewritten in place (`\r`) with
/// the count, the rate and the time left; otherwise (a log, a pipe) one line at every tenth.
#include <chrono>
#include <cstdio>
#include <string>

namespace sitenav::cli {

/// "37/100 runs (37 %), 4.1 runs/s, 15 s left" after `done` of `total` in `elapsed_s`.
std::string progressText(int done, int total, double elapsed_s, const std::string& unit);

class ProgressReporter {
 public:
  /// `tty`: rewrite one line; otherwise print a line, starting with `label`, whenever a further
  /// tenth of the total is done.
  ProgressReporter(std::FILE* out, bool tty, std::string label, std::string unit);
  /// After each finished item (calls must be serialised).
  void update(int done, int total);

 private:
  using Clock = std::chrono::steady_clock;
  std::FILE* out_;
  bool tty_;
  std::string label_;
  std::string unit_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
  int tenths_shown_ = 0;
};

}  // namespace sitenav::cli
