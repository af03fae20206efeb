// Cubic B-spline and the local interpolation of eqs. 1-9.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sitenav/trajectory/bspline.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"
#include "sitenav/trajectory/trajectory.hpp"

using namespace sitenav;

namespace {

std::vector<Pose2> randomWaypoints(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> step(1.0, 8.0), turn(-1.2, 1.2), yaw(-kPi, kPi);
  std::vector<Pose2> w;
  Vec2 p(0, 0);
  double h = yaw(rng);
  for (int i = 0; i < n; ++i) {
    w.push_back({p.x(), p.y(), yaw(rng)});
    h += turn(rng);
    p += step(rng) * Vec2(std::cos(h), std::sin(h));
  }
  return w;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

TEST(BSpline, RejectsBadKnots) {
  std::vector<Vec2> c(4, Vec2::Zero());
  EXPECT_THROW(CubicBSpline({0, 0, 0, 0, 1, 1, 1}, c), std::invalid_argument);
  EXPECT_THROW(CubicBSpline({0, 0, 0, 0.5, 1, 1, 1, 1}, c), std::invalid_argument);
  EXPECT_THROW(CubicBSpline({0, 0, 0, 0, 0, 0, 0, 0}, c), std::invalid_argument);
  EXPECT_NO_THROW(CubicBSpline({0, 0, 0, 0, 1, 1, 1, 1}, c));
}

TEST(BSpline, BezierSpanMatchesBernsteinForm) {
  const std::vector<Vec2> c = {{0, 0}, {1, 2}, {3, 2}, {4, 0}};
  const CubicBSpline s({0, 0, 0, 0, 2, 2, 2, 2}, c);
  for (double u = 0; u <= 2.0; u += 0.125) {
    const double t = u / 2.0, m = 1 - t;
    const Vec2 b =
        m * m * m * c[0] + 3 * m * m * t * c[1] + 3 * m * t * t * c[2] + t * t * t * c[3];
    EXPECT_NEAR((s.point(u) - b).norm(), 0.0, 1e-12);
    const Vec2 db =
        3 * (m * m * (c[1] - c[0]) + 2 * m * t * (c[2] - c[1]) + t * t * (c[3] - c[2])) / 2.0;
    EXPECT_NEAR((s.derivative(u) - db).norm(), 0.0, 1e-12);
    const Vec2 ddb = 6 * (m * (c[2] - 2 * c[1] + c[0]) + t * (c[3] - 2 * c[2] + c[1])) / 4.0;
    EXPECT_NEAR((s.derivative(u, 2) - ddb).norm(), 0.0, 1e-12);
  }
}

TEST(BSpline, ArcLengthTableInvertsAndMatchesPolyline) {
  std::mt19937 rng(7);
  const CubicBSpline s = interpolateWaypoints(randomWaypoints(rng, 12), Gear::Forward);
  double poly = 0;
  Vec2 prev = s.point(s.uMin());
  const int n = 200000;
  for (int i = 1; i <= n; ++i) {
    const Vec2 p = s.point(s.uMin() + (s.uMax() - s.uMin()) * i / n);
    poly += (p - prev).norm();
    prev = p;
  }
  EXPECT_NEAR(s.length(), poly, 1e-6 * poly);
  for (double x = 0; x <= s.length(); x += s.length() / 37) {
    EXPECT_NEAR(s.arcLengthAt(s.paramAtArcLength(x)), x, 1e-9);
  }
}

TEST(BSpline, TailFromIsTheSameCurveFromThere) {
  std::mt19937 rng(1616);
  for (int trial = 0; trial < 20; ++trial) {
    const CubicBSpline s = interpolateWaypoints(randomWaypoints(rng, 8), Gear::Forward);
    std::uniform_real_distribution<double> frac(0.01, 0.99);
    // Also at a knot (multiplicity 1 or more already).
    const double u = trial % 4 == 0 ? s.knots()[5] : s.uMin() + frac(rng) * (s.uMax() - s.uMin());
    const CubicBSpline t = s.tailFrom(u);
    EXPECT_EQ(t.uMin(), u);
    EXPECT_EQ(t.uMax(), s.uMax());
    for (int i = 0; i <= 50; ++i) {
      const double v = u + (s.uMax() - u) * i / 50.0;
      ASSERT_LT((t.point(v) - s.point(v)).norm(), 1e-9) << "trial " << trial << " v " << v;
      ASSERT_LT((t.derivative(v) - s.derivative(v)).norm(), 1e-7);
    }
    EXPECT_NEAR(t.length(), s.length() - s.arcLengthAt(u), 1e-3);  // (quadrature of a partial span)
  }
  const CubicBSpline s = interpolateWaypoints(randomWaypoints(rng, 5), Gear::Forward);
  EXPECT_EQ(s.tailFrom(s.uMin()).knots(), s.knots());  // not inside: the whole curve
  EXPECT_EQ(s.tailFrom(s.uMax() + 1.0).knots(), s.knots());
}

TEST(LocalInterpolation, InterpolatesEveryWaypointWithEq1And2Tangents) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const int n1 = 2 + trial % 12;
    auto w = randomWaypoints(rng, n1);
    const Gear g = trial % 2 ? Gear::Backward : Gear::Forward;
    const CubicBSpline s = interpolateWaypoints(w, g);
    const std::size_t n = w.size() - 1;
    ASSERT_EQ(s.controlPoints().size(), 2 * n + 2);
    ASSERT_EQ(s.knots().size(), 2 * n + 6);
    std::vector<Vec2> Q;
    for (auto& p : w) Q.push_back(p.position());
    const auto T = localTangents(Q, travelDirection(w.front(), g), travelDirection(w.back(), g));
    // Waypoint k sits at the knot u_k / u_n (eq. 9).
    const auto& U = s.knots();
    for (std::size_t k = 0; k <= n; ++k) {
      const double u = k == 0 ? 0.0 : (k == n ? 1.0 : U[2 + 2 * k]);
      EXPECT_LE((s.point(u) - Q[k]).norm(), 1e-9) << "trial " << trial << " k " << k;
      const Vec2 t = s.tangent(u);
      EXPECT_NEAR(t.dot(T[k]), 1.0, 1e-9);
    }
    // End tangents are the direction of travel (eq. 2).
    EXPECT_NEAR(s.tangent(0.0).dot(travelDirection(w.front(), g)), 1.0, 1e-9);
    EXPECT_NEAR(s.tangent(1.0).dot(travelDirection(w.back(), g)), 1.0, 1e-9);
  }
}

