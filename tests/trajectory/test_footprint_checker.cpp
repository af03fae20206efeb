// Footprint clearance against the original map, checked against a brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

double segDist(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
bool segsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return d1 * d2 <= 0 && d3 * d4 <= 0;
}
bool inside(const Vec2& p, const std::array<Vec2, 4>& poly) {
  for (int i = 0; i < 4; ++i)
    if (cross(poly[(i + 1) % 4] - poly[i], p - poly[i]) < 0) return false;
  return true;
}

// Brute force: every obstacle square (and the frame outside the map) against the rectangle by
// edge-to-edge distances; overlap detected by edge crossings / containment (returns -1 then).
double bruteClearance(const GridMap& m, const VehicleParams& v, const Pose2& pose) {
  const auto r = v.footprint(pose);
  double best = 1e300;
  const double h = m.resolution() / 2;
  for (int j = -3; j < m.height() + 3; ++j) {
    for (int i = -3; i < m.width() + 3; ++i) {
      if (!m.occupied(i, j)) continue;
      const Vec2 c = m.cellCenter(i, j);
      const std::array<Vec2, 4> sq = {c + Vec2(-h, -h), c + Vec2(h, -h), c + Vec2(h, h),
                                      c + Vec2(-h, h)};
      bool overlap = inside(sq[0], r) || inside(r[0], sq);
      double d = 1e300;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          if (segsCross(r[a], r[(a + 1) % 4], sq[b], sq[(b + 1) % 4])) overlap = true;
          d = std::min(
              {d, segDist(r[a], sq[b], sq[(b + 1) % 4]), segDist(sq[b], r[a], r[(a + 1) % 4])});
        }
      if (overlap) return -1.0;
      best = std::min(best, d);
    }
  }
  return best;
}

}  // namespace

TEST(FootprintChecker, ClearanceMatchesBruteForce) {
  std::mt19937 rng(5);
  VehicleParams v;
  for (int trial = 0; trial < 12; ++trial) {
    const double res = trial % 3 == 0 ? 0.5 : 1.0;
    GridMap m(40, 30, res, Vec2(-3.0, 2.0));
    std::bernoulli_distribution occ(0.03);
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) m.set(i, j, occ(rng));
    const FootprintChecker fc(m, v);
    std::uniform_real_distribution<double> ux(m.origin().x() - 2,
                                              m.origin().x() + m.width() * res + 2);
    std::uniform_real_distribution<double> uy(m.origin().y() - 2,
                                              m.origin().y() + m.height() * res + 2);
    std::uniform_real_distribution<double> uyaw(-kPi, kPi);
    for (int q = 0; q < 60; ++q) {
      const Pose2 p{ux(rng), uy(rng), uyaw(rng)};
      const double bf = bruteClearance(m, v, p);
      const double c = fc.clearance(p, 100.0);
      if (bf < 0) {
        EXPECT_LE(c, 0.0) << trial << " " << q;
      } else {
        EXPECT_NEAR(c, bf, 1e-9) << trial << " " << q;
      }
      EXPECT_LE(fc.clearanceLowerBound(p), std::max(bf, 0.0) + 1e-9);
    }
  }
}

