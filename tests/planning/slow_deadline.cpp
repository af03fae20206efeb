// One deadline per query (PlannerConfig::time_budget_s): a query that cannot be decided by
// searching within its budget stops in time, whatever strategies are left. Wall-clock bounds,
// so this file is `slow` (not run under the sanitizers, whose slowdown is not the planner's).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "sitenav/planning/planner.hpp"

using namespace sitenav;

namespace {

// A closed corridor 8 m wide and 160 m long at 0.5 m cells: the rear axle's 2-D route exists,
// but Thor (9 m long, R_min 4.85 m) cannot turn round in it, so only exhausting the hybrid
// search at its finest refinement could prove no_path (1.8 s on this machine, 2026-12-20; a
// corridor of 40 m took 0.28 s once the collision test had become 5x faster).
std::shared_ptr<const PlanningMap> narrowDeadEnd() {
  GridMap m(320, 40, 0.5);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 320; ++i) {
      const double y = (j + 0.5) * 0.5;
      if (y <= 7.0 || y >= 15.0 || i == 0) m.set(i, j, true);
    }
  return std::make_shared<const PlanningMap>(std::move(m), VehicleParams{});
}

const Pose2 kStart{12.0, 11.0, kPi}, kGoal{12.0, 11.0, 0.0};

}  // namespace

TEST(Deadline, AQueryThatCannotBeDecidedInTimeStopsAtItsBudget) {
  const auto map = narrowDeadEnd();
  for (double budget : {0.02, 0.1, 0.4}) {
    PlannerConfig c;
    c.time_budget_s = budget;
    const Planner planner(map, c);
    // The bound: budget x 1.1 + 5 ms. Wall time on a shared 2-core machine running the
    // other tests in parallel can lose a scheduling slice; the deadline logic itself is
    // deterministic, so the bound must hold in one of three tries (a planner that ignores its
    // deadline fails all three).
    double best_ms = 1e300;
    for (int attempt = 0; attempt < 3 && best_ms > budget * 1100.0 + 5.0; ++attempt) {
      const PlanResult r = planner.plan(kStart, kGoal);
      EXPECT_EQ(r.status, PlanStatus::BudgetExhausted) << budget << ": " << r.message;
      EXPECT_EQ(r.reason, PlanReason::Deadline) << budget;
      best_ms = std::min(best_ms, r.stats.planning_time_ms);
    }
    EXPECT_LE(best_ms, budget * 1100.0 + 5.0) << budget;
  }
}

TEST(Deadline, TheDefaultBudgetBoundsEveryQuery) {
  const PlanResult r = Planner(narrowDeadEnd()).plan(kStart, kGoal);
  // On an idle machine the hybrid search may just finish its proof within the second.
  EXPECT_TRUE(r.status == PlanStatus::BudgetExhausted || r.status == PlanStatus::NoPath)
      << r.message;
  EXPECT_LE(r.stats.planning_time_ms, PlannerConfig{}.time_budget_s * 1100.0 + 5.0);
}

TEST(Deadline, CancelStillStopsTheQuery) {
  std::atomic<int> calls{0};
  QueryOptions o;
  o.cancel = [&] { return ++calls > 3; };
  PlannerConfig c;
  c.time_budget_s = 30.0;
  const PlanResult r = Planner(narrowDeadEnd(), c).plan(kStart, kGoal, o);
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted) << r.message;
  EXPECT_LT(r.stats.planning_time_ms, 1000.0);
}

// No strategy's failure costs more than its share of the deadline: on this query, which no
// strategy can decide in time, every run keeps within its share (to the searches' polling
// interval and a scheduling slice), the first search is given a part of the budget only, and
// the strategies after it still run.
TEST(Deadline, EveryStrategyKeepsItsShare) {
  PlannerConfig c;
  c.time_budget_s = 0.2;
  const PlanResult r = Planner(narrowDeadEnd(), c).plan(kStart, kGoal);
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted) << r.message;
  EXPECT_EQ(r.reason, PlanReason::Deadline);
  ASSERT_GE(r.attempts.size(), 3u) << r.message;
  for (const StrategyAttempt& a : r.attempts)
    EXPECT_LE(a.time_ms, a.share_ms * 1.1 + 5.0) << toString(a.strategy);
  EXPECT_EQ(r.attempts[0].strategy, PlanStrategy::AnalyticShot);
  EXPECT_LT(r.attempts[1].share_ms, 0.9 * 1e3 * c.time_budget_s);
  EXPECT_LE(r.stats.planning_time_ms, 1e3 * c.time_budget_s * 1.1 + 5.0);
}
