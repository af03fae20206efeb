#include "planning/trivial_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sitenav {

bool segmentFree(const GridMap& grid, const Vec2& a, const Vec2& b) {
  // Amanatides-Woo traversal in cell units. Where the line passes exactly through a cell corner
  // both side cells are checked, so a diagonal line cannot slip between two occupied cells.
  const double res = grid.resolution();
  const Vec2 p = (a - grid.origin()) / res;
  const Vec2 q = (b - grid.origin()) / res;
  int i = static_cast<int>(std::floor(p.x()));
  int j = static_cast<int>(std::floor(p.y()));
  const int ti = static_cast<int>(std::floor(q.x()));
  const int tj = static_cast<int>(std::floor(q.y()));
  if (grid.occupied(i, j)) return false;
  const Vec2 d = q - p;
  const int si = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int sj = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dtx = si != 0 ? std::abs(1.0 / d.x()) : kInf;
  const double dty = sj != 0 ? std::abs(1.0 / d.y()) : kInf;
  double tx = si > 0 ? (std::floor(p.x()) + 1.0 - p.x()) * dtx
                     : (si < 0 ? (p.x() - std::floor(p.x())) * dtx : kInf);
  double ty = sj > 0 ? (std::floor(p.y()) + 1.0 - p.y()) * dty
                     : (sj < 0 ? (p.y() - std::floor(p.y())) * dty : kInf);
  const long max_steps = std::abs(ti - i) + std::abs(tj - j) + 2;
  for (long n = 0; n < max_steps && (i != ti || j != tj); ++n) {
    if (std::min(tx, ty) > 1.0 + 1e-12) break;  // end point reached (rounding at a cell edge)
    if (std::abs(tx - ty) < 1e-12) {  // through a corner: both side cells, then the diagonal one
      if (grid.occupied(i + si, j) || grid.occupied(i, j + sj)) return false;
      i += si;
      j += sj;
      tx += dtx;
      ty += dty;
    } else if (tx < ty) {
      i += si;
      tx += dtx;
    } else {
      j += sj;
      ty += dty;
    }
    if (grid.occupied(i, j)) return false;
  }
  return !grid.occupied(ti, tj);
}

std::optional<PathSegment> trivialPath(const GridMap& grown, const Pose2& start, const Pose2& goal,
                                       double opening_angle, bool allow_backward) {
  const Vec2 d = goal.position() - start.position();
  const double dist = d.norm();
  if (!(dist > 1e-9)) return std::nullopt;
  if (std::abs(normalizeAngle(goal.yaw - start.yaw)) > opening_angle) return std::nullopt;
  // Fig. 6: angle between the machine's heading and the direction to the target.
  const double bearing = std::abs(normalizeAngle(std::atan2(d.y(), d.x()) - start.yaw));
  Gear gear;
  if (bearing <= opening_angle) {
    gear = Gear::Forward;
  } else if (allow_backward && kPi - bearing <= opening_angle) {
    gear = Gear::Backward;
  } else {
    return std::nullopt;
  }
  if (!segmentFree(grown, start.position(), goal.position())) return std::nullopt;
  return PathSegment{gear, {start, goal}};
}

}  // namespace sitenav