TEST(LocalInterpolation, TangentsFollowEquation1) {
  // Hand check: a right angle corner, symmetric neighbours -> alpha = 1/2, V = mean of chords.
  const std::vector<Vec2> Q = {{0, 0}, {4, 0}, {4, 4}};
  const auto T = localTangents(Q, {1, 0}, {0, 1});
  // q0 = 2q1 - q2 = (8,-4); q3 = 2q2 - q1 = (-4, 8); alpha_1 = |q0 x q1| / (.. + |q2 x q3|)
  const Vec2 q0(8, -4), q1(4, 0), q2(0, 4), q3(-4, 8);
  const double a = std::abs(cross(q0, q1)) / (std::abs(cross(q0, q1)) + std::abs(cross(q2, q3)));
  const Vec2 v = ((1 - a) * q1 + a * q2).normalized();
  EXPECT_NEAR((T[1] - v).norm(), 0.0, 1e-12);
  // Collinear neighbours: both cross products vanish -> alpha = 1/2 fallback.
  const auto T2 = localTangents({{0, 0}, {1, 0}, {3, 0}, {6, 0}}, {1, 0}, {1, 0});
  EXPECT_NEAR((T2[1] - Vec2(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T2[2] - Vec2(1, 0)).norm(), 0.0, 1e-12);
}

TEST(LocalInterpolation, C1AcrossInteriorKnots) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const CubicBSpline s = interpolateWaypoints(randomWaypoints(rng, 8), Gear::Forward);
    const auto& U = s.knots();
    for (std::size_t i = 4; i + 4 < U.size(); i += 2) {
      const double u = U[i], e = 1e-9;
      EXPECT_LE((s.point(u - e) - s.point(u + e)).norm(), 1e-6);
      EXPECT_LE((s.derivative(u - e) - s.derivative(u + e)).norm(), 1e-5 * s.derivative(u).norm());
    }
  }
}

