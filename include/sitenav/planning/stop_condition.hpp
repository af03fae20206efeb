#pragma once
/// \file When a planning query must stop (after OMPL's termination condition): one object that
/// every search of a query polls, holding the query's deadline and the caller's cancel hook.
/// The searches keep budgets of their own (expansions, a time budget per search); the stop
/// condition is the caller's and the deadline's, and a search stopped by it reports so.
#include <chrono>
#include <functional>
#include <utility>

namespace sitenav {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  StopCondition() = default;
  /// Stops at `deadline` or when `cancel` (optional) returns true.
  explicit StopCondition(Clock::time_point deadline, std::function<bool()> cancel = {})
      : deadline_(deadline), cancel_(std::move(cancel)) {}
  /// Stops only when `cancel` (optional) returns true.
  explicit StopCondition(std::function<bool()> cancel) : cancel_(std::move(cancel)) {}

  /// True when the query must stop: the deadline has passed or the caller cancelled.
  bool operator()() const { return Clock::now() >= deadline_ || (cancel_ && cancel_()); }
  /// True when the deadline has passed.
  bool expired() const { return Clock::now() >= deadline_; }
  Clock::time_point deadline() const { return deadline_; }
  /// [s] until the deadline (negative once it has passed; huge without one).
  double leftS() const {
    if (deadline_ == Clock::time_point::max()) return 1e300;
    return std::chrono::duration<double>(deadline_ - Clock::now()).count();
  }

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  std::function<bool()> cancel_;
};

}  // namespace sitenav
