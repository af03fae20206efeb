#include "sitenav/trajectory/footprint_checker.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>

namespace sitenav {
namespace {

struct Rect {
  Vec2 c, f, l;
  double hl, hw;
};

Rect rectOf(const VehicleParams& v, const Vec2& p, const Vec2& f) {
  return {p + 0.5 * (v.length_front - v.length_rear) * f, f, Vec2(-f.y(), f.x()),
          0.5 * (v.length_front + v.length_rear), 0.5 * v.width};
}

// Signed distance between an oriented rectangle and an axis-aligned square (centre cs, half
// side h): positive = gap, negative = penetration depth (separating axis theorem). `cut`: once
// the separating-axis bound exceeds it, the exact value is not needed (it is returned as is).
double rectSquareDistance(const Rect& r, const Vec2& cs, double h, double cut) {
  const Vec2 d = cs - r.c;
  const Vec2 axes[4] = {Vec2(1, 0), Vec2(0, 1), r.f, r.l};
  double sep = -std::numeric_limits<double>::infinity();
  for (const Vec2& a : axes) {
    const double rr = r.hl * std::abs(a.dot(r.f)) + r.hw * std::abs(a.dot(r.l));
    const double rs = h * (std::abs(a.x()) + std::abs(a.y()));
    sep = std::max(sep, std::abs(a.dot(d)) - rr - rs);
  }
  if (sep <= 0.0 || sep >= cut) return sep;
  // Disjoint convex polygons: the closest pair involves a vertex of one of them.
  double best = std::numeric_limits<double>::infinity();
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vec2 v = r.c + sx * r.hl * r.f + sy * r.hw * r.l;  // rectangle corner vs square
      const double dx = std::max(std::abs(v.x() - cs.x()) - h, 0.0);
      const double dy = std::max(std::abs(v.y() - cs.y()) - h, 0.0);
      best = std::min(best, std::sqrt(dx * dx + dy * dy));
      const Vec2 w = cs + Vec2(sx * h, sy * h) - r.c;  // square corner vs rectangle
      const double lx = std::max(std::abs(w.dot(r.f)) - r.hl, 0.0);
      const double ly = std::max(std::abs(w.dot(r.l)) - r.hw, 0.0);
      best = std::min(best, std::sqrt(lx * lx + ly * ly));
    }
  }
  return best;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A convex polygon, counter-clockwise, with the outward unit normal of each edge v[k] -> v[k+1].
struct Hull {
  static constexpr int kMax = 4 * FootprintChecker::kMaxSweptPoses;
  std::array<Vec2, kMax> v, n;
  int m = 0;
  Vec2 lo, hi;  // bounding box
};

// The convex hull of the footprint rectangles at `poses` (Andrew's monotone chain; two poses
// of one heading on one line along it, a straight motion, give the rectangle from the rear
// one's back to the front one's front directly).
Hull footprintHull(const VehicleParams& vehicle, std::span<const AxlePose> poses) {
  std::array<Vec2, 2 * Hull::kMax> chain;  // counter-clockwise, the first point repeated last
  int k = 0;
  const Vec2 step = poses.size() == 2 ? Vec2(poses[1].position - poses[0].position) : Vec2::Zero();
  if (poses.size() == 2 && poses[0].heading == poses[1].heading &&
      std::abs(cross(step, poses[0].heading)) <= 1e-12 * (1.0 + step.norm())) {
    const bool ahead = (poses[1].position - poses[0].position).dot(poses[0].heading) >= 0.0;
    const AxlePose& b = poses[ahead ? 0 : 1];
    const AxlePose& f = poses[ahead ? 1 : 0];
    const std::array<Vec2, 4> back = vehicle.footprint(b.position, b.heading);
    const std::array<Vec2, 4> front = vehicle.footprint(f.position, f.heading);
    chain = {back[0], front[1], front[2], back[3], back[0]};  // rear-right, front-right, ...
    k = 5;
  } else {
    std::array<Vec2, Hull::kMax> pts;
    int np = 0;
    for (const AxlePose& p : poses)
      for (const Vec2& c : vehicle.footprint(p.position, p.heading)) pts[np++] = c;
    for (int i = 1; i < np; ++i) {  // insertion sort by (x, y): a dozen points
      const Vec2 p = pts[i];
      int j = i;
      for (;
           j > 0 && (p.x() < pts[j - 1].x() || (p.x() == pts[j - 1].x() && p.y() < pts[j - 1].y()));
           --j)
        pts[j] = pts[j - 1];
      pts[j] = p;
    }
    const auto turn = [&](const Vec2& a, const Vec2& b, const Vec2& c) {
      return cross(b - a, c - a);
    };
    for (int i = 0; i < np; ++i) {  // lower chain
      while (k >= 2 && turn(chain[k - 2], chain[k - 1], pts[i]) <= 0.0) --k;
      chain[k++] = pts[i];
    }
    for (int i = np - 2, lower = k + 1; i >= 0; --i) {  // upper chain
      while (k >= lower && turn(chain[k - 2], chain[k - 1], pts[i]) <= 0.0) --k;
      chain[k++] = pts[i];
    }
  }
  Hull h;
  h.lo = h.hi = chain[0];
  for (int i = 0; i + 1 < k && h.m < Hull::kMax; ++i) {  // the last point repeats the first
    const Vec2 d = chain[i + 1] - chain[i];
    const double len = d.norm();
    if (!(len > 1e-12)) continue;
    h.v[h.m] = chain[i];
    h.n[h.m] = Vec2(d.y(), -d.x()) / len;
    ++h.m;
    h.lo = h.lo.cwiseMin(chain[i]);
    h.hi = h.hi.cwiseMax(chain[i]);
  }
  return h;
}

// Signed distance between a convex polygon and an axis-aligned square (centre cs, half side h),
// as rectSquareDistance: positive = gap (exact), otherwise the separating-axis overlap.
double hullSquareDistance(const Hull& hull, const Vec2& cs, double h, double cut) {
  double sep = std::max({hull.lo.x() - cs.x(), cs.x() - hull.hi.x(), hull.lo.y() - cs.y(),
                         cs.y() - hull.hi.y()}) -
               h;
  for (int k = 0; k < hull.m && sep < cut; ++k) {
    const Vec2& nk = hull.n[k];
    sep = std::max(sep, nk.dot(cs - hull.v[k]) - h * (std::abs(nk.x()) + std::abs(nk.y())));
  }
  if (sep <= 0.0 || sep >= cut) return sep;
  // Disjoint: the closest pair is a polygon vertex and the square, or a polygon edge and the
  // square's corner that lies farthest out along the edge's inward normal.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < hull.m; ++k) {
    const Vec2& a = hull.v[k];
    const Vec2& b = hull.v[k + 1 == hull.m ? 0 : k + 1];
    const double dx = std::max(std::abs(a.x() - cs.x()) - h, 0.0);
    const double dy = std::max(std::abs(a.y() - cs.y()) - h, 0.0);
    best = std::min(best, dx * dx + dy * dy);
    const Vec2& nk = hull.n[k];
    const Vec2 q = cs - h * Vec2(nk.x() >= 0.0 ? 1.0 : -1.0, nk.y() >= 0.0 ? 1.0 : -1.0);
    const Vec2 e = b - a;
    const double t = std::clamp((q - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - a - t * e).squaredNorm());
  }
  return std::sqrt(best);
}