TEST(LocalInterpolation, CollinearGivesStraightLine) {
  std::vector<Pose2> w = {{0, 0, 0.3}, {1, 0.5, 0}, {3, 1.5, 0}, {10, 5, 0.3}};
  for (auto& p : w) p.yaw = std::atan2(0.5, 1.0);
  const CubicBSpline s = interpolateWaypoints(w, Gear::Forward);
  for (double u = 0; u <= 1.0; u += 0.01) {
    const Vec2 p = s.point(u);
    EXPECT_NEAR(p.y() - 0.5 * p.x(), 0.0, 1e-12);
    EXPECT_NEAR(s.curvature(u), 0.0, 1e-9);
  }
  EXPECT_NEAR(s.length(), std::hypot(10, 5), 1e-9);
}

TEST(LocalInterpolation, BackwardSegmentRunsInTravelDirectionWithoutLoop) {
  // Reversing east: the machine faces west (yaw = pi) at every pose.
  const PathSegment seg{Gear::Backward, {{0, 0, kPi}, {5, 0, kPi}, {10, 1, kPi}, {15, 1, kPi}}};
  const TrajectorySegment t = interpolateSegment(seg);
  // With the heading used as tangent (the paper's eq. 2 read literally) the curve would leave
  // westwards and loop back; in the direction of travel x grows monotonically.
  double px = -1e9;
  for (double u = 0; u <= 1.0; u += 0.001) {
    const Vec2 p = t.curve.point(u);
    EXPECT_GT(p.x(), px - 1e-12);
    px = p.x();
  }
  const Trajectory traj({t});
  for (const auto& smp : traj.sample(0.25)) {
    EXPECT_NEAR(std::cos(smp.pose.yaw), -1.0, 0.05);  // heading stays west while reversing
    EXPECT_EQ(smp.direction, Gear::Backward);
  }
  EXPECT_LT(traj.length(), 15.2);
}

TEST(LocalInterpolation, RepeatedWaypointsRemoved) {
  const std::vector<Pose2> w = {{0, 0, 0}, {0, 0, 0}, {5, 0, 0}, {5, 0, 0}, {10, 0, 0.2}};
  const auto r = removeRepeatedWaypoints(w);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r.back().yaw, 0.2);
  EXPECT_NO_THROW(interpolateWaypoints(w, Gear::Forward));
  EXPECT_THROW(interpolateWaypoints({{1, 1, 0}, {1, 1, 0}}, Gear::Forward), std::invalid_argument);
}

TEST(LocalInterpolation, MeasuredTensionOfTheSpec) {
  // docs/TRAJECTORY.md: the lattice 90-degree turn peaks at ~0.39 1/m for b = 4 m; without the
  // waypoint (b, 2b) 0.215 (the figures of docs/TRAJECTORY.md are reproduced with (-2b, 0) kept).
  const double b = 4.0;
  const std::vector<Pose2> full = {
      {-2 * b, 0, 0}, {0, 0, 0}, {b, b, kPi / 4}, {b, 2 * b, kPi / 2}, {b, 4 * b, kPi / 2}};
  const std::vector<Pose2> thin = {{-2 * b, 0, 0}, {0, 0, 0}, {b, b, kPi / 4}, {b, 4 * b, kPi / 2}};
  EXPECT_NEAR(interpolateWaypoints(full, Gear::Forward).maxAbsCurvature(400), 0.39, 0.01);
  EXPECT_NEAR(interpolateWaypoints(thin, Gear::Forward).maxAbsCurvature(400), 0.215, 0.005);
}

