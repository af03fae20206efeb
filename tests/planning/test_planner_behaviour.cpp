// Behaviour of the lattice planner in the paper's situations (Figs. 6, 12-14) and its typed
// failures (docs/PLANNING.md).
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "planning/lattice.hpp"
#include "planning/sector_rule.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"

namespace sitenav {
namespace {

GridMap openSite(int w, int h) { return GridMap(w, h, 1.0); }

void fillRect(GridMap& m, int i0, int j0, int i1, int j1) {
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) m.set(i, j, true);
}

int gearChanges(const LatticePlanResult& r) {
  return r.segments.empty() ? 0 : static_cast<int>(r.segments.size()) - 1;
}

void expectEndsExact(const LatticePlanResult& r, const Pose2& s, const Pose2& g) {
  ASSERT_FALSE(r.segments.empty());
  const Pose2& a = r.segments.front().waypoints.front();
  const Pose2& b = r.segments.back().waypoints.back();
  EXPECT_DOUBLE_EQ(a.x, s.x);
  EXPECT_DOUBLE_EQ(a.y, s.y);
  EXPECT_DOUBLE_EQ(a.yaw, normalizeAngle(s.yaw));
  EXPECT_DOUBLE_EQ(b.x, g.x);
  EXPECT_DOUBLE_EQ(b.y, g.y);
  EXPECT_DOUBLE_EQ(b.yaw, normalizeAngle(g.yaw));
}

TEST(PlannerBehaviour, TargetStraightAheadIsTrivialWithZeroExpansions) {
  const PlanningMap pm(openSite(120, 80), VehicleParams{});
  const Pose2 s{20.5, 40.5, 0.0}, g{40.5, 40.5, 0.0};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_TRUE(r.stats.trivial);
  EXPECT_EQ(r.stats.expansions, 0u);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_EQ(r.segments[0].direction, Gear::Forward);
  expectEndsExact(r, s, g);
}

TEST(PlannerBehaviour, TargetStraightBehindIsTrivialBackward) {
  const PlanningMap pm(openSite(120, 80), VehicleParams{});
  const Pose2 s{60.0, 40.0, 0.0}, g{48.0, 40.3, deg2rad(3.0)};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_TRUE(r.stats.trivial);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_EQ(r.segments[0].direction, Gear::Backward);
}

TEST(PlannerBehaviour, ObstacleOnTheLineDisablesTrivial) {
  GridMap m = openSite(120, 80);
  fillRect(m, 30, 38, 31, 42);
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 s{20.5, 40.5, 0.0}, g{45.5, 40.5, 0.0};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_FALSE(r.stats.trivial);
  EXPECT_GT(r.stats.expansions, 0u);
  expectEndsExact(r, s, g);
}

TEST(PlannerBehaviour, ParallelMoveWithObstacleInFrontChangesGear) {  // Fig. 13
  GridMap m = openSite(100, 100);
  fillRect(m, 44, 30, 50, 75);  // the obstacle in front
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 s{30.0, 50.0, 0.0}, g{30.0, 55.0, 0.0};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_GE(gearChanges(r), 1);
  expectEndsExact(r, s, g);
}

TEST(PlannerBehaviour, ParallelMoveRotated180HasBackwardSegments) {  // Fig. 14
  GridMap m = openSite(100, 100);
  fillRect(m, 44, 30, 50, 75);
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 s{30.0, 50.0, 0.0}, g{30.0, 55.0, kPi};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  bool backward = false;
  for (const auto& seg : r.segments) backward = backward || seg.direction == Gear::Backward;
  EXPECT_TRUE(backward);
  expectEndsExact(r, s, g);
}

bool allForward(const LatticePlanResult& r) {
  for (const auto& seg : r.segments)
    if (seg.direction != Gear::Forward) return false;
  return !r.segments.empty();
}

TEST(PlannerBehaviour, LongDriveAroundASimpleObstacleIsForwardOnly) {  // Fig. 12a
  GridMap m = openSite(220, 140);
  fillRect(m, 90, 30, 130, 110);
  const PlanningMap pm(std::move(m), VehicleParams{});
  for (const auto& [s, g] :
       std::vector<std::pair<Pose2, Pose2>>{{{20.0, 70.0, 0.0}, {200.0, 70.0, 0.0}},
                                            {{20.0, 70.0, 0.0}, {200.0, 120.0, kPi / 2}},
                                            {{200.0, 20.0, kPi}, {20.0, 100.0, kPi}}}) {
    const auto r = planLattice(pm, {}, s, g);
    ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
    EXPECT_TRUE(allForward(r)) << "segments " << r.segments.size();
    expectEndsExact(r, s, g);
  }
}

TEST(PlannerBehaviour, LongDriveThroughPassagesIsForwardOnly) {  // Fig. 12b
  GridMap m = openSite(240, 160);
  // Two walled passages (16 m wide) with obstacles on both sides, and a dog-leg between.
  fillRect(m, 40, 0, 60, 62);
  fillRect(m, 40, 78, 60, 159);
  fillRect(m, 120, 0, 140, 92);
  fillRect(m, 120, 108, 140, 159);
  fillRect(m, 80, 20, 100, 50);
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 s{15.0, 20.0, kPi / 2}, g{220.0, 140.0, 0.0};
  const auto r = planLattice(pm, {}, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_TRUE(allForward(r)) << "segments " << r.segments.size();
  expectEndsExact(r, s, g);
}

TEST(PlannerBehaviour, ArrivalHeadingIsTheTargetsForBothArrivals) {
  const PlanningMap pm(openSite(120, 120), VehicleParams{});
  const Pose2 s{30.0, 30.0, 0.3};
  for (double yaw_deg : {0.0, 37.0, 90.0, -135.0, 180.0}) {
    const Pose2 g{80.0, 85.0, deg2rad(yaw_deg)};
    for (Gear arr : {Gear::Forward, Gear::Backward}) {
      QueryOptions o;
      o.arrival = arr;
      const auto r = planLattice(pm, {}, s, g, o);
      ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
      EXPECT_EQ(r.stats.arrival, arr);
      EXPECT_EQ(r.segments.back().direction, arr);
      const auto& wp = r.segments.back().waypoints;
      ASSERT_GE(wp.size(), 2u);
      EXPECT_DOUBLE_EQ(wp.back().yaw, normalizeAngle(g.yaw));
      // The last lattice pose has the target's heading rounded to the lattice; the final
      // approach runs along it in the arrival direction.
      EXPECT_EQ(r.states.back().heading, lattice::nearestHeading(g.yaw));
      EXPECT_LT(std::abs(normalizeAngle(wp[wp.size() - 2].yaw - g.yaw)), deg2rad(22.5) + 1e-9);
      const Vec2 approach = wp.back().position() - wp[wp.size() - 2].position();
      EXPECT_GT(approach.dot(g.heading()) * sign(arr), 0.0);
    }
  }
}

TEST(PlannerBehaviour, StartInAFreeCellOfAnOccupiedBlockPlans) {
  GridMap m = openSite(80, 80);
  fillRect(m, 39, 41, 39, 42);  // a post inside the start's block (north-east of the start)
  fillRect(m, 59, 62, 59, 62);  // a post inside the goal's block
  PlannerConfig c;
  c.growth_cells = 0;
  const PlanningMap pm(std::move(m), VehicleParams{}, c);
  const Pose2 s{37.5, 40.5, kPi / 2}, g{20.0, 70.0, kPi / 2};
  const Cell sb = blockOfPosition(pm, s.position());
  ASSERT_TRUE(pm.blocks().occupied(sb));
  const auto r = planLattice(pm, c, s, g);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  EXPECT_EQ(r.states.front().bx, sb.i);
  EXPECT_EQ(r.states.front().by, sb.j);
  // The goal side too: a target in a free cell of an occupied block.
  const Pose2 g2{57.5, 60.5, -kPi / 2};
  ASSERT_TRUE(pm.blocks().occupied(blockOfPosition(pm, g2.position())));
  const auto back = planLattice(pm, c, g, g2);
  EXPECT_EQ(back.status, PlanStatus::Ok) << back.message;
}

TEST(PlannerBehaviour, TypedFailures) {
  GridMap m = openSite(100, 100);
  fillRect(m, 10, 10, 12, 12);
  // An enclosed yard: a closed ring of wall around (70, 70).
  fillRect(m, 55, 55, 85, 56);
  fillRect(m, 55, 84, 85, 85);
  fillRect(m, 55, 55, 56, 85);
  fillRect(m, 84, 55, 85, 85);
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 free_pose{30.0, 30.0, 0.0};
  EXPECT_EQ(planLattice(pm, {}, Pose2{11.5, 11.5, 0.0}, free_pose).status,
            PlanStatus::StartOccupied);
  EXPECT_EQ(planLattice(pm, {}, free_pose, Pose2{13.5, 11.5, 0.0}).status, PlanStatus::GoalOccupied)
      << "grown cell";
  EXPECT_EQ(planLattice(pm, {}, free_pose, Pose2{NAN, 1.0, 0.0}).status, PlanStatus::InvalidInput);
  EXPECT_EQ(planLattice(pm, {}, free_pose, Pose2{500.0, 1.0, 0.0}).status,
            PlanStatus::InvalidInput);
  PlannerConfig bad;
  bad.backward_factor = -1.0;
  EXPECT_EQ(planLattice(pm, bad, free_pose, Pose2{40.0, 60.0, 0.0}).status,
            PlanStatus::InvalidInput);
  // Enclosed goal: the heuristic's distance field proves it before any expansion.
  const auto enclosed = planLattice(pm, {}, free_pose, Pose2{70.0, 70.0, 0.0});
  EXPECT_EQ(enclosed.status, PlanStatus::NoPath) << enclosed.message;
  EXPECT_LE(enclosed.stats.expansions, 10u);  // (no wall-time bound: flaky under sanitizers)
  EXPECT_FALSE(toString(enclosed.status) == std::string("ok"));
  EXPECT_STREQ(toString(PlanStatus::BudgetExhausted), "budget_exhausted");
}

TEST(PlannerBehaviour, BudgetsAndCancel) {
  GridMap m = openSite(300, 300);
  fillRect(m, 100, 0, 110, 250);
  fillRect(m, 190, 50, 200, 299);
  const PlanningMap pm(std::move(m), VehicleParams{});
  const Pose2 s{20.0, 20.0, kPi / 2}, g{280.0, 280.0, -kPi / 2};
  const auto full = planLattice(pm, {}, s, g);
  ASSERT_EQ(full.status, PlanStatus::Ok) << full.message;
  ASSERT_GT(full.stats.expansions, 100u);
  PlannerConfig tiny;
  tiny.max_expansions = 20;
  const auto r = planLattice(pm, tiny, s, g);
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted) << r.message;
  EXPECT_LE(r.stats.expansions, 20u);
  PlannerConfig quick;
  quick.max_time_s = 1e-9;
  quick.budget_check_interval = 1;
  EXPECT_EQ(planLattice(pm, quick, s, g).status, PlanStatus::BudgetExhausted);
  int calls = 0;
  QueryOptions o;
  o.cancel = [&] { return ++calls >= 3; };
  PlannerConfig every8;
  every8.budget_check_interval = 8;
  const auto c = planLattice(pm, every8, s, g, o);
  EXPECT_EQ(c.status, PlanStatus::BudgetExhausted);
  EXPECT_EQ(c.message, "cancelled");
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(c.stats.expansions, 24u);
}

TEST(PlannerBehaviour, BlockedBlocksAreAvoidedAndTheMapIsNotMutated) {
  const PlanningMap pm(openSite(120, 60), VehicleParams{});
  const GridMap before = pm.blocks();
  const Pose2 s{10.0, 30.0, 0.0}, g{110.0, 30.0, 0.0};
  QueryOptions o;
  o.disable_trivial = true;
  const auto straight = planLattice(pm, {}, s, g, o);
  ASSERT_EQ(straight.status, PlanStatus::Ok);
  for (int j = 0; j < pm.blocks().height(); ++j)
    if (j != 12) o.blocked_blocks.push_back({15, j});  // a wall with one gap at block row 12
  const auto r = planLattice(pm, {}, s, g, o);
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.message;
  bool through_gap = false;
  for (const auto& st : r.states) {
    EXPECT_FALSE(st.bx == 15 && st.by != 12);
    through_gap = through_gap || (st.bx == 15 && st.by == 12);
  }
  EXPECT_TRUE(through_gap);
  EXPECT_GT(r.stats.cost, straight.stats.cost);
  EXPECT_EQ(pm.blocks(), before);
}

TEST(PlannerBehaviour, ConcurrentQueriesOnOneMapGiveTheSameResults) {
  SiteGeneratorConfig sc;
  sc.size_m = 300.0;
  sc.seed = 3;
  const PlanningMap pm(generateSite(sc), VehicleParams{});
  const auto q = generateQueries(pm, 24, 60.0, 250.0, 9);
  ASSERT_EQ(q.size(), 24u);
  std::vector<LatticePlanResult> ref;
  for (const auto& [s, g] : q) ref.push_back(planLattice(pm, {}, s, g));
  std::vector<LatticePlanResult> a(q.size()), b(q.size());
  std::thread t1([&] {
    for (std::size_t n = 0; n < q.size(); ++n) a[n] = planLattice(pm, {}, q[n].first, q[n].second);
  });
  std::thread t2([&] {
    for (std::size_t n = q.size(); n-- > 0;) b[n] = planLattice(pm, {}, q[n].first, q[n].second);
  });
  t1.join();
  t2.join();
  for (std::size_t n = 0; n < q.size(); ++n)
    for (const auto* r : {&a[n], &b[n]}) {
      EXPECT_EQ(r->status, ref[n].status) << n;
      EXPECT_EQ(r->states, ref[n].states) << n;
      EXPECT_EQ(r->stats.cost, ref[n].stats.cost) << n;
      EXPECT_EQ(r->stats.expansions, ref[n].stats.expansions) << n;
    }
}

}  // namespace
}  // namespace sitenav