double kappaOf(const Vec2& d1, const Vec2& d2) {
  const double sp = d1.norm();
  return sp > 0.0 ? cross(d1, d2) / (sp * sp * sp) : 0.0;
}

// One span of a segment as the pose grid sees it: evaluated in its power basis (Horner) from
// its Bézier points, without de Boor or a span search. Poses are t = i / n for i < n, and
// i = n on the last span of a segment (the other knots are emitted by the next span at t = 0).
struct SpanView {
  const CubicBSpline* curve = nullptr;
  std::size_t index = 0;  // span index within the curve
  int segment = 0;
  double gear = 1.0;        // +1 forward, -1 backward: machine heading = gear * tangent
  Vec2 b0, c1, c2, c3;      // C(t) = b0 + c1 t + c2 t^2 + c3 t^3, t in [0, 1]
  double vmax = 0.0;        // upper bound of |dC/dt| over the span: arc length <= vmax
  int n = 1;                // steps of the span
  bool last = false;        // last span of its segment: emits t = 1 as well
  double left_kappa = 0.0;  // curvature just before t = 0 (end of the previous span), else 0

  SpanView(const TrajectorySegment& seg, int si, std::size_t k, double spacing) {
    // Guards a degenerate curve from an absurd sample count; real spans are metres long.
    constexpr double kMaxStepsPerSpan = 1e7;
    curve = &seg.curve;
    index = k;
    segment = si;
    gear = seg.direction == Gear::Forward ? 1.0 : -1.0;
    const std::array<Vec2, 4>& b = seg.curve.spanBezier(k);
    b0 = b[0];
    c1 = 3.0 * (b[1] - b[0]);
    c2 = 3.0 * (b[2] - 2.0 * b[1] + b[0]);
    c3 = b[3] - 3.0 * b[2] + 3.0 * b[1] - b[0];
    // C'(t) is the quadratic Bézier 3(b1-b0), 3(b2-b1), 3(b3-b2): its speed never exceeds the
    // largest of those (convex hull), so steps of vmax / n <= spacing in arc length.
    vmax = 3.0 * std::max({(b[1] - b[0]).norm(), (b[2] - b[1]).norm(), (b[3] - b[2]).norm()});
    n = static_cast<int>(std::clamp(std::ceil(vmax / spacing), 1.0, kMaxStepsPerSpan));
    last = k + 1 == seg.curve.spanCount();
    if (k > 0) {
      // The interpolant is only C1 at its knots: the curvature jumps there, and the knot pose
      // carries the one-sided value of larger magnitude.
      const std::array<Vec2, 4>& p = seg.curve.spanBezier(k - 1);
      left_kappa = kappaOf(3.0 * (p[3] - p[2]), 6.0 * (p[3] - 2.0 * p[2] + p[1]));
    }
  }
  int poseCount() const { return n + (last ? 1 : 0); }
  Vec2 d1(double t) const { return c1 + t * (2.0 * c2 + 3.0 * t * c3); }
  Vec2 d2(double t) const { return 2.0 * c2 + 6.0 * t * c3; }
  Vec2 point(double t) const { return b0 + t * (c1 + t * (c2 + t * c3)); }
  double tOf(int i) const { return i == n ? 1.0 : double(i) / n; }
  double uOf(int i) const {
    const double ua = curve->spanBegin(index), ub = curve->spanEnd(index);
    return i == n ? ub : ua + (ub - ua) * tOf(i);
  }
  // Heading where the speed vanishes: the direction the curve leaves in (C'' there).
  Vec2 headingAt(const Vec2& d1t, double sp, double t) const {
    if (sp > 0.0) return gear * d1t / sp;
    const Vec2 a = d2(t);
    return a.norm() > 0.0 ? Vec2(gear * a.normalized()) : Vec2(Vec2::UnitX());
  }
  CheckPose pose(int i) const {
    const double t = tOf(i);
    const Vec2 v = d1(t);
    const double sp = v.norm();
    const double kappa = sp > 0.0 ? cross(v, d2(t)) / (sp * sp * sp) : 0.0;
    CheckPose cp;
    cp.segment = segment;
    cp.u = uOf(i);
    cp.position = point(t);
    cp.heading = headingAt(v, sp, t);
    cp.curvature = (i == 0 && std::abs(left_kappa) > std::abs(kappa)) ? left_kappa : kappa;
    return cp;
  }
};

