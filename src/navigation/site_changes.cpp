#include "sitenav/navigation/site_changes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sitenav {

OrientedBox toOrientedBox(const SiteBox& b) {
  return OrientedBox{Vec2(b.x, b.y), b.yaw, 0.5 * b.length, 0.5 * b.width};
}

OrientedBox footprintBox(const Pose2& p, const VehicleParams& v) {
  const double shift = 0.5 * (v.length_front - v.length_rear);  // rear axle -> rectangle centre
  return OrientedBox{p.position() + shift * p.heading(), p.yaw,
                     0.5 * (v.length_front + v.length_rear), 0.5 * v.width};
}

namespace {
/// Half the extent of `b` projected on the unit axis `n`.
double radius(const OrientedBox& b, const Vec2& n) {
  const Vec2 u(std::cos(b.yaw), std::sin(b.yaw));
  const Vec2 w(-u.y(), u.x());
  return b.half_length * std::abs(u.dot(n)) + b.half_width * std::abs(w.dot(n));
}
}  // namespace

bool overlap(const OrientedBox& a, const OrientedBox& b, double margin) {
  const Vec2 d = b.centre - a.centre;
  for (const double yaw : {a.yaw, b.yaw}) {
    const Vec2 u(std::cos(yaw), std::sin(yaw));
    for (const Vec2& n : {u, Vec2(-u.y(), u.x())})
      if (std::abs(d.dot(n)) > radius(a, n) + radius(b, n) + 2.0 * margin) return false;
  }
  return true;
}

double distance(const Vec2& p, const OrientedBox& b) {
  const Vec2 u(std::cos(b.yaw), std::sin(b.yaw));
  const Vec2 d = p - b.centre;
  const double along = std::max(0.0, std::abs(d.dot(u)) - b.half_length);
  const double across = std::max(0.0, std::abs(d.x() * -u.y() + d.y() * u.x()) - b.half_width);
  return std::hypot(along, across);
}

double distance(const OrientedBox& a, const OrientedBox& b) {
  if (overlap(a, b)) return 0.0;
  // Two convex polygons apart: the nearest points include a corner of one of them.
  auto corners = [](const OrientedBox& r) {
    const Vec2 u(std::cos(r.yaw), std::sin(r.yaw));
    const Vec2 w(-u.y(), u.x());
    return std::array<Vec2, 4>{r.centre + r.half_length * u + r.half_width * w,
                               r.centre + r.half_length * u - r.half_width * w,
                               r.centre - r.half_length * u + r.half_width * w,
                               r.centre - r.half_length * u - r.half_width * w};
  };
  double d = std::numeric_limits<double>::infinity();
  for (const Vec2& c : corners(a)) d = std::min(d, distance(c, b));
  for (const Vec2& c : corners(b)) d = std::min(d, distance(c, a));
  return d;
}

std::vector<Cell> cellsInside(const GridMap& map, const SiteBox& box) {
  std::vector<Cell> out;
  const OrientedBox b = toOrientedBox(box);
  const double r = std::hypot(b.half_length, b.half_width);
  const Cell lo = map.worldToCell(b.centre.x() - r, b.centre.y() - r);
  const Cell hi = map.worldToCell(b.centre.x() + r, b.centre.y() + r);
  const Vec2 u(std::cos(b.yaw), std::sin(b.yaw));
  for (int j = std::max(0, lo.j); j <= std::min(map.height() - 1, hi.j); ++j)
    for (int i = std::max(0, lo.i); i <= std::min(map.width() - 1, hi.i); ++i) {
      const Vec2 d = map.cellCenter(i, j) - b.centre;
      if (std::abs(d.dot(u)) <= b.half_length &&
          std::abs(d.x() * -u.y() + d.y() * u.x()) <= b.half_width)
        out.push_back(Cell{i, j});
    }
  return out;
}

CellRect applyBox(GridMap& map, const GridMap& original, const SiteBox& box, bool add,
                  const std::vector<SiteBox>& present) {
  CellRect changed;
  for (const Cell& c : cellsInside(map, box)) {
    map.set(c, add || original.occupied(c));
    changed.include(c);
  }
  if (!add)
    for (const SiteBox& b : present)
      for (const Cell& c : cellsInside(map, b)) map.set(c, true);
  return changed;
}

MoverState moverAt(const Mover& m, double t) {
  MoverState s;
  s.box.half_length = 0.5 * m.length;
  s.box.half_width = 0.5 * m.width;
  if (m.path.empty()) return s;
  s.box.centre = m.path.front();
  if (m.path.size() < 2) return s;
  std::vector<double> acc{0.0};  // arc length at each point
  for (std::size_t i = 1; i < m.path.size(); ++i)
    acc.push_back(acc.back() + (m.path[i] - m.path[i - 1]).norm());
  const double total = acc.back();
  auto headingOf = [&](std::size_t i) {  // of piece i -> i + 1
    const Vec2 d = m.path[i + 1] - m.path[i];
    return std::atan2(d.y(), d.x());
  };
  s.box.yaw = headingOf(0);
  if (!(total > 0.0) || !(m.speed > 0.0) || t <= m.start_t) return s;
  double s_along = m.speed * (t - m.start_t);
  bool back = false;
  if (m.loop) {
    const double period = 2.0 * total;
    s_along = std::fmod(s_along, period);
    if (s_along > total) {
      s_along = period - s_along;
      back = true;
    }
  } else if (s_along >= total) {
    s.box.centre = m.path.back();
    s.box.yaw = headingOf(m.path.size() - 2);
    return s;  // arrived: stands
  }
  std::size_t i = 0;
  while (i + 2 < m.path.size() && acc[i + 1] < s_along) ++i;
  const double piece = acc[i + 1] - acc[i];
  const double f = piece > 0.0 ? (s_along - acc[i]) / piece : 0.0;
  s.box.centre = m.path[i] + f * (m.path[i + 1] - m.path[i]);
  const Vec2 dir = piece > 0.0 ? Vec2((m.path[i + 1] - m.path[i]) / piece) : Vec2(1.0, 0.0);
  s.box.yaw = normalizeAngle(headingOf(i) + (back ? kPi : 0.0));
  s.velocity = (back ? -1.0 : 1.0) * m.speed * dir;
  return s;
}

}  // namespace sitenav
