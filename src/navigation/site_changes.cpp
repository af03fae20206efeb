#include "sitenav/navigation/site_changes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sitenav {

OrientedBox toOrientedBox(const SiteBox& b) {
  return OrientedBox{Vec2(b.x, b.y), b.yaw, 0.5 * b.length, 0.5 * b.width};
}

OrientedBox sweptAlong(const Vec2& p0, const Vec2& p1, double half_length, double half_width) {
  const Vec2 d = p1 - p0;
  const double len = d.norm();
  const double yaw = len > 1e-12 ? std::atan2(d.y(), d.x()) : 0.0;
  return OrientedBox{0.5 * (p0 + p1), yaw, 0.5 * len + half_length, half_width};
}

OrientedBox footprintBox(const Pose2& p, const VehicleParams& v) {
  const double shift = 0.5 * (v.length_front - v.length_rear);  // rear axle -> rectangle centre
  return OrientedBox{p.position() + shift * p.heading(), p.yaw,
                     0.5 * (v.length_front + v.length_rear), 0.5 * v.width};
}

BoxAxes::BoxAxes(const OrientedBox& b)
    : c(b.centre),
      u(std::cos(b.yaw), std::sin(b.yaw)),
      w(-u.y(), u.x()),
      hl(b.half_length),
      hw(b.half_width) {}

double BoxAxes::halfDiagonal() const { return std::hypot(hl, hw); }

namespace {
/// Half the extent of `b` projected on the unit axis `n`.
double radius(const BoxAxes& b, const Vec2& n) {
  return b.hl * std::abs(b.u.dot(n)) + b.hw * std::abs(b.w.dot(n));
}
std::array<Vec2, 4> corners(const BoxAxes& b) {
  return {b.c + b.hl * b.u + b.hw * b.w, b.c + b.hl * b.u - b.hw * b.w,
          b.c - b.hl * b.u + b.hw * b.w, b.c - b.hl * b.u - b.hw * b.w};
}
}  // namespace

bool overlap(const BoxAxes& a, const BoxAxes& b, double margin) {
  // Separating axes: the rectangles, each grown by `margin`, overlap.
  const Vec2 d = b.c - a.c;
  for (const Vec2& n : {a.u, a.w, b.u, b.w})
    if (std::abs(d.dot(n)) > radius(a, n) + radius(b, n) + 2.0 * margin) return false;
  return true;
}

namespace {
/// The squared distance from a point to the rectangle (0 inside).
double squaredDistance(const Vec2& p, const BoxAxes& b) {
  const Vec2 d = p - b.c;
  const double along = std::max(0.0, std::abs(d.dot(b.u)) - b.hl);
  const double across = std::max(0.0, std::abs(d.dot(b.w)) - b.hw);
  return along * along + across * across;
}
}  // namespace

double distance(const Vec2& p, const BoxAxes& b) { return std::sqrt(squaredDistance(p, b)); }

double distance(const BoxAxes& a, const BoxAxes& b) {
  if (overlap(a, b)) return 0.0;
  // Two convex polygons apart: the nearest points include a corner of one of them.
  double d2 = std::numeric_limits<double>::infinity();
  for (const Vec2& c : corners(a)) d2 = std::min(d2, squaredDistance(c, b));
  for (const Vec2& c : corners(b)) d2 = std::min(d2, squaredDistance(c, a));
  return std::sqrt(d2);
}

bool overlap(const OrientedBox& a, const OrientedBox& b, double margin) {
  return overlap(BoxAxes(a), BoxAxes(b), margin);
}

double distance(const Vec2& p, const OrientedBox& b) { return distance(p, BoxAxes(b)); }

double distance(const OrientedBox& a, const OrientedBox& b) {
  return distance(BoxAxes(a), BoxAxes(b));
}

