#include "sitenav/trajectory/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

Pose2 TrajectorySegment::poseAt(double s) const {
  const double u = curve.paramAtArcLength(std::clamp(s, 0.0, curve.length()));
  const Vec2 p = curve.point(u);
  const Vec2 t = curve.tangent(u);
  const double yaw = std::atan2(t.y(), t.x()) + (direction == Gear::Backward ? kPi : 0.0);
  return Pose2{p.x(), p.y(), normalizeAngle(yaw)};
}

TrajectorySegment TrajectorySegment::tailFrom(double s) const {
  if (!(s > 0.0 && s < curve.length())) return *this;
  const double u = curve.paramAtArcLength(s);
  TrajectorySegment out;
  out.direction = direction;
  out.curve = curve.tailFrom(u);
  out.waypoints.push_back(poseAt(s));
  // The waypoints beyond u. An interpolated curve passes its waypoints at its knots, in order: a
  // walk along the knots finds each; a waypoint at no knot is projected (the global search).
  const std::vector<double>& ks = curve.knots();
  std::size_t j = 0;
  for (const Pose2& w : waypoints) {
    std::size_t k = j;
    while (k < ks.size() && (curve.point(ks[k]) - w.position()).norm() > 1e-6) ++k;
    double uw = 0.0;
    if (k < ks.size()) {
      uw = ks[k];
      j = k;
    } else {
      uw = curve.closestPoint(w.position()).u;
    }
    if (uw > u) out.waypoints.push_back(w);
  }
  return out;
}

double Trajectory::length() const {
  double l = 0.0;
  for (const auto& s : segments_) l += s.curve.length();
  return l;
}

std::vector<TrajectorySample> Trajectory::sample(double spacing) const {
  std::vector<TrajectorySample> out;
  if (!(spacing > 0.0)) spacing = 0.25;
  double s0 = 0.0;
  for (std::size_t si = 0; si < segments_.size(); ++si) {
    const TrajectorySegment& seg = segments_[si];
    if (seg.curve.empty()) continue;
    const double len = seg.curve.length();
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    out.reserve(out.size() + static_cast<std::size_t>(n) + 1);
    for (int j = 0; j <= n; ++j) {
      const double s = len * j / n;
      const double u = seg.curve.paramAtArcLength(s);
      Vec2 p, d1, d2;
      seg.curve.evaluate(u, p, d1, d2);
      TrajectorySample t;
      t.s = s0 + s;
      // The curve runs in the direction of travel; the machine's heading is opposite when
      // reversing (docs/FORMATS.md, "Conventions").
      const double travel_yaw = std::atan2(d1.y(), d1.x());
      t.pose = {p.x(), p.y(),
                normalizeAngle(seg.direction == Gear::Forward ? travel_yaw : travel_yaw + kPi)};
      const double sp = d1.norm();
      t.curvature = sp > 0.0 ? (d1.x() * d2.y() - d1.y() * d2.x()) / (sp * sp * sp) : 0.0;
      t.direction = seg.direction;
      t.segment = static_cast<int>(si);
      out.push_back(t);
    }
    s0 += len;
  }
  return out;
}

double Trajectory::maxAbsCurvature(double spacing) const {
  double m = 0.0;
  for (const auto& seg : segments_) {
    if (seg.curve.empty()) continue;
    // Uniform in u per span: the parameterisation of eq. 7 is close to arc length.
    const double per_span = seg.curve.length() / std::max<std::size_t>(1, seg.curve.spanCount());
    const int n =
        std::clamp(static_cast<int>(std::ceil(per_span / std::max(spacing, 1e-3))), 4, 4096);
    m = std::max(m, seg.curve.maxAbsCurvature(n));
  }
  return m;
}

}  // namespace sitenav