// The swept test (issue 12): the hull of one footprint is the footprint (the exact clearance);
// a straight motion's swept area is the hull of its end footprints (its clearance is the
// minimum over the motion's poses); an arc's footprints stay within the sagitta of the hull of
// its end and middle footprints. squareDistance is the brute force's distance to one square.
TEST(FootprintChecker, SweptClearanceIsTheHullsExactClearance) {
  std::mt19937 rng(11);
  VehicleParams v;
  int straight_close = 0, straight_touch = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double res = trial % 3 == 0 ? 0.5 : 0.25;
    GridMap m(120, 100, res, Vec2(-3.0, 2.0));
    std::bernoulli_distribution occ(0.003);
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) m.set(i, j, occ(rng));
    const FootprintChecker fc(m, v);
    const Vec2 o = m.origin();
    std::uniform_real_distribution<double> ux(o.x() + 8, o.x() + m.width() * res - 8);
    std::uniform_real_distribution<double> uy(o.y() + 8, o.y() + m.height() * res - 8);
    std::uniform_real_distribution<double> uyaw(-kPi, kPi), ulen(0.05, 2.0);
    for (int q = 0; q < 40; ++q) {
      const Pose2 p{ux(rng), uy(rng), uyaw(rng)};
      const double exact = fc.clearance(p, 3.0);
      const AxlePose one[1] = {AxlePose::of(p)};
      const double swept1 = fc.sweptClearance(one, 3.0);
      if (exact >= 3.0) {
        EXPECT_GE(swept1, 3.0 - 1e-9) << trial << " " << q;  // both only bounds at the cap
      } else if (exact > 0.0) {
        EXPECT_NEAR(swept1, exact, 1e-9) << trial << " " << q;
      } else {
        EXPECT_LT(swept1, 0.0) << trial << " " << q;
      }
      // A straight of length d: the dense minimum over its poses (2 mm apart) is within 1 mm of it.
      const double d = ulen(rng);
      const Pose2 e{p.x + d * std::cos(p.yaw), p.y + d * std::sin(p.yaw), p.yaw};
      double dense = 1e9;
      for (double t = 0.0; t <= d; t += 0.002) {
        const Pose2 pt{p.x + t * std::cos(p.yaw), p.y + t * std::sin(p.yaw), p.yaw};
        dense = std::min(dense, fc.clearance(pt, 3.0));
      }
      dense = std::min(dense, fc.clearance(e, 3.0));
      const AxlePose two[2] = {AxlePose::of(e), AxlePose::of(p)};  // either order
      const double swept2 = fc.sweptClearance(two, 3.0);
      if (dense > 0.0 && dense < 3.0) {
        ++straight_close;
        EXPECT_LE(swept2, dense + 1e-9) << trial << " " << q;
        EXPECT_GE(swept2, dense - 0.001 - 1e-9) << trial << " " << q;
      } else if (dense <= 0.0) {
        ++straight_touch;
        EXPECT_LT(swept2, 0.0 + 0.001) << trial << " " << q;
      }
      // A left arc of radius R and length d, hull of its ends and middle, less the sagitta.
      const double r = v.minTurningRadius(), dyaw = d / r;
      const auto arc = [&](double t) {
        const double a = t / r;
        const Vec2 c = p.position() + r * Vec2(-std::sin(p.yaw), std::cos(p.yaw));
        const Vec2 q0 = p.position() - c;
        return Pose2{c.x() + std::cos(a) * q0.x() - std::sin(a) * q0.y(),
                     c.y() + std::sin(a) * q0.x() + std::cos(a) * q0.y(), p.yaw + a};
      };
      double dense_arc = 1e9;
      for (double t = 0.0; t <= d; t += 0.002)
        dense_arc = std::min(dense_arc, fc.clearance(arc(t), 3.0));
      const AxlePose three[3] = {AxlePose::of(p), AxlePose::of(arc(0.5 * d)), AxlePose::of(arc(d))};
      const double rho = std::hypot(v.length_front, r + 0.5 * v.width);
      const double sag = rho * (1.0 - std::cos(0.25 * dyaw));
      EXPECT_LE(fc.sweptClearance(three, 3.0) - sag, std::max(dense_arc, -0.0) + 1e-9)
          << trial << " " << q;
      // One obstacle square: squareDistance against the brute force on a map holding only it.
      GridMap lone(m.width(), m.height(), res, o);
      const Cell k = m.worldToCell(p.position() + Vec2(3.0, 1.5));
      lone.set(k, true);
      const double bf = bruteClearance(lone, v, p);
      const double sd = fc.squareDistance(AxlePose::of(p), lone.cellCenter(k.i, k.j));
      if (bf >= 0.0) {
        EXPECT_NEAR(sd, bf, 1e-9) << trial << " " << q;
      } else {
        EXPECT_LE(sd, 0.0) << trial << " " << q;
      }
    }
  }
  // Two poses of one heading side by side are no straight motion: their hull holds both.
  GridMap lone(60, 60, 0.5);
  lone.set(lone.worldToCell(Vec2(16.2, 8.8)), true);  // just beyond pose a's front-right corner
  const FootprintChecker fl(lone, v);
  const Pose2 a{10.0, 10.0, 0.0}, b{10.0, 13.0, 0.0};
  const AxlePose side[2] = {AxlePose::of(a), AxlePose::of(b)};
  EXPECT_LE(fl.sweptClearance(side, 3.0), fl.clearance(a, 3.0) + 1e-9);
  EXPECT_LE(fl.sweptClearance(side, 3.0), fl.clearance(b, 3.0) + 1e-9);
  EXPECT_GT(straight_close, 100);
  EXPECT_GT(straight_touch, 20);
  const AxlePose five[5] = {};
  EXPECT_THROW(FootprintChecker(GridMap(10, 10, 1.0), v).sweptClearance(five, 1.0),
               std::invalid_argument);
}