std::optional<Cell> touchedCell(const GridMap& map, const OrientedBox& box) {
  const double r = std::hypot(box.half_length, box.half_width);
  const Cell lo = map.worldToCell(box.centre.x() - r, box.centre.y() - r);
  const Cell hi = map.worldToCell(box.centre.x() + r, box.centre.y() + r);
  const double half = 0.5 * map.resolution();
  for (int j = lo.j; j <= hi.j; ++j)
    for (int i = lo.i; i <= hi.i; ++i) {
      if (!map.occupied(i, j)) continue;
      const OrientedBox square{map.cellCenter(i, j), 0.0, half, half};
      if (overlap(square, box))
        return Cell{std::clamp(i, 0, map.width() - 1), std::clamp(j, 0, map.height() - 1)};
    }
  return std::nullopt;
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

MoverPath::MoverPath(Mover m) : m_(std::move(m)) {
  if (m_.path.empty()) return;
  acc_.push_back(0.0);
  for (std::size_t i = 1; i < m_.path.size(); ++i) {
    const Vec2 d = m_.path[i] - m_.path[i - 1];
    acc_.push_back(acc_.back() + d.norm());
    // The direction of a piece as at() heads it (atan2 of the piece, also for a zero piece).
    const double yaw = std::atan2(d.y(), d.x());
    dir_.emplace_back(std::cos(yaw), std::sin(yaw));
  }
}

BoxAxes MoverPath::axesAt(double t) const {
  if (m_.path.size() < 2) return BoxAxes(at(t).box);
  BoxAxes b;
  b.hl = 0.5 * m_.length;
  b.hw = 0.5 * m_.width;
  const Where w = where(t);
  std::size_t i = 0;
  if (w.standing) {
    i = w.s <= 0.0 ? 0 : m_.path.size() - 2;
    b.c = w.s <= 0.0 ? m_.path.front() : m_.path.back();
  } else {
    const auto it = std::lower_bound(acc_.begin() + 1, acc_.end() - 1, w.s);
    i = static_cast<std::size_t>(it - acc_.begin()) - 1;
    const double piece = acc_[i + 1] - acc_[i];
    const double f = piece > 0.0 ? (w.s - acc_[i]) / piece : 0.0;
    b.c = m_.path[i] + f * (m_.path[i + 1] - m_.path[i]);
  }
  // A rectangle turned round is the same rectangle: the driving direction does not matter.
  b.u = dir_[i];
  b.w = Vec2(-b.u.y(), b.u.x());
  return b;
}

MoverPath::Where MoverPath::where(double t) const {
  Where w;
  const double total = length();
  if (m_.path.size() < 2 || !(total > 0.0) || !(m_.speed > 0.0) || t <= m_.start_t) return w;
  w.s = m_.speed * (t - m_.start_t);
  w.standing = false;
  if (m_.loop) {
    const double period = 2.0 * total;
    w.s = std::fmod(w.s, period);
    if (w.s > total) {
      w.s = period - w.s;
      w.back = true;
    }
  } else if (w.s >= total) {
    w.s = total;
    w.standing = true;  // arrived: stands
  }
  return w;
}

MoverState MoverPath::at(double t) const {
  MoverState s;
  s.box.half_length = 0.5 * m_.length;
  s.box.half_width = 0.5 * m_.width;
  s.max_speed = m_.maxSpeed();
  if (m_.path.empty()) return s;
  s.box.centre = m_.path.front();
  if (m_.path.size() < 2) return s;
  auto headingOf = [&](std::size_t i) {  // of piece i -> i + 1
    const Vec2 d = m_.path[i + 1] - m_.path[i];
    return std::atan2(d.y(), d.x());
  };
  s.box.yaw = headingOf(0);
  const Where w = where(t);
  if (w.standing && w.s <= 0.0) return s;
  if (w.standing) {
    s.box.centre = m_.path.back();
    s.box.yaw = headingOf(m_.path.size() - 2);
    return s;
  }
  // The piece holding w.s: the first whose end lies at or beyond it (the last one at most).
  const auto it = std::lower_bound(acc_.begin() + 1, acc_.end() - 1, w.s);
  const auto i = static_cast<std::size_t>(it - acc_.begin()) - 1;
  const double piece = acc_[i + 1] - acc_[i];
  const double f = piece > 0.0 ? (w.s - acc_[i]) / piece : 0.0;
  s.box.centre = m_.path[i] + f * (m_.path[i + 1] - m_.path[i]);
  const Vec2 dir = piece > 0.0 ? Vec2((m_.path[i + 1] - m_.path[i]) / piece) : Vec2(1.0, 0.0);
  s.box.yaw = normalizeAngle(headingOf(i) + (w.back ? kPi : 0.0));
  s.velocity = (w.back ? -1.0 : 1.0) * m_.speed * dir;
  return s;
}

MoverState moverAt(const Mover& m, double t) { return MoverPath(m).at(t); }

}  // namespace sitenav
