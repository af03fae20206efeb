// Making one gear segment drivable (docs/TRAJECTORY.md §4): the paper's spline, then smoothed
// and locally repaired variants of the resampled polyline, each verified.
#include "sitenav/trajectory/drivable_segment.hpp"

#include <algorithm>
#include <cmath>

#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {
namespace {

// Solves the symmetric positive definite pentadiagonal system A x = b in place of b (two
// right-hand sides, x and y): A(i,i) = d0[i], A(i,i+1) = d1[i], A(i,i+2) = d2[i]. Banded
// Cholesky, O(n).
void solvePentadiagonal(std::vector<double> d0, std::vector<double> d1, std::vector<double> d2,
                        std::vector<Vec2>& b) {
  const std::size_t n = d0.size();
  // L: diagonal l0, sub-diagonal l1 (L(i,i-1)), sub-sub-diagonal l2 (L(i,i-2)).
  std::vector<double> l0(n), l1(n, 0.0), l2(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= 2) l2[i] = d2[i - 2] / l0[i - 2];
    if (i >= 1) l1[i] = (d1[i - 1] - (i >= 2 ? l2[i] * l1[i - 1] : 0.0)) / l0[i - 1];
    l0[i] = std::sqrt(std::max(d0[i] - l1[i] * l1[i] - l2[i] * l2[i], 1e-300));
  }
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 v = b[i];
    if (i >= 1) v -= l1[i] * b[i - 1];
    if (i >= 2) v -= l2[i] * b[i - 2];
    b[i] = v / l0[i];
  }
  for (std::size_t ii = n; ii-- > 0;) {
    Vec2 v = b[ii];
    if (ii + 1 < n) v -= l1[ii + 1] * b[ii + 1];
    if (ii + 2 < n) v -= l2[ii + 2] * b[ii + 2];
    b[ii] = v / l0[ii];
  }
}

// Ranks attempts: an attempt within the curvature limit beats one over it; then the larger
// clearance (or the smaller curvature) wins.
bool betterAttempt(const TrajectoryCheck& a, const TrajectoryCheck& b) {
  if (a.curvatureOk() != b.curvatureOk()) return a.curvatureOk();
  if (a.curvatureOk()) return a.min_clearance_m > b.min_clearance_m;
  return a.max_abs_curvature < b.max_abs_curvature;
}

}  // namespace