template <class F>
void forEachSpan(const Trajectory& traj, double spacing, F&& f) {
  if (!(spacing > 0.0)) spacing = 0.1;
  for (std::size_t si = 0; si < traj.segments().size(); ++si) {
    const TrajectorySegment& seg = traj.segments()[si];
    for (std::size_t k = 0; k < seg.curve.spanCount(); ++k)
      if (!f(SpanView(seg, static_cast<int>(si), k, spacing))) return;
  }
}

}  // namespace

std::vector<CheckPose> trajectoryCheckPoses(const Trajectory& trajectory, double spacing) {
  std::vector<CheckPose> out;
  forEachSpan(trajectory, spacing, [&out](const SpanView& sv) {
    for (int i = 0; i < sv.poseCount(); ++i) out.push_back(sv.pose(i));
    return true;
  });
  return out;
}

FootprintChecker::FootprintChecker(const GridMap& original, const VehicleParams& vehicle,
                                   double field_cap_m)
    : FootprintChecker(std::make_shared<const GridMap>(original), vehicle, field_cap_m) {}

FootprintChecker::FootprintChecker(std::shared_ptr<const GridMap> original,
                                   const VehicleParams& vehicle, double field_cap_m)
    : FootprintChecker(original, vehicle, [&] {
        if (!(field_cap_m > 0.0))
          throw std::invalid_argument("FootprintChecker: field_cap_m must be > 0");
        if (!original) throw std::invalid_argument("FootprintChecker: null map");
        return std::make_shared<const ObstacleField>(*original, field_cap_m);
      }()) {}

FootprintChecker::FootprintChecker(const GridMap& original, const VehicleParams& vehicle,
                                   std::shared_ptr<const ObstacleField> obstacles)
    : FootprintChecker(std::make_shared<const GridMap>(original), vehicle, std::move(obstacles)) {}