TEST(FootprintChecker, TrajectoryMinimumAndContacts) {
  GridMap m(60, 40, 1.0);
  m.set(30, 25, true);  // one obstacle 5 m left of a straight drive along y = 20
  VehicleParams v;
  const FootprintChecker fc(m, v);
  const Trajectory t = interpolatePath({{Gear::Forward, {{10, 20, 0}, {45, 20, 0}}}});
  TrajectoryCheckOptions o;
  o.exact_below_m = 10.0;
  const TrajectoryCheck c = fc.check(t, o);
  EXPECT_TRUE(c.min_clearance_exact);
  // Obstacle square spans y in [25, 26]; the footprint's left side is at y = 21.275.
  EXPECT_NEAR(c.min_clearance_m, 25.0 - 21.275, 1e-9);
  EXPECT_TRUE(c.ok());
  EXPECT_NEAR(c.max_abs_curvature, 0.0, 1e-9);
  o.required_clearance_m = 4.0;
  const TrajectoryCheck c2 = fc.check(t, o);
  ASSERT_EQ(c2.contacts.size(), 1u);
  EXPECT_NEAR(c2.contacts[0].value, 3.725, 1e-9);
  // The worst pose has the obstacle between rear (x - 3) and front (x + 6) of the machine.
  EXPECT_GE(c2.contacts[0].pose.x + 6.0, 30.0 - 1e-6);
  EXPECT_LE(c2.contacts[0].pose.x - 3.0, 31.0 + 1e-6);
  // Driving into the map edge is a contact: the outside counts as occupied.
  const Trajectory out = interpolatePath({{Gear::Forward, {{10, 20, 0}, {57, 20, 0}}}});
  EXPECT_LE(fc.check(out).min_clearance_m, 0.0);
  // Far from everything the reported minimum is a bound, never above the truth.
  TrajectoryCheckOptions far;
  far.exact_below_m = 1.0;
  const TrajectoryCheck cf = fc.check(t, far);
  EXPECT_FALSE(cf.min_clearance_exact);
  EXPECT_LE(cf.min_clearance_m, 3.725 + 1e-9);
  EXPECT_GE(cf.min_clearance_m, 1.0);
  EXPECT_FALSE(fc.check(out).ok());
}

TEST(FootprintChecker, CurvatureLimit) {
  GridMap m(100, 100, 1.0);
  const FootprintChecker fc(m, VehicleParams{});
  // A 90-degree turn of radius ~3 m is far tighter than Thor's 4.85 m.
  const Trajectory t = interpolatePath({{Gear::Forward, {{40, 40, 0}, {43, 43, kPi / 2}}}});
  const TrajectoryCheck c = fc.check(t);
  EXPECT_FALSE(c.curvatureOk());
  EXPECT_GT(c.max_abs_curvature, VehicleParams{}.maxCurvature());
  EXPECT_NEAR(c.max_abs_curvature, t.maxAbsCurvature(0.01), 0.02);
  const Trajectory wide = interpolatePath({{Gear::Forward, {{20, 20, 0}, {40, 40, kPi / 2}}}});
  EXPECT_TRUE(fc.check(wide).curvatureOk());
}

// A spline that runs out along a straight line and comes back in the same gear has a cusp: its
// speed vanishes and the tangent reverses, while C' x C'' stays 0 (no curvature by the formula).
// No machine drives that without a gear change: the check must call it a curvature excess.
TEST(FootprintChecker, CuspInsideOneGearIsACurvatureExcess) {
  GridMap m(100, 100, 1.0);
  const FootprintChecker fc(m, VehicleParams{});
  TrajectorySegment seg;
  seg.direction = Gear::Backward;
  // Backward from (50, 50) heading west (travel east) to x = 55, then back to (50, 50): the
  // tangent of travel is +x on the way out and -x on the way back.
  // Eq. 1 gives the middle waypoint the mean of its chords' directions, which cancel.
  seg.waypoints = {{50, 50, kPi}, {52.5, 50, kPi}, {55, 50, kPi}, {52.5, 50, 0.0}, {50, 50, 0.0}};
  seg.curve = interpolateWaypoints(seg.waypoints, seg.direction);
  const Trajectory t({seg});
  const TrajectoryCheck c = fc.check(t);
  EXPECT_FALSE(c.curvatureOk());
  EXPECT_GT(c.max_abs_curvature, 10.0 * VehicleParams{}.maxCurvature());
}
