#include "sitenav/planning/reapproach.hpp"

#include <algorithm>
#include <cmath>

#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {

bool reapproachSegmentFits(const TrajectorySegment& seg, const FootprintChecker& site,
                           const ReapproachRequest& request) {
  const double kmax = 0.9 * request.max_curvature;
  const double need = request.required_clearance_m;
  const double length = seg.curve.length();
  const int n = std::max(2, static_cast<int>(std::ceil(length / 0.1)) + 1);
  for (int i = 0; i < n; ++i) {
    const double s = length * i / (n - 1);
    const double u = seg.curve.paramAtArcLength(s);
    if (!(std::abs(seg.curve.curvature(u)) <= kmax)) return false;
    if (site.clearanceAbove(seg.poseAt(s), need, 10.0) < need) return false;
  }
  return true;
}

std::optional<Reapproach> planReapproach(const ReapproachRequest& request,
                                         const FootprintChecker& site) {
  const Gear g = request.arrival;
  const Gear away = g == Gear::Forward ? Gear::Backward : Gear::Forward;
  const Pose2& target = request.target;
  const Pose2& from = request.from;
  const Vec2 d = target.heading() * sign(g);  // direction of travel on arrival
  for (const double f : {1.0, 0.7, 0.5, 1.4}) {
    const Vec2 q = target.position() - f * request.distance_m * d;
    const Pose2 pre{q.x(), q.y(), target.yaw};
    if ((pre.position() - from.position()).norm() < 0.5) continue;
    TrajectorySegment a{away, interpolateWaypoints({from, pre}, away), {from, pre}};
    TrajectorySegment b{g, interpolateWaypoints({pre, target}, g), {pre, target}};
    if (!reapproachSegmentFits(a, site, request) || !reapproachSegmentFits(b, site, request))
      continue;
    return Reapproach{std::move(a), std::move(b)};
  }
  return std::nullopt;
}

}  // namespace sitenav