FootprintChecker::FootprintChecker(std::shared_ptr<const GridMap> original,
                                   const VehicleParams& vehicle,
                                   std::shared_ptr<const ObstacleField> obstacles)
    : map_(std::move(original)), vehicle_(vehicle) {
  if (!map_) throw std::invalid_argument("FootprintChecker: null map");
  res_ = map_->resolution();
  org_ = map_->origin();
  if (!obstacles) throw std::invalid_argument("FootprintChecker: null obstacle field");
  if (obstacles->paddedWidth() != map_->width() + 2 ||
      obstacles->paddedHeight() != map_->height() + 2 ||
      obstacles->resolution() != map_->resolution() || obstacles->origin() != map_->origin())
    throw std::invalid_argument("FootprintChecker: the obstacle field is of another map");
  attach(std::move(obstacles));
  // Discs along the centre line, each piece at most 0.45 widths long: the radius exceeds the
  // half width by < 0.12 m for Thor, so the bound stays tight beside lateral obstacles.
  const double len = vehicle_.length(), wid = std::max(vehicle_.width, 1e-3);
  const int nd = std::max(1, static_cast<int>(std::ceil(len / (0.45 * wid))));
  const double piece = len / nd;
  disc_radius_ = std::hypot(0.5 * piece, 0.5 * vehicle_.width);
  for (int k = 0; k < nd; ++k) disc_x_.push_back(-vehicle_.length_rear + (k + 0.5) * piece);
  r_far_ = vehicle_.footprintRadius();
}

void FootprintChecker::attach(std::shared_ptr<const ObstacleField> obstacles) {
  obstacles_ = std::move(obstacles);
  pw_ = obstacles_->paddedWidth();
  ph_ = obstacles_->paddedHeight();
  occ_ = &obstacles_->occupancy();
  boundary_ = &obstacles_->boundary();
  vdist_ = obstacles_->cornerRow(0);
}

FootprintChecker FootprintChecker::withChanges(const GridMap& map, const CellRect& changed) const {
  return withChanges(std::make_shared<const GridMap>(map), changed);
}

FootprintChecker FootprintChecker::withChanges(std::shared_ptr<const GridMap> map,
                                               const CellRect& changed) const {
  if (!map) throw std::invalid_argument("FootprintChecker::withChanges: null map");
  const GridMap& mine = this->map();
  if (map->width() != mine.width() || map->height() != mine.height() ||
      map->resolution() != mine.resolution() || map->origin() != mine.origin())
    throw std::invalid_argument(
        "FootprintChecker::withChanges: the changed map has another size or frame");
  if (!obstacles_) return FootprintChecker(std::move(map), vehicle_, kNoCap);
  FootprintChecker out = *this;
  out.attach(std::make_shared<const ObstacleField>(obstacles_->withChanges(*map, changed)));
  out.map_ = std::move(map);
  return out;
}

const GridMap& FootprintChecker::map() const {
  static const GridMap kNone;
  return map_ ? *map_ : kNone;
}

double FootprintChecker::pointDistance(const Vec2& x) const {
  const double res = res_;
  // Corner lattice coordinates: corner (a, b) is at origin + res * (a - 1, b - 1).
  const double gx = (x.x() - org_.x()) / res + 1.0;
  const double gy = (x.y() - org_.y()) / res + 1.0;
  if (!(gx >= 0.0 && gy >= 0.0 && gx <= pw_ && gy <= ph_)) return 0.0;  // beyond the frame
  const int a = std::min(static_cast<int>(gx), pw_ - 1),
            b = std::min(static_cast<int>(gy), ph_ - 1);
  const double fx = gx - a, fy = gy - b, ex = 1.0 - fx, ey = 1.0 - fy;
  const std::size_t vw = static_cast<std::size_t>(pw_) + 1;
  const float* d0 = vdist_ + static_cast<std::size_t>(b) * vw + a;
  const float* d1 = d0 + vw;
  // The distance is 1-Lipschitz: every corner of the point's cell gives a lower bound.
  const double d = std::max(
      std::max(d0[0] - std::sqrt(fx * fx + fy * fy), d0[1] - std::sqrt(ex * ex + fy * fy)),
      std::max(d1[0] - std::sqrt(fx * fx + ey * ey), d1[1] - std::sqrt(ex * ex + ey * ey)));
  return std::max(d, 0.0) * res;
}