TEST(ClosestPoint, AgreesWithDenseBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(-15, 15);
  for (int trial = 0; trial < 60; ++trial) {
    const CubicBSpline s =
        interpolateWaypoints(randomWaypoints(rng, 3 + trial % 10), Gear::Forward);
    // Dense brute force, then a golden-section polish of the best sample: ground truth.
    const int n = 20000;
    for (int qi = 0; qi < 10; ++qi) {
      const Vec2 c = s.point(std::uniform_real_distribution<double>(0, 1)(rng));
      const Vec2 q = c + Vec2(off(rng), off(rng));
      int bi = 0;
      double bd = 1e300;
      for (int i = 0; i <= n; ++i) {
        const double d = (s.point(double(i) / n) - q).norm();
        if (d < bd) bd = d, bi = i;
      }
      double lo = std::max(0.0, (bi - 1.0) / n), hi = std::min(1.0, (bi + 1.0) / n);
      for (int it = 0; it < 100; ++it) {
        const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        if ((s.point(m1) - q).norm() < (s.point(m2) - q).norm())
          hi = m2;
        else
          lo = m1;
      }
      const double truth = std::min(bd, (s.point(0.5 * (lo + hi)) - q).norm());
      const ClosestPoint cp = s.closestPoint(q);
      EXPECT_NEAR(cp.distance, truth, 1e-6) << "trial " << trial;
      EXPECT_NEAR((s.point(cp.u) - q).norm(), cp.distance, 1e-12);
      // The windowed variant with a window covering everything agrees as well.
      const ClosestPoint w = s.closestPointNear(q, 0.5, 2.0 * s.length());
      EXPECT_NEAR(w.distance, truth, 1e-6);
    }
  }
}

TEST(ClosestPoint, WindowedFollowsSelfCrossingPath) {
  // A loop that crosses itself at the origin: figure-eight-like waypoint sequence.
  const std::vector<Pose2> w = {{-20, 0, 0},       {0, 0, 0},           {10, 10, kPi / 2},
                                {0, 20, kPi},      {-10, 10, -kPi / 2}, {0, 0, -kPi / 4 + 0.0},
                                {0, -20, -kPi / 2}};
  std::vector<Pose2> ww = w;
  ww[5].yaw = -kPi / 2;
  const CubicBSpline s = interpolateWaypoints(ww, Gear::Forward);
  // Walk along the curve with a small lateral offset; the windowed query must follow the walk,
  // the global one may jump at the crossing.
  double u = s.uMin();
  double prev_s = 0.0;
  for (double x = 0.0; x <= s.length(); x += 0.2) {
    const double ut = s.paramAtArcLength(x);
    const Vec2 n = Vec2(-s.tangent(ut).y(), s.tangent(ut).x());
    const Vec2 q = s.point(ut) + 0.3 * n;
    const ClosestPoint cp = s.closestPointNear(q, u, 3.0);
    const double sc = s.arcLengthAt(cp.u);
    EXPECT_NEAR(sc, x, 0.5) << "jumped at s = " << x;
    EXPECT_GE(sc, prev_s - 0.5);
    prev_s = sc;
    u = cp.u;
  }
}

TEST(Trajectory, SamplesSpacingPoseAndCurvatureSign) {
  // A left turn driven forward has positive curvature; the same geometry reversed (travel
  // direction turning left) too; yaw = heading.
  const PathSegment fwd{Gear::Forward, {{0, 0, 0}, {10, 10, kPi / 2}}};
  const Trajectory t({interpolateSegment(fwd)});
  const auto smp = t.sample(0.25);
  ASSERT_GT(smp.size(), 10u);
  for (std::size_t i = 1; i < smp.size(); ++i) {
    EXPECT_LE(smp[i].s - smp[i - 1].s, 0.25 + 1e-9);
    EXPECT_LE((smp[i].pose.position() - smp[i - 1].pose.position()).norm(), 0.25 + 1e-9);
  }
  EXPECT_GT(smp[smp.size() / 2].curvature, 0.0);
  EXPECT_NEAR(smp.front().pose.yaw, 0.0, 1e-9);
  EXPECT_NEAR(smp.back().pose.yaw, kPi / 2, 1e-9);
  EXPECT_NEAR(smp.back().s, t.length(), 1e-9);
  // Reversing from (0,0) facing west (yaw pi) towards +x, turning left in travel direction.
  const PathSegment bwd{Gear::Backward, {{0, 0, kPi}, {10, 10, -kPi / 2}}};
  const Trajectory tb({interpolateSegment(bwd)});
  const auto sb = tb.sample(0.25);
  EXPECT_GT(sb[sb.size() / 2].curvature, 0.0);
  EXPECT_NEAR(std::abs(normalizeAngle(sb.front().pose.yaw - kPi)), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(normalizeAngle(sb.back().pose.yaw + kPi / 2)), 0.0, 1e-9);
  EXPECT_NEAR(tb.maxAbsCurvature(0.01), tb.segments()[0].curve.maxAbsCurvature(2000), 1e-3);
}
