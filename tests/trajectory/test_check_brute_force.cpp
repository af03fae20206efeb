// FootprintChecker::check (bounds, Lipschitz skipping, early stop) against a brute force that
// measures every pose exactly, on seeded random maps and trajectories.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

constexpr double kHuge = 1e6;  // a clearance cap that is never reached: exact everywhere

// An 80 x 60 cell site with random blocks and scattered cells.
GridMap randomMap(std::mt19937& rng, double res) {
  GridMap m(80, 60, res, Vec2(-5.0, 3.0));
  std::uniform_int_distribution<int> ui(0, m.width() - 1), uj(0, m.height() - 1), us(1, 4);
  std::uniform_int_distribution<int> blocks(2, 9);
  const int nb = blocks(rng);
  for (int b = 0; b < nb; ++b) {
    const int i0 = ui(rng), j0 = uj(rng), w = us(rng), h = us(rng);
    for (int j = j0; j < j0 + h; ++j)
      for (int i = i0; i < i0 + w; ++i) m.set(i, j, true);
  }
  std::bernoulli_distribution occ(0.004);
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i)
      if (occ(rng)) m.set(i, j, true);
  return m;
}

// 1-3 gear segments of a random walk of poses inside the map (cusps between them).
Trajectory randomTrajectory(std::mt19937& rng, const GridMap& m) {
  const double res = m.resolution();
  const Vec2 lo = m.origin() + Vec2(8.0 * res, 8.0 * res);
  const Vec2 hi = m.origin() + Vec2((m.width() - 8) * res, (m.height() - 8) * res);
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  std::uniform_real_distribution<double> uyaw(-kPi, kPi), turn(-0.6, 0.6), step(3.0, 9.0);
  std::uniform_int_distribution<int> nseg(1, 3), nwp(2, 5);
  Pose2 p{ux(rng), uy(rng), uyaw(rng)};
  std::vector<PathSegment> segs;
  const int ns = nseg(rng);
  for (int s = 0; s < ns; ++s) {
    PathSegment seg;
    seg.direction = s % 2 == 0 ? Gear::Forward : Gear::Backward;
    const double sgn = seg.direction == Gear::Forward ? 1.0 : -1.0;
    seg.waypoints.push_back(p);
    const int nw = nwp(rng);
    for (int k = 0; k < nw; ++k) {
      p.yaw = normalizeAngle(p.yaw + turn(rng));
      const double d = step(rng);
      p.x = std::clamp(p.x + sgn * d * std::cos(p.yaw), lo.x(), hi.x());
      p.y = std::clamp(p.y + sgn * d * std::sin(p.yaw), lo.y(), hi.y());
      seg.waypoints.push_back(p);
    }
    segs.push_back(seg);
  }
  return interpolatePath(segs);
}

// Runs of consecutive failing poses of one segment (the checker's rule); `bad(i)` = pose i fails.
struct PoseRun {
  std::size_t first, last, worst;
};
template <class Bad, class Worse>
std::vector<PoseRun> runs(const std::vector<CheckPose>& ps, Bad bad, Worse worse) {
  std::vector<PoseRun> out;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!bad(i)) continue;
    const bool cont = i > 0 && bad(i - 1) && ps[i - 1].segment == ps[i].segment;
    if (!cont) out.push_back({i, i, i});
    out.back().last = i;
    if (worse(i, out.back().worst)) out.back().worst = i;
  }
  return out;
}

// Index of the pose a reported violation names.
std::size_t poseIndex(const std::vector<CheckPose>& ps, const CheckViolation& v) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps[i].segment == v.segment && ps[i].u == v.u) return i;
  return ps.size();
}

struct Brute {
  std::vector<CheckPose> poses;
  std::vector<double> clearance;  // exact at every pose
  std::vector<double> kappa;      // |curvature| from the curve's derivatives, both sides of a knot
};

Brute bruteForce(const FootprintChecker& fc, const Trajectory& t, double spacing) {
  Brute b;
  b.poses = trajectoryCheckPoses(t, spacing);
  for (const CheckPose& p : b.poses) {
    const Pose2 pose{p.position.x(), p.position.y(), std::atan2(p.heading.y(), p.heading.x())};
    b.clearance.push_back(fc.clearance(pose, kHuge));
    const CubicBSpline& cv = t.segments()[static_cast<std::size_t>(p.segment)].curve;
    // curvature(u) takes the span starting at u; the span ending there is just below it.
    const double left = cv.curvature(std::max(cv.uMin(), p.u - 1e-10 * (cv.uMax() - cv.uMin())));
    double k = std::max(std::abs(cv.curvature(p.u)), std::abs(left));
    // A heading reversed between neighbouring poses of one segment: a cusp inside the gear,
    // its finite-difference curvature (the formula gives 0 on a straight-line cusp).
    const std::size_t i = b.kappa.size();
    if (i > 0 && b.poses[i - 1].segment == p.segment && b.poses[i - 1].heading.dot(p.heading) < 0.0)
      k = std::max(k, std::acos(std::clamp(b.poses[i - 1].heading.dot(p.heading), -1.0, 1.0)) /
                          std::max((p.position - b.poses[i - 1].position).norm(), 1e-9));
    b.kappa.push_back(k);
  }
  return b;
}

}  // namespace