double FootprintChecker::lowerBound(const Vec2& p, const Vec2& f, double stop_below) const {
  double lb = std::numeric_limits<double>::infinity();
  for (double x : disc_x_) {
    lb = std::min(lb, pointDistance(p + x * f) - disc_radius_);
    if (lb <= stop_below) break;
  }
  return lb;
}

double FootprintChecker::clearanceLowerBound(const Pose2& pose) const {
  if (!vdist_) return -std::numeric_limits<double>::infinity();
  return lowerBound(pose.position(), pose.heading(), -std::numeric_limits<double>::infinity());
}

double FootprintChecker::clearanceAbove(const AxlePose& pose, double accept, double cap) const {
  if (!vdist_) return -std::numeric_limits<double>::infinity();
  const Vec2& p = pose.position;
  const Vec2& f = pose.heading;
  const double lb = lowerBound(p, f, accept);  // stops as soon as it is no more than `accept`
  if (lb > accept) return lb;
  return exactClearance(p, f, cap);
}

int FootprintChecker::paddedCell(double v, double org, int n) const {
  // Clamped before the int conversion, which then truncates a non-negative value: the floor.
  const double c = (v - org) / res_ + 1.0;
  return c >= 0.0 ? static_cast<int>(std::min(c, double(n - 1))) : 0;
}

double FootprintChecker::beyondFrame(const Vec2& lo, const Vec2& hi) const {
  const double res = res_;
  const Vec2 o = org_;
  const Vec2 mlo = o - Vec2(res, res);
  const Vec2 mhi = o + Vec2(((pw_ - 2) + 1) * res, ((ph_ - 2) + 1) * res);
  return std::max({mlo.x() - lo.x(), mlo.y() - lo.y(), hi.x() - mhi.x(), hi.y() - mhi.y()});
}

bool FootprintChecker::freeAt(const Vec2& x) const {
  const Vec2 o = org_;
  return !occ_->test(paddedCell(x.x(), o.x(), pw_), paddedCell(x.y(), o.y(), ph_));
}

template <class Dist>
double FootprintChecker::scanSquares(const PaddedBits& cells, const Vec2& lo, const Vec2& hi,
                                     double cap, double stop_below, Dist&& dist,
                                     Vec2* nearest) const {
  const double res = res_, h = 0.5 * res;
  const Vec2 o = org_;
  // Padded cell range of the box grown by the cap (the box is inside the padded map).
  const int i0 = paddedCell(lo.x() - cap, o.x(), pw_), i1 = paddedCell(hi.x() + cap, o.x(), pw_);
  const int j0 = paddedCell(lo.y() - cap, o.y(), ph_), j1 = paddedCell(hi.y() + cap, o.y(), ph_);
  double best = cap;
  for (int J = j0; J <= j1; ++J) {
    const double cy = o.y() + (J - 0.5) * res;
    // The vertical gap between the row and the box is a separating axis: a lower bound of
    // every signed distance in the row (gap or overlap).
    if (std::max(lo.y() - cy, cy - hi.y()) - h >= best) continue;
    const std::uint64_t* row = cells.row(J);
    for (int w = i0 >> 6; w <= i1 >> 6; ++w) {
      std::uint64_t bits = row[w];
      if (w == i0 >> 6) bits &= ~std::uint64_t{0} << (i0 & 63);
      if (w == i1 >> 6 && (i1 & 63) < 63) bits &= (std::uint64_t{1} << ((i1 & 63) + 1)) - 1;
      for (; bits; bits &= bits - 1) {
        const int I = w * 64 + std::countr_zero(bits);
        const Vec2 cs(o.x() + (I - 0.5) * res, cy);
        const double d = dist(cs, best);
        if (!(d < best)) continue;
        best = d;
        if (nearest) *nearest = cs;
        if (best < stop_below) return best;
      }
    }
  }
  return best;
}

