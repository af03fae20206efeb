// Behaviour of the lattice planner in the paper's situations (Figs. 6, 12-14) and its typed
// failures (SPEC §2 steps 4-8).
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/lattice.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planning_map.hpp"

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

}  // namespace
}  // namespace sitenav