TEST(CheckPoses, SpanCurvatureBoundHoldsAndIsTight) {
  std::mt19937 rng(3);
  double worst_ratio = 0.0;
  int finite = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const GridMap m = randomMap(rng, 1.0);
    const Trajectory t = randomTrajectory(rng, m);
    for (const TrajectorySegment& seg : t.segments()) {
      const CubicBSpline& cv = seg.curve;
      for (std::size_t k = 0; k < cv.spanCount(); ++k) {
        const double a = cv.spanBegin(k), b = cv.spanEnd(k);
        double dense = 0.0;
        for (int i = 0; i <= 400; ++i) {
          // Strictly inside the span: curvature(u) at a knot takes the next span.
          const double u = a + (b - a) * std::clamp(i / 400.0, 1e-9, 1.0 - 1e-9);
          dense = std::max(dense, std::abs(cv.curvature(u)));
        }
        const double bound = cv.spanCurvatureBound(k);
        EXPECT_GE(bound, dense * (1.0 - 1e-9)) << trial << " span " << k;
        if (std::isfinite(bound) && dense > 1e-3) {
          ++finite;
          worst_ratio = std::max(worst_ratio, bound / dense);
        }
      }
    }
  }
  EXPECT_GT(finite, 100);
  // Not uselessly loose on these gentle curves (it lets the checker skip whole spans).
  EXPECT_LT(worst_ratio, 10.0);
}

TEST(CheckPoses, SpacingAndCurveAgreement) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const GridMap m = randomMap(rng, 1.0);
    const Trajectory t = randomTrajectory(rng, m);
    for (double spacing : {0.02, 0.1, 0.25}) {
      const auto ps = trajectoryCheckPoses(t, spacing);
      ASSERT_FALSE(ps.empty());
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const TrajectorySegment& seg = t.segments()[static_cast<std::size_t>(ps[i].segment)];
        const CubicBSpline& cv = seg.curve;
        EXPECT_LT((ps[i].position - cv.point(ps[i].u)).norm(), 1e-9);
        const double gear = seg.direction == Gear::Forward ? 1.0 : -1.0;
        EXPECT_LT((ps[i].heading - gear * cv.tangent(ps[i].u)).norm(), 1e-9);
        if (i == 0 || ps[i - 1].segment != ps[i].segment) {
          EXPECT_EQ(ps[i].u, cv.uMin());
          if (i > 0) {
            EXPECT_EQ(ps[i - 1].u,
                      t.segments()[static_cast<std::size_t>(ps[i - 1].segment)].curve.uMax());
          }
          continue;
        }
        // Never farther apart along the curve than the spacing.
        EXPECT_LE(cv.arcLengthAt(ps[i].u) - cv.arcLengthAt(ps[i - 1].u), spacing + 1e-9);
        EXPECT_GT(ps[i].u, ps[i - 1].u);
      }
      EXPECT_EQ(ps.back().u, t.segments().back().curve.uMax());
    }
  }
}