double FootprintChecker::exactClearance(const Vec2& p, const Vec2& f, double cap) const {
  const double res = res_, h = 0.5 * res;
  const Rect r = rectOf(vehicle_, p, f);
  const Vec2 ext = (r.hl * r.f).cwiseAbs() + (r.hw * r.l).cwiseAbs();
  const Vec2 lo = r.c - ext, hi = r.c + ext;
  // Beyond the one-cell frame everything is occupied too: a corner out there is a contact.
  const double out = beyondFrame(lo, hi);
  if (out >= 0.0) return -std::max(out, res);
  const double hd = h * std::sqrt(2.0);
  const double reach = std::hypot(r.hl, r.hw) + hd;
  const auto dist = [&](const Vec2& cs, double best) {
    const Vec2 d = cs - r.c;
    if (best >= 0.0) {
      // A gap: the square lies within h sqrt(2) of its centre, so it cannot come nearer
      // when its centre is best + h sqrt(2) or more from the rectangle (rectangle frame).
      const double ax = std::max(std::abs(d.dot(r.f)) - r.hl, 0.0);
      const double ay = std::max(std::abs(d.dot(r.l)) - r.hw, 0.0);
      if (ax * ax + ay * ay >= (best + hd) * (best + hd)) return best;
    } else if (std::max(std::abs(d.x()), std::abs(d.y())) - reach >= best) {
      // An overlap: along the world axes (two of the separating axes) the overlap is at
      // most reach - |d.x| and reach - |d.y|, so no deeper one is possible.
      return best;
    }
    return rectSquareDistance(r, cs, h, best);
  };
  const double kNoStop = -std::numeric_limits<double>::infinity();
  // A footprint that touches no boundary square and whose centre lies in a free cell touches
  // no obstacle (it cannot reach an inner square without crossing the boundary), and its
  // nearest obstacle point lies on a boundary square: the boundary alone gives the exact value.
  const double on_boundary = scanSquares(*boundary_, lo, hi, cap, kNoStop, dist);
  if (on_boundary >= 0.0 && freeAt(r.c)) return on_boundary;
  return scanSquares(*occ_, lo, hi, cap, kNoStop, dist);  // an overlap: its depth over every square
}

double FootprintChecker::sweptClearance(std::span<const AxlePose> poses, double cap,
                                        double stop_below, Vec2* nearest) const {
  const double res = res_, h = 0.5 * res;
  if (nearest) *nearest = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  if (!vdist_ || poses.empty()) return -std::numeric_limits<double>::infinity();
  if (poses.size() > kMaxSweptPoses)
    throw std::invalid_argument("FootprintChecker::sweptClearance: more than 4 poses");
  const Hull hull = footprintHull(vehicle_, poses);
  if (beyondFrame(hull.lo, hull.hi) >= 0.0) return -res;
  const auto dist = [&](const Vec2& cs, double best) {
    return hullSquareDistance(hull, cs, h, best);
  };
  // As in exactClearance: the boundary squares alone decide, given one free point inside (the
  // first footprint's centre); a value below max(stop_below, 0) ends the scan.
  const double on_boundary =
      scanSquares(*boundary_, hull.lo, hull.hi, cap, std::max(stop_below, 0.0), dist, nearest);
  const AxlePose& p = poses.front();
  const Vec2 centre = p.position + 0.5 * (vehicle_.length_front - vehicle_.length_rear) * p.heading;
  return on_boundary >= 0.0 && freeAt(centre) ? on_boundary : -res;
}

double FootprintChecker::squareDistance(const AxlePose& pose, const Vec2& square,
                                        double cut) const {
  return rectSquareDistance(rectOf(vehicle_, pose.position, pose.heading), square, 0.5 * res_, cut);
}

double FootprintChecker::clearance(const Pose2& pose, double cap) const {
  if (!vdist_) return -std::numeric_limits<double>::infinity();
  const Vec2 p = pose.position(), f = pose.heading();
  const double lb = lowerBound(p, f, cap);
  if (lb >= cap) return lb;
  return exactClearance(p, f, cap);
}

// One whole-trajectory check (check()): the walk over the poses of every span with the state
// it carries from pose to pose (the proven clearance bound, the runs of violations, the
// minimum so far), then the report.
struct FootprintChecker::CheckWalk {
  static constexpr double kInfD = std::numeric_limits<double>::infinity();
  // A measurement reaches this far beyond what is needed, so that its value proves the next
  // poses clear for a while (a wider look costs more cells per measurement).
  static constexpr double kMeasureBeyond = 1.0;

  const FootprintChecker& fc;
  const TrajectoryCheckOptions& opt;
  TrajectoryCheck& out;
  double req = 0.0, limit = 0.0, klimit = 0.0;
  bool have_map = false;
  double kappa_floor = 0.0;  // a curvature the maximum will reach (see kappaFloor)
  double best = kInfD;       // exact minimum (when found)
  bool best_found = false;
  CheckPose best_at;
  double min_known = kInfD;  // smallest proven bound (over the poses not measured below limit)
  CheckPose min_known_at;
  CheckPose max_kappa_at;
  bool in_contact = false, in_excess = false;
  int run_segment = -1;
  double carried = -kInfD;  // proven clearance bound of the current pose
  bool first = true;
  double last_step = 0.0;                                    // bound of the previous span's steps
  Vec2 seg_end_p = Vec2::Zero(), seg_end_f = Vec2::UnitX();  // end pose of the last segment
  // The previous evaluated pose when it is this pose's direct neighbour in the same segment: a
  // heading that turns by more than 90 degrees between two neighbours is a cusp inside one gear
  // (the speed of the spline vanishes and the tangent reverses). The curvature formula misses a
  // cusp on a straight line (C' x C'' = 0 there), so it is reported as the finite-difference
  // curvature of the turn.
  bool have_prev = false;
  Vec2 prev_p = Vec2::Zero(), prev_f = Vec2::UnitX();

