// Curve connections (planning/curve_shortcut.hpp): cost, the conservative clearance check, and
// the greedy shortcut's contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "sitenav/planning/curve_shortcut.hpp"

using namespace sitenav;

namespace {

GridMap blobs(std::mt19937_64& rng, int size) {
  GridMap m(size, size, 0.5);
  std::uniform_int_distribution<int> pos(0, size - 1), ext(1, 6);
  for (int b = 0; b < 12; ++b) {
    const int x = pos(rng), y = pos(rng), w = ext(rng), h = ext(rng);
    for (int j = y; j < std::min(size, y + h); ++j)
      for (int i = x; i < std::min(size, x + w); ++i) m.set(i, j, true);
  }
  return m;
}

}  // namespace

TEST(CurveShortcut, CostCountsBackwardDrivingAndGearChanges) {
  CurvePath c;
  c.radius = 5.0;
  c.pieces = {{Steer::Straight, Gear::Forward, 3.0},
              {Steer::Left, Gear::Backward, 2.0},
              {Steer::Straight, Gear::Forward, 1.0}};
  CurveRules r;
  r.backward_factor = 2.0;
  r.gear_change_cost = 20.0;
  EXPECT_DOUBLE_EQ(curveCost(c, 0, r), 3.0 + 4.0 + 1.0 + 40.0);
  EXPECT_DOUBLE_EQ(curveCost(c, 1, r), 48.0);
  EXPECT_DOUBLE_EQ(curveCost(c, -1, r),
                   68.0);  // arriving backward: a change before the first piece
}

// The skip-ahead check against a dense exact one: it never calls a curve clear that comes
// closer than the requirement anywhere, and never refuses a curve that keeps a small margin.
TEST(CurveShortcut, ClearCheckAgreesWithADenseExactCheck) {
  std::mt19937_64 rng(7);
  const VehicleParams v;
  CurveRules rules;
  rules.radius = 1.1 * v.minTurningRadius();
  rules.clearance_m = 0.25;
  const double r_far = std::hypot(v.length_front, 0.5 * v.width);
  // A blocked verdict comes from one measured pose; the dense sampling below (0.02 m) lies
  // within 0.01 m of it.
  const double slack = 0.01 * (1.0 + r_far / rules.radius) + 1e-9;
  int clear = 0, blocked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const GridMap m = blobs(rng, 120);
    const FootprintChecker checker(m, v);
    std::uniform_real_distribution<double> xy(10.0, 50.0), yaw(-kPi, kPi);
    const Pose2 a{xy(rng), xy(rng), yaw(rng)}, b{xy(rng), xy(rng), yaw(rng)};
    const auto c = shortestReedsShepp(a, b, rules.radius);
    ASSERT_TRUE(c);
    double dense = 1e9;
    for (double s = 0.0; s <= c->length(); s += 0.02)
      dense = std::min(dense, checker.clearance(c->poseAt(s), 3.0));
    dense = std::min(dense, checker.clearance(c->poseAt(c->length()), 3.0));
    const bool ok = curveIsClear(*c, checker, rules);
    if (ok) {
      ++clear;
      EXPECT_GT(dense, rules.clearance_m) << "trial " << trial;  // proven between its poses
    } else {
      ++blocked;
      EXPECT_LE(dense, rules.clearance_m + slack) << "trial " << trial;
    }
  }
  EXPECT_GT(clear, 10);
  EXPECT_GT(blocked, 10);
}

// The hybrid search's use (issue 12's faster collision test: swept tests, halved where they
// fail): short primitives near obstacles, with the relief at their ends and the start
// clearance given. Clear: every pose (1 mm apart) keeps more than the relieved floor, and the
// end clearance reported bounds the true one from below. Blocked: some pose comes within the
// sampling's reach of its demand.
TEST(CurveShortcut, PrimitiveCheckNearObstaclesAgreesWithADenseExactCheck) {
  std::mt19937_64 rng(17);
  const VehicleParams v;
  CurveRules rules;
  rules.radius = v.minTurningRadius();
  rules.clearance_m = 0.30;
  rules.end_relief_m = 0.05;
  rules.end_taper_m = 1.0;
  const double floor = rules.clearance_m - rules.end_relief_m;
  const double speed =
      std::hypot(1.0 + 0.5 * v.width / rules.radius, v.length_front / rules.radius);
  int clear = 0, blocked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const GridMap m = blobs(rng, 100);
    const FootprintChecker checker(m, v);
    std::uniform_real_distribution<double> xy(8.0, 42.0), yaw(-kPi, kPi), len(0.3, 2.5);
    for (int q = 0; q < 20; ++q) {
      Pose2 p;
      double c0 = 0.0;
      for (int tries = 0; tries < 1000 && !(c0 > rules.clearance_m && c0 < 0.8); ++tries) {
        p = Pose2{xy(rng), xy(rng), yaw(rng)};  // near obstacles, clear at the start
        c0 = checker.clearance(p, 0.8);
      }
      CurvePath c;
      c.start = p;
      c.radius = rules.radius;
      const Steer steer = std::array{Steer::Left, Steer::Straight, Steer::Right}[q % 3];
      c.pieces = {{steer, q % 2 ? Gear::Backward : Gear::Forward, len(rng)}};
      const double total = c.length();
      const auto demand = [&](double s) {
        return rules.clearance_m -
               rules.end_relief_m * std::max(0.0, 1.0 - std::min(s, total - s) / rules.end_taper_m);
      };
      double worst_floor = 1e9, worst_demand = 1e9;
      for (double s = 0.0;; s = std::min(total, s + 0.001)) {
        const double cl = checker.clearance(c.poseAt(s), 3.0);
        worst_floor = std::min(worst_floor, cl - floor);
        worst_demand = std::min(worst_demand, cl - demand(s));
        if (s >= total) break;
      }
      double end = -1.0;
      if (curveIsClearFrom(c, checker, rules, c0, &end)) {
        ++clear;
        EXPECT_GT(worst_floor, 0.0) << trial << " " << q;
        EXPECT_GT(end, demand(total)) << trial << " " << q;
        EXPECT_LE(end, checker.clearance(c.poseAt(total), 3.0) + 1e-9) << trial << " " << q;
      } else {
        ++blocked;
        EXPECT_LE(worst_demand, 0.0005 * speed + 1e-9) << trial << " " << q;
      }
    }
  }
  EXPECT_GT(clear, 100);
  EXPECT_GT(blocked, 100);
}

