// The built-in demo site: deterministic, closed by its fence, the passage is the only way east,
// and every task pose has a free footprint with >= 3 m clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/demo_site.hpp"
#include "sitenav/grid/region_growing.hpp"
#include "sitenav/grid/route_search.hpp"

using namespace sitenav;

namespace {

/// Distance [m] from a point to the machine's footprint rectangle at `pose` (0 inside).
double distanceToFootprint(const VehicleParams& v, const Pose2& pose, const Vec2& p) {
  const Vec2 d = p - pose.position();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double lx = c * d.x() + s * d.y();   // along the heading
  const double ly = -s * d.x() + c * d.y();  // to the left
  const double dx = std::max({-v.length_rear - lx, 0.0, lx - v.length_front});
  const double dy = std::max(std::abs(ly) - v.width / 2.0, 0.0);
  return std::hypot(dx, dy);
}

/// A lower bound of the distance [m] between the footprint and any occupied cell's square:
/// centre distance minus the cell's half diagonal (exact enough for a 3 m requirement).
double clearanceLowerBound(const GridMap& m, const VehicleParams& v, const Pose2& pose) {
  double best = std::numeric_limits<double>::infinity();
  const double half_diag = m.resolution() * std::sqrt(0.5);
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i)
      if (m.occupied(i, j))
        best = std::min(best, distanceToFootprint(v, pose, m.cellCenter(i, j)) - half_diag);
  return best;
}

/// Every cell whose centre lies within the footprint is free.
bool footprintFree(const GridMap& m, const VehicleParams& v, const Pose2& pose) {
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i)
      if (m.occupied(i, j) && distanceToFootprint(v, pose, m.cellCenter(i, j)) == 0.0) return false;
  return true;
}

GridMap grownSite() {
  const VehicleParams thor;
  return regionGrowing(demoSite(), defaultGrowth(thor.width, 0.25, 1.0));
}

}  // namespace

TEST(DemoSite, IsDeterministicAndSized) {
  const GridMap a = demoSite();
  const GridMap b = demoSite();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.width(), 200);
  EXPECT_EQ(a.height(), 120);
  EXPECT_DOUBLE_EQ(a.resolution(), 1.0);
  EXPECT_EQ(a.origin(), Vec2(0.0, 0.0));
  // A real site, neither empty nor clogged.
  EXPECT_GT(a.occupiedCount(), a.cellCount() / 20);
  EXPECT_LT(a.occupiedCount(), a.cellCount() / 4);
  const auto t1 = demoTasks();
  const auto t2 = demoTasks();
  ASSERT_EQ(t1.size(), t2.size());
  for (std::size_t k = 0; k < t1.size(); ++k) {
    EXPECT_EQ(std::string(t1[k].name), t2[k].name);
    EXPECT_EQ(t1[k].start.x, t2[k].start.x);
    EXPECT_EQ(t1[k].goal.yaw, t2[k].goal.yaw);
  }
}

TEST(DemoSite, FenceIsClosed) {
  const GridMap m = demoSite();
  for (int i = 0; i < m.width(); ++i) {
    EXPECT_TRUE(m.occupied(i, 0));
    EXPECT_TRUE(m.occupied(i, m.height() - 1));
  }
  for (int j = 0; j < m.height(); ++j) {
    EXPECT_TRUE(m.occupied(0, j));
    EXPECT_TRUE(m.occupied(m.width() - 1, j));
  }
}

TEST(DemoSite, TaskPosesAreFreeWithClearance) {
  const GridMap site = demoSite();
  const GridMap grown = grownSite();
  const VehicleParams thor;
  const auto tasks = demoTasks();
  ASSERT_GE(tasks.size(), 2u);
  std::set<std::string> names;
  for (const DemoTask& t : tasks) {
    const std::string name = t.name;
    EXPECT_TRUE(names.insert(name).second) << "duplicate task name " << name;
    EXPECT_TRUE(std::all_of(name.begin(), name.end(),
                            [](unsigned char c) { return std::islower(c) || c == '_'; }))
        << "task name must be file-name safe: " << name;
    for (const Pose2& p : {t.start, t.goal}) {
      EXPECT_TRUE(footprintFree(site, thor, p)) << name;
      EXPECT_TRUE(footprintFree(grown, thor, p)) << name << " (grown map)";
      EXPECT_GE(clearanceLowerBound(site, thor, p), 3.0) << name << " at " << p.x << "," << p.y;
      EXPECT_GT(p.yaw, -kPi);
      EXPECT_LE(p.yaw, kPi);
    }
  }
}

TEST(DemoSite, PassageIsTheOnlyWayEast) {
  const GridMap grown = grownSite();
  const DemoTask task = demoTasks().front();
  ASSERT_STREQ(task.name, "long_drive");
  RouteSearch search(grown);
  const RouteResult r = search.findPath(grown.worldToCell(task.start.position()),
                                        grown.worldToCell(task.goal.position()));
  ASSERT_TRUE(r);
  // The direct distance is about 142 m; around the gravel pile and through the passage is longer.
  EXPECT_GT(r.length, (task.goal.position() - task.start.position()).norm());
  bool through = false;
  for (const Cell& c : r.cells) {
    if (c.i >= 85 && c.i < 125) {
      EXPECT_GE(c.j, 50);
      EXPECT_LT(c.j, 68);
      through = true;
    }
  }
  EXPECT_TRUE(through);
  // Closing the passage cuts the site in two.
  GridMap closed = grown;
  for (int j = 50; j < 68; ++j) closed.set(100, j, true);
  RouteSearch blocked(closed);
  EXPECT_EQ(blocked
                .findPath(grown.worldToCell(task.start.position()),
                          grown.worldToCell(task.goal.position()))
                .status,
            RouteStatus::Unreachable);
}

TEST(DemoSite, ParallelMoveHasAnObstacleInFront) {
  const GridMap site = demoSite();
  const VehicleParams thor;
  const auto tasks = demoTasks();
  const auto it = std::find_if(tasks.begin(), tasks.end(), [](const DemoTask& t) {
    return std::string(t.name) == "parallel_move";
  });
  ASSERT_NE(it, tasks.end());
  // Same heading, 5 m to the left of the start.
  EXPECT_NEAR(it->goal.yaw, it->start.yaw, 1e-12);
  const Vec2 left(-std::sin(it->start.yaw), std::cos(it->start.yaw));
  EXPECT_NEAR((it->goal.position() - it->start.position()).dot(left), 5.0, 1e-9);
  EXPECT_NEAR((it->goal.position() - it->start.position()).dot(it->start.heading()), 0.0, 1e-9);
  // Within 10 m ahead of both fronts lies an obstacle: driving straight on is impossible.
  for (const Pose2& p : {it->start, it->goal}) {
    bool hit = false;
    for (double s = thor.length_front; s <= thor.length_front + 10.0; s += 0.25)
      hit = hit || site.occupiedAt(p.position() + s * p.heading());
    EXPECT_TRUE(hit);
  }
}