  CheckWalk(const FootprintChecker& checker, const TrajectoryCheckOptions& options,
            TrajectoryCheck& result)
      : fc(checker), opt(options), out(result) {
    out.curvature_limit = opt.max_curvature > 0.0 ? opt.max_curvature : fc.vehicle_.maxCurvature();
    out.required_clearance_m = opt.required_clearance_m;
    req = opt.required_clearance_m;
    limit = req + std::max(opt.exact_below_m, 0.0);
    klimit = out.curvature_limit;
    have_map = fc.vdist_ != nullptr;
  }

  static CheckViolation violation(const CheckPose& cp, double value) {
    CheckViolation v;
    v.segment = cp.segment;
    v.u = cp.u;
    v.pose = {cp.position.x(), cp.position.y(), std::atan2(cp.heading.y(), cp.heading.x())};
    v.value = value;
    return v;  // s is filled in at the end (arc length only for the reported poses)
  }

  // A curvature the maximum will reach (that of real poses: the spans' first), so that poses
  // of spans whose analytic bound stays below it need no curvature evaluated. Not when
  // stopping early: the figures then describe the poses before the stop.
  void kappaFloor(const Trajectory& traj) {
    if (opt.stop_at_first_contact) return;
    for (const TrajectorySegment& seg : traj.segments())
      for (std::size_t k = 0; k < seg.curve.spanCount(); ++k) {
        const std::array<Vec2, 4>& b = seg.curve.spanBezier(k);
        kappa_floor = std::max(
            kappa_floor, std::abs(kappaOf(3.0 * (b[1] - b[0]), 6.0 * (b[2] - 2.0 * b[1] + b[0]))));
      }
  }

  // Curvature: the worst pose of every run over the limit.
  void curvature(const CheckPose& cp) {
    double ak = std::abs(cp.curvature);
    if (have_prev && prev_f.dot(cp.heading) < 0.0) {
      const double turn = std::acos(std::clamp(prev_f.dot(cp.heading), -1.0, 1.0));
      ak = std::max(ak, turn / std::max((cp.position - prev_p).norm(), 1e-9));
    }
    have_prev = true;
    prev_p = cp.position;
    prev_f = cp.heading;
    if (ak > out.max_abs_curvature) {
      out.max_abs_curvature = ak;
      max_kappa_at = cp;
    }
    if (ak > klimit) {
      if (!in_excess) {
        out.curvature_excess.push_back(violation(cp, ak));
      } else if (ak > out.curvature_excess.back().value) {
        out.curvature_excess.back() = violation(cp, ak);
      }
    }
    in_excess = ak > klimit;
  }

  // Clearance below T: the carried bound, else the distance-field bound, else measured. True
  // when the pose is a contact.
  bool clearance(const CheckPose& cp, double T) {
    double known = carried;
    bool contact = false;
    if (!(carried > T)) {
      double lb = -kInfD;
      if (have_map) {
        ++out.poses_bounded;
        lb = fc.lowerBound(cp.position, cp.heading, T);
      }
      if (lb > T) {
        known = carried = lb;
      } else {
        double e = -kInfD;
        if (have_map) {
          ++out.poses_measured;
          e = fc.exactClearance(cp.position, cp.heading, T + kMeasureBeyond);
        }
        known = carried = e;
        // Exact when below the cap T + kMeasureBeyond, which is above both limits used here.
        if (e < best && (e < limit || e <= req)) {
          best = e;
          best_found = true;
          best_at = cp;
        }
        contact = e <= req;
      }
    }
    if (known < min_known) {
      min_known = known;
      min_known_at = cp;
    }
    if (contact) {
      if (!in_contact) {
        out.contacts.push_back(violation(cp, known));
      } else if (known < out.contacts.back().value) {
        out.contacts.back() = violation(cp, known);
      }
    }
    in_contact = contact;
    return contact;
  }