std::vector<Vec2> resamplePolyline(const PathSegment& segment, double spacing) {
  const std::vector<Pose2> w = removeRepeatedWaypoints(segment.waypoints);
  if (w.size() < 2) return {};
  std::vector<double> cum(w.size(), 0.0);
  for (std::size_t i = 1; i < w.size(); ++i)
    cum[i] = cum[i - 1] + (w[i].position() - w[i - 1].position()).norm();
  const double total = cum.back();
  const int m = std::max(6, static_cast<int>(std::ceil(total / std::max(spacing, 1e-3))));
  const double h = total / m;
  std::vector<Vec2> q(static_cast<std::size_t>(m) + 1);
  std::size_t seg = 0;
  for (int i = 0; i <= m; ++i) {
    const double s = i == m ? total : h * i;
    while (seg + 2 < w.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0.0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    q[static_cast<std::size_t>(i)] =
        w[seg].position() + t * (w[seg + 1].position() - w[seg].position());
  }
  q.back() = w.back().position();
  return q;
}

std::vector<Vec2> smoothPolyline(const std::vector<Vec2>& q, const Vec2& t0, const Vec2& tn,
                                 double L, const std::vector<double>& weight) {
  const int m = static_cast<int>(q.size()) - 1;
  if (m < 4) return q;
  const double h = (q[1] - q[0]).norm();
  std::vector<Vec2> p = q;
  // Fixed: p_0 and p_m (the poses), p_1 and p_{m-1} one step along the direction of travel (the
  // end headings). Unknown: p_2..p_{m-2}. Minimise
  //   sum_{r=1}^{m-1} |p_{r-1} - 2 p_r + p_{r+1}|^2 + sum w_i |p_i - q_i|^2,
  // a discrete smoothing spline whose smoothing length is h * w^(-1/4) = L.
  const std::size_t um = static_cast<std::size_t>(m);
  p[1] = q[0] + h * t0.normalized();
  p[um - 1] = q[um] - h * tn.normalized();
  const int N = m - 3;
  const double wd = std::pow(h / std::max(L, 1e-6), 4.0);
  std::vector<double> d0(static_cast<std::size_t>(N)), d1(static_cast<std::size_t>(N), 0.0),
      d2(static_cast<std::size_t>(N), 0.0);
  std::vector<Vec2> rhs(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) {
    const std::size_t i = static_cast<std::size_t>(j) + 2;
    const double wi = wd * (weight.size() == q.size() ? weight[i] : 1.0);
    d0[static_cast<std::size_t>(j)] = wi;
    rhs[static_cast<std::size_t>(j)] = wi * q[i];
  }
  const double c[3] = {1.0, -2.0, 1.0};
  auto unknown = [m](int idx) { return idx >= 2 && idx <= m - 2; };
  for (int r = 1; r <= m - 1; ++r) {
    for (int a = 0; a < 3; ++a) {
      const int ia = r - 1 + a;
      if (!unknown(ia)) continue;
      const std::size_t ja = static_cast<std::size_t>(ia - 2);
      for (int b = 0; b < 3; ++b) {
        const int ib = r - 1 + b;
        if (unknown(ib)) {
          const int off = ib - ia;
          if (off == 0)
            d0[ja] += c[a] * c[b];
          else if (off == 1)
            d1[ja] += c[a] * c[b];
          else if (off == 2)
            d2[ja] += c[a] * c[b];
        } else {
          rhs[ja] -= c[a] * c[b] * p[static_cast<std::size_t>(ib)];
        }
      }
    }
  }
  solvePentadiagonal(std::move(d0), std::move(d1), std::move(d2), rhs);
  for (int j = 0; j < N; ++j) p[static_cast<std::size_t>(j) + 2] = rhs[static_cast<std::size_t>(j)];
  return p;
}

namespace {

// Spline waypoints from a smoothed polyline: every k-th point, the exact end poses.
PathSegment waypointsFromPolyline(const std::vector<Vec2>& p, const PathSegment& segment,
                                  double waypoint_spacing) {
  const std::vector<Pose2> w = removeRepeatedWaypoints(segment.waypoints);
  const std::size_t m = p.size() - 1;
  const double h = (p[1] - p[0]).norm();
  const std::size_t k = std::max<std::size_t>(
      2, static_cast<std::size_t>(std::lround(waypoint_spacing / std::max(h, 1e-9))));
  std::vector<std::size_t> idx = {0};
  for (std::size_t i = k; i + k / 2 < m; i += k) idx.push_back(i);
  idx.push_back(m);
  PathSegment out{segment.direction, {}};
  out.waypoints.reserve(idx.size());
  for (std::size_t n = 0; n < idx.size(); ++n) {
    const std::size_t i = idx[n];
    if (n == 0) {
      out.waypoints.push_back(w.front());
    } else if (i == m) {
      out.waypoints.push_back(w.back());
    } else {
      const Vec2 d = p[i + 1] - p[i - 1];
      double yaw = std::atan2(d.y(), d.x());
      if (segment.direction == Gear::Backward) yaw += kPi;
      out.waypoints.push_back({p[i].x(), p[i].y(), normalizeAngle(yaw)});
    }
  }
  return out;
}

}  // namespace

TrajectorySegment makeDrivableSegment(const PathSegment& segment, const FootprintChecker& checker,
                                      const SplineConfig& cfg, TrajectoryCheck& check,
                                      double& smoothing_length_m, int& local_repairs) {
  TrajectoryCheckOptions opt;
  opt.spacing = cfg.check_spacing_m;
  opt.required_clearance_m = cfg.requiredClearance(checker.vehicle());
  opt.max_curvature = cfg.curvature_margin * checker.vehicle().maxCurvature();
  TrajectorySegment best;
  bool have = false;
  auto consider = [&](TrajectorySegment cand, double L, TrajectoryCheck& c) {
    c = checker.check(Trajectory({cand}), opt);
    if (!have || (c.ok() && !check.ok()) || (!check.ok() && betterAttempt(c, check))) {
      best = std::move(cand);
      check = c;
      smoothing_length_m = L;
      have = true;
    }
    return c.ok();
  };
  TrajectoryCheck c;
  if (cfg.try_paper_waypoints && consider(interpolateSegment(segment), 0.0, c)) return best;
  const std::vector<Vec2> q = resamplePolyline(segment, cfg.resample_spacing_m);
  if (q.size() >= 7) {
    const std::vector<Pose2> w = removeRepeatedWaypoints(segment.waypoints);
    const Vec2 t0 = travelDirection(w.front(), segment.direction);
    const Vec2 tn = travelDirection(w.back(), segment.direction);
    const double h = (q[1] - q[0]).norm();
    const double reach = checker.vehicle().length();
    auto nearest = [&q](const Vec2& x) {
      std::size_t bi = 0;
      double bd = 1e300;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double d = (q[i] - x).squaredNorm();
        if (d < bd) bd = d, bi = i;
      }
      return bi;
    };
    const int max_repairs = cfg.localRepairs();
    for (double L : cfg.smoothingLengths()) {
      std::vector<double> weight(q.size(), 1.0);
      for (int rep = 0; rep <= max_repairs; ++rep) {
        const std::vector<Vec2> p = smoothPolyline(q, t0, tn, L, weight);
        const PathSegment wp = waypointsFromPolyline(p, segment, cfg.waypoint_spacing_m);
        TrajectorySegment cand;
        cand.direction = segment.direction;
        cand.waypoints = removeRepeatedWaypoints(wp.waypoints);
        cand.curve = interpolateWaypoints(cand.waypoints, segment.direction);
        if (consider(std::move(cand), L, c)) return best;
        if (rep == max_repairs) break;
        // Local repair: pull the curve back to the lattice path where the footprint touches
        // (the lattice keeps the rear axle >= growth from obstacles), smooth more where it
        // bends too hard. Only the contacts when both fail: clearance is the hard part.
        auto scale = [&](const Vec2& at, double window, double f) {
          const std::size_t ci = nearest(at);
          const auto span = static_cast<std::size_t>(std::ceil(window / std::max(h, 1e-9)));
          for (std::size_t i = ci > span ? ci - span : 0; i < std::min(q.size(), ci + span + 1);
               ++i)
            weight[i] *= f;
        };
        if (!c.clearanceOk()) {
          for (const CheckViolation& x : c.contacts)
            scale(x.pose.position(), reach, cfg.reweight_factor);
        } else {
          for (const CheckViolation& x : c.curvature_excess)
            scale(x.pose.position(), 2.0 * L, 1.0 / cfg.reweight_factor);
        }
        ++local_repairs;
      }
    }
  }
  if (!have) consider(interpolateSegment(segment), 0.0, c);
  return best;
}

}  // namespace sitenav
