#include "sitenav/trajectory/local_interpolation.hpp"

#include <cmath>
#include <stdexcept>

namespace sitenav {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec2 unit(const Vec2& v) {
  const double n = v.norm();
  return n > 0.0 ? Vec2(v / n) : Vec2(1.0, 0.0);
}

}  // namespace

std::vector<Pose2> removeRepeatedWaypoints(const std::vector<Pose2>& waypoints, double tol) {
  std::vector<Pose2> out;
  out.reserve(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Pose2& w = waypoints[i];
    if (out.empty()) {
      out.push_back(w);
      continue;
    }
    const bool last = i + 1 == waypoints.size();
    if ((w.position() - out.back().position()).norm() <= tol) {
      // The last pose carries the segment's end orientation: it replaces a coinciding one.
      if (last && out.size() > 1) out.back() = w;
      continue;
    }
    out.push_back(w);
  }
  return out;
}

std::vector<Vec2> localTangents(const std::vector<Vec2>& Q, const Vec2& t_start,
                                const Vec2& t_end) {
  const std::size_t n = Q.size() - 1;
  std::vector<Vec2> T(n + 1);
  T[0] = unit(t_start);  // eq. 2 (direction of travel)
  T[n] = unit(t_end);
  if (n < 2) return T;
  // Eq. 1: q_k = Q_k - Q_{k-1} (k = 1..n), q_0 = 2 q_1 - q_2, q_{n+1} = 2 q_n - q_{n-1}.
  std::vector<Vec2> q(n + 2);
  for (std::size_t k = 1; k <= n; ++k) q[k] = Q[k] - Q[k - 1];
  q[0] = 2.0 * q[1] - q[2];
  q[n + 1] = 2.0 * q[n] - q[n - 1];
  for (std::size_t k = 1; k + 1 <= n; ++k) {
    const double c0 = std::abs(cross(q[k - 1], q[k]));
    const double c1 = std::abs(cross(q[k + 1], q[k + 2]));
    const double den = c0 + c1;
    const double alpha = den > 0.0 ? c0 / den : 0.5;  // the paper's fallback alpha = 1/2
    const Vec2 v = (1.0 - alpha) * q[k] + alpha * q[k + 1];
    // |V_k| = 0 only at a reversal inside a segment (q_{k+1} anti-parallel to q_k); keep the
    // outgoing chord's direction then.
    T[k] = v.norm() > 1e-12 * (q[k].norm() + q[k + 1].norm()) ? unit(v) : unit(q[k + 1]);
  }
  return T;
}

CubicBSpline interpolateWithTangents(const std::vector<Vec2>& Q, const std::vector<Vec2>& T) {
  if (Q.size() < 2) throw std::invalid_argument("interpolate: needs >= 2 points");
  if (T.size() != Q.size()) throw std::invalid_argument("interpolate: one tangent per point");
  const std::size_t n = Q.size() - 1;
  std::vector<Vec2> ctrl;
  ctrl.reserve(2 * n + 2);
  std::vector<double> u(n + 1, 0.0);  // eq. 7: u_0 = 0
  ctrl.push_back(Q[0]);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 chord = Q[k + 1] - Q[k];  // P_{k,3} - P_{k,0}
    if (!(chord.norm() > 0.0)) throw std::invalid_argument("interpolate: repeated point");
    const Vec2 tk = unit(T[k]), tk1 = unit(T[k + 1]);
    const Vec2 ts = tk + tk1;
    // Eq. 4: a >= 12 > 0 for unit tangents, c < 0, so eq. 5 has one positive root.
    const double a = 16.0 - ts.squaredNorm();
    const double b = 12.0 * chord.dot(ts);
    const double c = -36.0 * chord.squaredNorm();
    const double alpha = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);  // eq. 5
    // Eq. 6: the inner Bézier points.
    const Vec2 p1 = Q[k] + alpha / 3.0 * tk;
    const Vec2 p2 = Q[k + 1] - alpha / 3.0 * tk1;
    ctrl.push_back(p1);  // eq. 8 order: Q_0, P_{0,1}, P_{0,2}, P_{1,1}, ..., P_{n-1,2}, Q_n
    ctrl.push_back(p2);
    // Eq. 7 as corrected (docs/TRAJECTORY.md, "measured tension"): u_{k+1} = u_k + 3 |P_{k,1} -
    // P_{k,0}| (= u_k + alpha).
    u[k + 1] = u[k] + 3.0 * (p1 - Q[k]).norm();
  }
  ctrl.push_back(Q[n]);
  // Eq. 9: U = {0,0,0,0, u_1/u_n, u_1/u_n, ..., u_{n-1}/u_n, u_{n-1}/u_n, 1,1,1,1}. With this
  // parameterisation the curve's speed is u_n at every waypoint from both sides, so double
  // interior knots give C1 and C(u_k / u_n) = Q_k exactly.
  std::vector<double> U;
  U.reserve(2 * n + 6);
  for (int i = 0; i < 4; ++i) U.push_back(0.0);
  for (std::size_t k = 1; k < n; ++k) {
    U.push_back(u[k] / u[n]);
    U.push_back(u[k] / u[n]);
  }
  for (int i = 0; i < 4; ++i) U.push_back(1.0);
  return CubicBSpline(std::move(U), std::move(ctrl));
}

CubicBSpline interpolateWaypoints(const std::vector<Pose2>& waypoints, Gear direction) {
  const std::vector<Pose2> w = removeRepeatedWaypoints(waypoints);
  if (w.size() < 2) throw std::invalid_argument("interpolate: fewer than 2 distinct waypoints");
  std::vector<Vec2> Q;
  Q.reserve(w.size());
  for (const Pose2& p : w) Q.push_back(p.position());
  // Eq. 2 with the direction of travel: -(cos yaw, sin yaw) for a backward segment.
  const auto T =
      localTangents(Q, travelDirection(w.front(), direction), travelDirection(w.back(), direction));
  return interpolateWithTangents(Q, T);
}

TrajectorySegment interpolateSegment(const PathSegment& segment) {
  TrajectorySegment out;
  out.direction = segment.direction;
  out.waypoints = removeRepeatedWaypoints(segment.waypoints);
  out.curve = interpolateWaypoints(out.waypoints, segment.direction);
  return out;
}

Trajectory interpolatePath(const std::vector<PathSegment>& segments) {
  std::vector<TrajectorySegment> out;
  out.reserve(segments.size());
  for (const PathSegment& s : segments) {
    if (removeRepeatedWaypoints(s.waypoints).size() < 2) continue;
    out.push_back(interpolateSegment(s));
  }
  return Trajectory(std::move(out));
}

}  // namespace sitenav