TEST(FootprintCheck, AgreesWithBruteForceOnRandomSites) {
  std::mt19937 rng(2026);
  const VehicleParams v;
  int with_contacts = 0, exact_minimum = 0, far_minimum = 0, with_excess = 0;
  for (int trial = 0; trial < 32; ++trial) {
    const double res = trial % 3 == 0 ? 0.5 : 1.0;
    const GridMap m = randomMap(rng, res);
    const FootprintChecker fc(m, v);
    const Trajectory t = randomTrajectory(rng, m);
    TrajectoryCheckOptions o;
    o.spacing = trial % 2 == 0 ? 0.02 : 0.1;
    o.required_clearance_m = std::array<double, 3>{0.0, 0.5, 1.5}[trial % 3];
    o.exact_below_m = std::array<double, 4>{2.0, 0.5, 4.0, 0.0}[trial % 4];
    const Brute b = bruteForce(fc, t, o.spacing);
    const TrajectoryCheck c = fc.check(t, o);
    ASSERT_EQ(c.poses_checked, b.poses.size()) << trial;
    EXPECT_LE(c.poses_measured, c.poses_bounded);
    const std::size_t n = b.poses.size();

    // Contacts: the same runs with exact worst values, named at a worst pose of the run (the
    // penetration depth has plateaus: ties are broken by the last bits).
    const double req = o.required_clearance_m;
    const auto brute_contacts = runs(
        b.poses, [&](std::size_t i) { return b.clearance[i] <= req; },
        [&](std::size_t i, std::size_t j) { return b.clearance[i] < b.clearance[j]; });
    ASSERT_EQ(c.contacts.size(), brute_contacts.size()) << trial;
    for (std::size_t r = 0; r < brute_contacts.size(); ++r) {
      const PoseRun& run = brute_contacts[r];
      const std::size_t q = poseIndex(b.poses, c.contacts[r]);
      ASSERT_LT(q, n) << trial << " run " << r;
      EXPECT_GE(q, run.first) << trial << " run " << r;
      EXPECT_LE(q, run.last) << trial << " run " << r;
      EXPECT_NEAR(c.contacts[r].value, b.clearance[run.worst], 1e-9) << trial << " run " << r;
      EXPECT_NEAR(b.clearance[q], b.clearance[run.worst], 1e-9);
    }
    with_contacts += !c.contacts.empty();

    // Minimum clearance: exact below required + exact_below_m, else a bound at or above that.
    const std::size_t imin = static_cast<std::size_t>(
        std::min_element(b.clearance.begin(), b.clearance.end()) - b.clearance.begin());
    const double limit = req + o.exact_below_m;
    if (b.clearance[imin] < limit || b.clearance[imin] <= req) {
      EXPECT_TRUE(c.min_clearance_exact) << trial;
      EXPECT_NEAR(c.min_clearance_m, b.clearance[imin], 1e-9) << trial;
      const std::size_t q = poseIndex(b.poses, c.min_clearance_at);
      ASSERT_LT(q, n);
      EXPECT_NEAR(b.clearance[q], b.clearance[imin], 1e-9);
      ++exact_minimum;
    } else {
      EXPECT_FALSE(c.min_clearance_exact) << trial;
      EXPECT_GE(c.min_clearance_m, limit - 1e-9);
      EXPECT_LE(c.min_clearance_m, b.clearance[imin] + 1e-9);  // a lower bound
      ++far_minimum;
    }
    const auto& sp = t.segments()[static_cast<std::size_t>(c.min_clearance_at.segment)];
    EXPECT_LT((c.min_clearance_at.pose.position() - sp.curve.point(c.min_clearance_at.u)).norm(),
              1e-9);

    // Curvature at every pose from the derivatives: the maximum and every run over the limit.
    const std::size_t kmax = static_cast<std::size_t>(
        std::max_element(b.kappa.begin(), b.kappa.end()) - b.kappa.begin());
    EXPECT_NEAR(c.max_abs_curvature, b.kappa[kmax], 1e-7 * (1.0 + b.kappa[kmax])) << trial;
    const double kl = c.curvature_limit;
    const auto brute_excess = runs(
        b.poses, [&](std::size_t i) { return b.kappa[i] > kl; },
        [&](std::size_t i, std::size_t j) { return b.kappa[i] > b.kappa[j]; });
    ASSERT_EQ(c.curvature_excess.size(), brute_excess.size()) << trial;
    for (std::size_t r = 0; r < brute_excess.size(); ++r) {
      const PoseRun& run = brute_excess[r];
      const std::size_t q = poseIndex(b.poses, c.curvature_excess[r]);
      EXPECT_GE(q, run.first);
      EXPECT_LE(q, run.last);
      // Near a cusp both bases lose digits: relative.
      EXPECT_NEAR(c.curvature_excess[r].value, b.kappa[run.worst],
                  1e-7 * (1.0 + b.kappa[run.worst]));
    }
    with_excess += !c.curvature_excess.empty();
    // Reported arc lengths are the curve's.
    for (const CheckViolation& x : c.contacts) {
      double s0 = 0.0;
      for (int k = 0; k < x.segment; ++k)
        s0 += t.segments()[static_cast<std::size_t>(k)].curve.length();
      EXPECT_NEAR(
          x.s, s0 + t.segments()[static_cast<std::size_t>(x.segment)].curve.arcLengthAt(x.u), 1e-9);
    }
  }
  // The seeds exercise every branch.
  EXPECT_GT(with_contacts, 3);
  EXPECT_GT(exact_minimum, 3);
  EXPECT_GE(far_minimum, 2);
  EXPECT_GT(with_excess, 1);
}

