// The query's one stop condition (planning/stop_condition.hpp): the deadline and the caller's
// cancel hook, polled by every search; a planner stopped by it reports budget_exhausted.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>

#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/stop_condition.hpp"

using namespace sitenav;

TEST(StopCondition, DeadlineAndCancelEachStop) {
  using Clock = StopCondition::Clock;
  const StopCondition never;
  EXPECT_FALSE(never());
  EXPECT_FALSE(never.expired());
  EXPECT_GT(never.leftS(), 1e9);
  const StopCondition past(Clock::now() - std::chrono::milliseconds(1));
  EXPECT_TRUE(past());
  EXPECT_TRUE(past.expired());
  EXPECT_LT(past.leftS(), 0.0);
  bool cancel = false;
  const StopCondition hook(Clock::now() + std::chrono::hours(1), [&] { return cancel; });
  EXPECT_FALSE(hook());
  cancel = true;
  EXPECT_TRUE(hook());
  EXPECT_FALSE(hook.expired());  // cancelled, not expired
  EXPECT_GT(hook.leftS(), 3000.0);
}

TEST(StopCondition, TheLatticeSearchStopsOnItAndSaysSo) {
  GridMap m(200, 200, 1.0);
  for (int j = 0; j < 190; ++j) m.set(100, j, true);  // a long wall: a search of some length
  const PlanningMap pm(m, VehicleParams{});
  std::atomic<int> calls{0};
  const StopCondition stop([&] { return ++calls >= 2; });
  SearchConfig c;
  c.budget_check_interval = 4;
  LatticeWorkspace ws;
  const LatticePlanResult r =
      planLattice(pm, c, Pose2{20, 20, 0}, Pose2{180, 20, 0}, QueryOptions{}, stop, ws);
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted);
  EXPECT_EQ(r.message, "cancelled");
  EXPECT_EQ(calls.load(), 2);
}