  // The motion from the previous pose to pose i of `sv`: a step of this span, of the previous
  // span (its last step ends at this span's t = 0), or the jump from the end of the previous
  // segment.
  void move(const SpanView& sv, int i, double step) {
    if (first) return;
    if (i > 0) {
      carried -= step;
    } else if (sv.index > 0) {
      carried -= last_step;
    } else {
      const Vec2 v = sv.d1(0.0);
      carried -= (sv.b0 - seg_end_p).norm() +
                 r_far() * (sv.headingAt(v, v.norm(), 0.0) - seg_end_f).norm();
    }
  }
  double r_far() const { return fc.r_far_; }

  // Every pose of one span; false to stop (the first contact, when asked to).
  bool span(const SpanView& sv) {
    // Every footprint point moves at most (arc length) * (1 + r_far * |curvature|) from one
    // pose to the next (position plus rotation at radius <= r_far), and the clearance is
    // 1-Lipschitz in that motion: a bound that exceeds what is needed by D proves the next
    // D / step poses without a look-up.
    const double kub =
        std::max(sv.curve->spanCurvatureBound(sv.index) * (1.0 + 1e-9), std::abs(sv.left_kappa));
    // (An infinite bound: the speed may vanish, the heading may turn at once.)
    const double step = std::isfinite(kub) ? sv.vmax / sv.n * (1.0 + r_far() * kub) : kInfD;
    // No pose of the span can exceed the limit or raise the maximum: no curvature needed.
    const bool kappa_free = kub <= klimit && kub < std::max(kappa_floor, out.max_abs_curvature);
    if (sv.segment != run_segment) in_contact = in_excess = have_prev = false;
    run_segment = sv.segment;
    const int count = sv.poseCount();
    for (int i = 0; i < count; ++i) {
      move(sv, i, step);
      // Below T a pose matters: it may be a contact (<= req) or improve the exact minimum.
      const double T = std::max({std::min(best, limit), req, 0.0});
      if (kappa_free && carried > T) {
        // Skip every further pose the bound still covers: carried - j * step > T.
        const double room = (carried - T) / step;  // +inf for a span of no length
        const int j =
            static_cast<int>(std::min(double(count - 1 - i), std::max(std::ceil(room) - 1.0, 0.0)));
        i += j;
        carried -= j * step;
        out.poses_checked += static_cast<std::size_t>(j) + 1;
        if (carried < min_known) {
          min_known = carried;
          min_known_at = sv.pose(i);
        }
        in_contact = in_excess = have_prev = false;
        continue;
      }
      const CheckPose cp = sv.pose(i);
      ++out.poses_checked;
      first = false;
      curvature(cp);
      if (clearance(cp, T) && opt.stop_at_first_contact) return false;
    }
    last_step = step;
    if (sv.last) {
      const Vec2 v = sv.d1(1.0);
      seg_end_p = sv.point(1.0);
      seg_end_f = sv.headingAt(v, v.norm(), 1.0);
    }
    return true;
  }

  // The figures of the walk into `out`, with the arc length of the reported poses.
  void report(const Trajectory& traj) {
    if (out.max_abs_curvature > 0.0)
      out.max_curvature_at = violation(max_kappa_at, out.max_abs_curvature);
    if (best_found) {
      out.min_clearance_m = best;
      out.min_clearance_at = violation(best_at, best);
    } else {
      // Everything is farther than `limit`: report the smallest proven bound (>= limit).
      out.min_clearance_exact = false;
      out.min_clearance_m = min_known;
      out.min_clearance_at = violation(min_known_at, min_known);
    }
    auto fill = [&](CheckViolation& v) {
      const std::size_t seg = static_cast<std::size_t>(v.segment);
      double s = traj.segments()[seg].curve.arcLengthAt(v.u);
      for (std::size_t i = 0; i < seg; ++i) s += traj.segments()[i].curve.length();
      v.s = s;
    };
    fill(out.min_clearance_at);
    fill(out.max_curvature_at);
    for (CheckViolation& v : out.contacts) fill(v);
    for (CheckViolation& v : out.curvature_excess) fill(v);
  }
};

TrajectoryCheck FootprintChecker::check(const Trajectory& traj,
                                        const TrajectoryCheckOptions& opt) const {
  TrajectoryCheck out;
  CheckWalk walk(*this, opt, out);
  walk.kappaFloor(traj);
  forEachSpan(traj, opt.spacing, [&walk](const SpanView& sv) { return walk.span(sv); });
  if (out.poses_checked == 0) return out;
  walk.report(traj);
  return out;
}

}  // namespace sitenav