TEST(FootprintCheck, NeverMissesAContactBetweenItsPoses) {
  // Independent of the checker's pose grid: arc-length samples every 0.02 m. A contact deeper
  // than what the footprint can change within half a spacing must be found.
  std::mt19937 rng(77);
  const VehicleParams v;
  const double r_far = std::hypot(v.length_front, 0.5 * v.width);
  int deep = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const GridMap m = randomMap(rng, 1.0);
    const FootprintChecker fc(m, v);
    const Trajectory t = randomTrajectory(rng, m);
    TrajectoryCheckOptions o;
    o.spacing = 0.1;
    o.required_clearance_m = 0.5;
    const TrajectoryCheck c = fc.check(t, o);
    const double kmax = std::max(t.maxAbsCurvature(0.01), c.max_abs_curvature);
    const double tol = 0.5 * o.spacing * (1.0 + r_far * kmax) + 1e-9;
    double brute_min = kHuge;
    for (const TrajectorySample& smp : t.sample(0.02))
      brute_min = std::min(brute_min, fc.clearance(smp.pose, kHuge));
    if (brute_min < o.required_clearance_m - tol) {
      ++deep;
      EXPECT_FALSE(c.clearanceOk()) << trial;
    }
    if (c.min_clearance_exact)
      EXPECT_NEAR(c.min_clearance_m, brute_min, tol) << trial;
    else
      EXPECT_GE(brute_min, c.min_clearance_m - tol);
  }
  EXPECT_GT(deep, 2);
}

TEST(FootprintCheck, StopAtFirstContact) {
  GridMap m(100, 40, 1.0);
  for (int i : {30, 50, 70}) m.set(i, 21, true);  // three obstacles the left side runs over
  const FootprintChecker fc(m, VehicleParams{});
  const Trajectory t = interpolatePath({{Gear::Forward, {{10, 20, 0}, {85, 20, 0}}}});
  TrajectoryCheckOptions o;
  o.spacing = 0.05;
  const TrajectoryCheck full = fc.check(t, o);
  ASSERT_EQ(full.contacts.size(), 3u);
  o.stop_at_first_contact = true;
  const TrajectoryCheck first = fc.check(t, o);
  ASSERT_EQ(first.contacts.size(), 1u);
  EXPECT_FALSE(first.ok());
  EXPECT_LT(first.poses_checked, full.poses_checked / 2);
  // The first pose of the first run: the footprint's front corner just touches x = 30.
  const Brute b = bruteForce(fc, t, o.spacing);
  std::size_t i = 0;
  while (b.clearance[i] > 0.0) ++i;
  EXPECT_EQ(first.poses_checked, i + 1);
  EXPECT_NEAR(first.contacts[0].u, b.poses[i].u, 1e-12);
  EXPECT_NEAR(first.contacts[0].value, b.clearance[i], 1e-12);
  EXPECT_LE(first.contacts[0].s, full.contacts[0].s);
  EXPECT_LE(first.min_clearance_m, 0.0);
  EXPECT_TRUE(first.min_clearance_exact);
  // Without a contact the option changes nothing.
  GridMap open(100, 40, 1.0);
  const FootprintChecker fo(open, VehicleParams{});
  const TrajectoryCheck a = fo.check(t, o);
  o.stop_at_first_contact = false;
  const TrajectoryCheck bb = fo.check(t, o);
  EXPECT_TRUE(a.ok());
  EXPECT_EQ(a.poses_checked, bb.poses_checked);
  EXPECT_EQ(a.min_clearance_m, bb.min_clearance_m);
}

TEST(FootprintCheck, SkipsMostPosesInTheOpen) {
  // The Lipschitz carry: far from obstacles almost no pose needs a look-up, yet the curvature
  // of every pose is evaluated.
  GridMap m(200, 60, 1.0);
  for (int i = 0; i < 200; ++i) m.set(i, 45, true);  // a wall 15 m left
  const FootprintChecker fc(m, VehicleParams{});
  const Trajectory t =
      interpolatePath({{Gear::Forward, {{10, 30, 0}, {100, 30, 0}, {180, 32, 0}}}});
  const TrajectoryCheck c = fc.check(t);
  EXPECT_TRUE(c.ok());
  EXPECT_GE(c.poses_checked, 1650u);
  EXPECT_LT(c.poses_bounded * 20, c.poses_checked);
  EXPECT_EQ(c.poses_measured, 0u);
  EXPECT_FALSE(c.min_clearance_exact);
  EXPECT_GE(c.min_clearance_m, 2.0);
  double truth = kHuge;
  for (const CheckPose& p : trajectoryCheckPoses(t, 0.1))
    truth = std::min(truth, fc.clearance({p.position.x(), p.position.y(),
                                          std::atan2(p.heading.y(), p.heading.x())},
                                         kHuge));
  EXPECT_LE(c.min_clearance_m, truth + 1e-9);  // a bound below the truth
}