TEST(CurveShortcut, ConnectionPrefersForwardAndRespectsTheCostBound) {
  const VehicleParams v;
  GridMap m(200, 200, 0.5);
  const FootprintChecker checker(m, v);
  CurveRules rules;
  rules.radius = 6.0;
  const Pose2 a{20, 50, 0}, b{30, 50, 0};
  const auto c = connectPoses(a, 0, b, 1e9, checker, rules);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->length(), 10.0, 1e-9);
  EXPECT_EQ(c->cusps(), 0);
  EXPECT_FALSE(connectPoses(a, 0, b, 9.9, checker, rules));
  // 10 m straight behind: reversing (backward_factor per metre) is cheaper than a forward loop
  // (2 pi r + 10 m).
  const auto back = connectPoses(b, 0, a, 1e9, checker, rules);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pieces.front().gear, Gear::Backward);
  EXPECT_NEAR(curveCost(*back, 0, rules), 20.0, 1e-9);
  rules.allow_backward = false;
  const auto fwd = connectPoses(b, 0, a, 1e9, checker, rules);
  ASSERT_TRUE(fwd);
  for (const PathPiece& p : fwd->pieces) EXPECT_EQ(p.gear, Gear::Forward);
}

TEST(CurveShortcut, SegmentsMergeSameGearAndEndExactly) {
  const double r = 5.0;
  const Pose2 a{0, 0, 0}, m{10, 5, kPi / 2}, b{0, 20, kPi};
  const auto c1 = shortestDubins(a, m, r), c2 = shortestDubins(m, b, r);
  ASSERT_TRUE(c1 && c2);
  const auto segs = curvesToSegments({*c1, *c2}, 1.0);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_LE((segs.front().waypoints.front().position() - a.position()).norm(), 1e-9);
  EXPECT_LE((segs.back().waypoints.back().position() - b.position()).norm(), 1e-9);
  for (std::size_t i = 1; i < segs[0].waypoints.size(); ++i)
    EXPECT_LE((segs[0].waypoints[i].position() - segs[0].waypoints[i - 1].position()).norm(),
              1.0 + 1e-9);
  const Trajectory t = curveTrajectory({*c1, *c2}, 1.0);
  ASSERT_EQ(t.segments().size(), 1u);
  EXPECT_NEAR(t.length(), c1->length() + c2->length(), 0.05);
  // The spline through the arcs with their exact tangents bends like the arcs.
  EXPECT_LE(t.maxAbsCurvature(0.02), 1.05 / r);
}

TEST(CurveShortcut, ReedsSheppRunnersUpAreSortedDistinctAndExact) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> xy(-20.0, 20.0), yaw(-kPi, kPi);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose2 a{xy(rng), xy(rng), yaw(rng)}, b{xy(rng), xy(rng), yaw(rng)};
    const auto paths = reedsSheppPaths(a, b, 5.0, 4);
    const auto best = shortestReedsShepp(a, b, 5.0);
    ASSERT_TRUE(best);
    ASSERT_GE(paths.size(), 2u) << "trial " << trial;
    EXPECT_NEAR(paths.front().length(), best->length(), 1e-9);
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const Pose2 e = paths[i].poseAt(paths[i].length());
      EXPECT_LE((e.position() - b.position()).norm(), 1e-9);
      EXPECT_LE(std::abs(normalizeAngle(e.yaw - b.yaw)), 1e-9);
      if (i > 0) {
        EXPECT_GE(paths[i].length(), paths[i - 1].length() - 1e-12);
        bool same = paths[i].pieces.size() == paths[i - 1].pieces.size();
        for (std::size_t k = 0; same && k < paths[i].pieces.size(); ++k)
          same = paths[i].pieces[k].steer == paths[i - 1].pieces[k].steer &&
                 paths[i].pieces[k].gear == paths[i - 1].pieces[k].gear &&
                 std::abs(paths[i].pieces[k].length - paths[i - 1].pieces[k].length) <= 1e-9;
        EXPECT_FALSE(same);
      }
    }
  }
  EXPECT_TRUE(reedsSheppPaths(Pose2{0, 0, 0}, Pose2{1, 1, 0}, -1.0, 4).empty());
}
