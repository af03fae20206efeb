// One Planner shared by several threads (issue 28, "Threads"): plan() called at once on
// different queries gives, for every query, the plan one thread gives. Also built with
// ThreadSanitizer (`make test-tsan`, tests labelled `threads`).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "planning/heuristic.hpp"
#include "sitenav/core/parallel.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"

using namespace sitenav;

namespace {

using Query = std::pair<Pose2, Pose2>;

// Feasible queries of the generator and a few uniform random poses (most of which fail: an
// occupied start or target, no path), on one generated site.
std::vector<Query> mixedQueries(const PlanningMap& map, std::uint64_t seed) {
  std::vector<Query> q = generateQueries(map, 8, 3.0, 12.0, seed);  // short: curves
  for (const Query& far : generateQueries(map, 8, 20.0, 75.0, seed + 1)) q.push_back(far);
  std::uint64_t s = seed;
  const auto next = [&s](double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 8; ++i)
    q.push_back(
        {{next(2, 78), next(2, 78), next(-3.1, 3.1)}, {next(2, 78), next(2, 78), next(-3.1, 3.1)}});
  return q;
}

// Everything a plan says, but its planning time.
struct Outcome {
  PlanStatus status = PlanStatus::NoPath;
  PlanReason reason = PlanReason::None;
  PlanStrategy strategy = PlanStrategy::None;
  std::string message;
  double length = 0.0, cost = 0.0;
  std::size_t expansions = 0;
  std::vector<TrajectorySample> samples;
};

Outcome outcomeOf(const PlanResult& r) {
  return {r.status,         r.reason,          r.strategy,         r.message,
          r.stats.length_m, r.stats.path_cost, r.stats.expansions, r.trajectory.sample(0.25)};
}

void expectSame(const Outcome& a, const Outcome& b, std::size_t i) {
  SCOPED_TRACE("query " + std::to_string(i));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.strategy, b.strategy);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.expansions, b.expansions);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].pose.x, b.samples[k].pose.x) << "sample " << k;
    EXPECT_EQ(a.samples[k].pose.y, b.samples[k].pose.y) << "sample " << k;
    EXPECT_EQ(a.samples[k].pose.yaw, b.samples[k].pose.yaw) << "sample " << k;
    EXPECT_EQ(a.samples[k].curvature, b.samples[k].curvature) << "sample " << k;
    EXPECT_EQ(a.samples[k].direction, b.samples[k].direction) << "sample " << k;
  }
}

std::vector<Outcome> oneByOne(const Planner& planner, const std::vector<Query>& queries) {
  std::vector<Outcome> out;
  for (const Query& q : queries) out.push_back(outcomeOf(planner.plan(q.first, q.second)));
  return out;
}

// `threads` std::threads that each take every threads-th query, all calling `planner` at once.
std::vector<Outcome> onThreads(const Planner& planner, const std::vector<Query>& queries,
                               int threads) {
  std::vector<Outcome> out(queries.size());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < queries.size();
           i += static_cast<std::size_t>(threads))
        out[i] = outcomeOf(planner.plan(queries[i].first, queries[i].second));
    });
  for (std::thread& th : pool) th.join();
  return out;
}

void expectSame(const std::vector<Outcome>& a, const std::vector<Outcome>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) expectSame(a[i], b[i], i);
}

class PlannerThreads : public ::testing::Test {
 protected:
  static GridMap site(std::uint64_t seed) {
    SiteGeneratorConfig c;
    c.size_m = 80.0;
    c.seed = seed;
    return generateSite(c);
  }
  // A generous deadline: a slow (sanitized, loaded) thread must not change a plan.
  static PlannerConfig config() {
    PlannerConfig c;
    c.time_budget_s = 120.0;
    return c;
  }
};

TEST_F(PlannerThreads, OnePlannerSharedByThreadsPlansAsOneThread) {
  const Planner planner(site(3), VehicleParams{}, config());
  const std::vector<Query> queries = mixedQueries(planner.map(), 5);
  ASSERT_GE(queries.size(), 20u);
  std::set<PlanStatus> statuses;
  std::set<PlanStrategy> strategies;
  for (const Query& q : queries) {
    const PlanResult r = planner.plan(q.first, q.second);
    statuses.insert(r.status);
    strategies.insert(r.strategy);
  }
  // The family has plans and failures, and more than one strategy that made a plan.
  EXPECT_TRUE(statuses.count(PlanStatus::Ok));
  EXPECT_GE(statuses.size(), 2u);
  EXPECT_GE(strategies.size(), 3u);  // None (the failures) and at least two strategies
  expectSame(oneByOne(planner, queries), onThreads(planner, queries, 4));
}

// Costs other than the defaults, and a new planner: its pool starts with one workspace and grows
// under load, and the free-space heuristic tables the workspaces share are computed by whichever
// thread's query first needs one, while the other threads plan.
TEST_F(PlannerThreads, WorkspacesMadeAndFilledConcurrentlyPlanAsOneThread) {
  PlannerConfig c = config();
  c.turn_cost = 0.7;
  c.gear_change_cost = 9.0;
  const Planner planner(site(8), VehicleParams{}, c);
  const std::vector<Query> queries = mixedQueries(planner.map(), 11);
  ASSERT_GE(queries.size(), 20u);
  const std::vector<Outcome> one = oneByOne(planner, queries);
  const Planner fresh(planner.mapPtr(), planner.config(), planner.trajectoryConfig());
  expectSame(one, onThreads(fresh, queries, 3));
  // The batch's way (`sitenav plan --queries --threads`): a work queue over the queries.
  const Planner again(planner.mapPtr(), planner.config(), planner.trajectoryConfig());
  std::vector<Outcome> queued(queries.size());
  parallelFor(static_cast<int>(queries.size()), 3, [&](int i) {
    const Query& q = queries[static_cast<std::size_t>(i)];
    queued[static_cast<std::size_t>(i)] = outcomeOf(again.plan(q.first, q.second));
  });
  expectSame(one, queued);
}

// The free-space tables of one owner asked for by several threads at once: each table computed
// once, every thread handed the same one, equal to a computation on one thread.
TEST(FreeSpaceTablesThreads, ConcurrentFirstRequestsComputeEachTableOnce) {
  SearchConfig c;
  c.turn_cost = 1.5;
  c.gear_change_cost = 12.0;
  FreeSpaceTables tables;
  constexpr int kThreads = 4;
  std::vector<std::vector<const std::vector<float>*>> seen(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      for (int gh = 0; gh < 8; ++gh)
        for (int arr : {1, -1})
          seen[static_cast<std::size_t>(t)].push_back(
              &tables.get(c, 2.0, (gh + 3 * t) & 7, arr)->values());
    });
  for (std::thread& th : pool) th.join();
  std::set<const std::vector<float>*> distinct;
  for (const auto& s : seen) distinct.insert(s.begin(), s.end());
  EXPECT_EQ(distinct.size(), 4u);  // goal heading parity x arrival gear
  for (int parity : {0, 1})
    for (int arr : {1, -1})
      EXPECT_EQ(tables.get(c, 2.0, parity, arr)->values(),
                FreeSpaceTable(c, 2.0, parity, arr, FreeSpaceTable::kMargin).values());
}

}  // namespace
