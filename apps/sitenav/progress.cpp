#include "progress.hpp"

#include <cmath>
#include <utility>

namespace sitenav::cli {

namespace {
std::string duration(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  const long total = std::lround(s);
  if (total < 60)
    std::snprintf(buf, sizeof buf, "%ld s", total);
  else if (total < 3600)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", total / 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", total / 3600, (total % 3600) / 60);
  return buf;
}
}  // namespace

std::string progressText(int done, int total, double elapsed_s, const std::string& unit) {
  const double rate = elapsed_s > 0.0 ? done / elapsed_s : 0.0;
  const double left = rate > 0.0 ? (total - done) / rate : INFINITY;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d/%d %s (%d %%), %.1f %s/s, %s left", done, total, unit.c_str(),
                total > 0 ? static_cast<int>(100LL * done / total) : 100, rate, unit.c_str(),
                done >= total ? "0 s" : duration(left).c_str());
  return buf;
}

ProgressReporter::ProgressReporter(std::FILE* out, bool tty, std::string label, std::string unit)
    : out_(out), tty_(tty), label_(std::move(label)), unit_(std::move(unit)) {}

void ProgressReporter::update(int done, int total) {
  const Clock::time_point now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    // At most ten redraws a second: a fast job must not spend its time on the terminal.
    if (done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    // Pad so that a shorter line overwrites a longer one.
    std::fprintf(out_, "\r%-70s", progressText(done, total, elapsed, unit_).c_str());
    if (done >= total) std::fputc('\n', out_);
    std::fflush(out_);
    return;
  }
  const int tenths = total > 0 ? static_cast<int>(10LL * done / total) : 10;
  if (tenths <= tenths_shown_) return;
  tenths_shown_ = tenths;
  std::fprintf(out_, "%s: %s\n", label_.c_str(), progressText(done, total, elapsed, unit_).c_str());
  std::fflush(out_);
}

}  // namespace sitenav::cli
