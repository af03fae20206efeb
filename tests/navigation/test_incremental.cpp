// Incremental re-preparation (issue 16): a change of a generated site redone only where it
// reaches gives the preparation, the checker and the plans that re-preparing from scratch gives.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "sitenav/navigation/navigator.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"

using namespace sitenav;

namespace {

GridMap generated(std::uint64_t seed) {
  SiteGeneratorConfig c;
  c.size_m = 250.0;
  c.seed = seed;
  return generateSite(c);
}

std::vector<Pose2> randomPoses(std::mt19937& rng, const GridMap& m, int n) {
  std::uniform_real_distribution<double> x(0.0, m.width() * m.resolution()),
      y(0.0, m.height() * m.resolution()), yaw(-M_PI, M_PI);
  std::vector<Pose2> out;
  for (int k = 0; k < n; ++k) out.push_back({x(rng), y(rng), yaw(rng)});
  return out;
}

}  // namespace

TEST(IncrementalPreparation, PlanningMapEqualsFromScratch) {
  const GridMap original = generated(1611);
  const VehicleParams v;
  PlannerConfig pc;
  GridMap map = original;
  PlanningMap inc(map, v, pc);
  const SiteBox boxes[] = {{100.0, 120.0, 0.3, 30.0, 8.0},
                           {40.0, 200.0, -1.2, 12.0, 54.0},
                           {245.0, 5.0, 0.0, 20.0, 20.0}};
  for (const SiteBox& b : boxes) {
    inc = inc.withChanges(map, applyBox(map, original, b, true));
    const PlanningMap scratch(map, v, pc);
    ASSERT_EQ(inc.original(), scratch.original());
    ASSERT_EQ(inc.grown(), scratch.grown());
    ASSERT_EQ(inc.blocks(), scratch.blocks());
  }
  inc = inc.withChanges(map, applyBox(map, original, boxes[0], false));
  EXPECT_EQ(inc.grown(), PlanningMap(map, v, pc).grown());
  EXPECT_EQ(inc.blocks(), PlanningMap(map, v, pc).blocks());
  EXPECT_THROW(inc.withChanges(GridMap(10, 10, 1.0), CellRect{0, 0, 1, 1}), std::invalid_argument);
}

TEST(IncrementalPreparation, PlannerPlansAsFromScratch) {
  const GridMap original = generated(1612);
  const VehicleParams v;
  PlannerConfig pc;
  pc.time_budget_s = 30.0;  // the plans, not the deadline
  const TrajectoryConfig tc;
  const auto queries = generateQueries(PlanningMap(original, v, pc), 6, 60.0, 200.0, 1612);
  ASSERT_GE(queries.size(), 4u);
  const auto make = [&](const GridMap& m) {
    return Planner(std::make_shared<const PlanningMap>(m, v, pc), pc, tc,
                   std::make_shared<const FootprintChecker>(m, v, 30.0));
  };
  GridMap map = original;
  Planner inc = make(map);
  std::size_t changed_plans = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    // A pile on the way: at the middle of the query's plan before it.
    const PlanResult before = inc.plan(queries[q].first, queries[q].second);
    if (!before || before.trajectory.empty()) continue;
    const auto& seg = before.trajectory.segments().front();
    const Pose2 mid = seg.poseAt(0.5 * seg.curve.length());
    inc = inc.withChanges(map,
                          applyBox(map, original, SiteBox{mid.x, mid.y, mid.yaw, 6.0, 6.0}, true));
    const Planner scratch = make(map);
    const PlanResult a = inc.plan(queries[q].first, queries[q].second);
    const PlanResult b = scratch.plan(queries[q].first, queries[q].second);
    ASSERT_EQ(a.status, b.status) << "query " << q;
    if (!a) continue;
    EXPECT_NEAR(a.trajectory.length(), b.trajectory.length(), 1e-6) << "query " << q;
    EXPECT_TRUE(scratch.checker().check(a.trajectory).clearanceOk()) << "query " << q;
    changed_plans += std::abs(a.trajectory.length() - before.trajectory.length()) > 1e-3;
  }
  EXPECT_GT(changed_plans, 0u) << "the piles changed no plan: the test shows nothing";
}

TEST(IncrementalPreparation, NavigatorAbsorbsChangesWithoutRebuilding) {
  const GridMap original = generated(1613);
  const VehicleParams v;
  PlannerConfig pc;
  pc.time_budget_s = 30.0;
  NavigatorConfig nc;
  Navigator nav(original, v, pc, TrajectoryConfig{}, ControllerConfig{}, nc);
  const auto queries = generateQueries(PlanningMap(original, v, pc), 1, 100.0, 200.0, 1613);
  ASSERT_EQ(queries.size(), 1u);
  ASSERT_TRUE(nav.setGoal(queries[0].second, queries[0].first, 0.0));
  const auto& seg = nav.lastPlan().trajectory.segments().front();
  const Pose2 ahead = seg.poseAt(std::min(40.0, 0.6 * seg.curve.length()));
  NavigatorInput in;
  in.t = 1.0;
  in.dt = 0.05;
  in.estimate.pose = queries[0].first;
  in.changes.push_back(MapChange{0, SiteBox{ahead.x, ahead.y, ahead.yaw, 8.0, 8.0}, true});
  nav.step(in);  // standing: the blocked route is replanned at once
  ASSERT_EQ(nav.replans().size(), 2u);
  EXPECT_EQ(nav.replans().back().cause, ReplanCause::Blocked);
  EXPECT_GT(nav.mapUpdateTime(), 0.0);
  // The navigator's checker is the one of the map as known now.
  GridMap expect = original;
  applyBox(expect, original, SiteBox{ahead.x, ahead.y, ahead.yaw, 8.0, 8.0}, true);
  ASSERT_EQ(nav.map(), expect);
  const FootprintChecker scratch(expect, v, nc.field_cap_m);
  std::mt19937 rng(1613);
  for (const Pose2& p : randomPoses(rng, expect, 200))
    ASSERT_EQ(nav.checker()->clearance(p, 5.0), scratch.clearance(p, 5.0));
  // The replan is a detour back onto the old plan: it starts where the machine stands, ends on
  // the goal, and is clear of the pile on the map as known now.
  ASSERT_EQ(nav.state(), NavState::Driving);
  EXPECT_TRUE(nav.replans().back().rejoined);
  const Trajectory& t = nav.lastPlan().trajectory;
  EXPECT_LT((t.segments().front().poseAt(0.0).position() - queries[0].first.position()).norm(),
            1e-6);
  const auto& last = t.segments().back();
  EXPECT_LT((last.poseAt(last.curve.length()).position() - queries[0].second.position()).norm(),
            1e-3);
  EXPECT_LT((last.waypoints.back().position() - queries[0].second.position()).norm(),
            1e-9);  // the follower's target
  EXPECT_TRUE(scratch.check(t).clearanceOk());

  // Without rejoining: a plan to the goal.
  nc.rejoin_after_m = 0.0;
  Navigator direct(original, v, pc, TrajectoryConfig{}, ControllerConfig{}, nc);
  ASSERT_TRUE(direct.setGoal(queries[0].second, queries[0].first, 0.0));
  direct.step(in);
  ASSERT_EQ(direct.replans().size(), 2u);
  EXPECT_FALSE(direct.replans().back().rejoined);
  EXPECT_TRUE(direct.replans().back().ok);
}
