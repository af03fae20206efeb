#include "sitenav/trajectory/footprint_checker.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {
namespace {

constexpr double kInf = 1e20;

// 1-D squared Euclidean distance transform of sampled function f (Felzenszwalb & Huttenlocher,
// lower envelope of parabolas), O(n).
void edt1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s <= z[k]) {  // z[0] = -inf ends the loop at k = 0
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < double(q)) ++k;
    const double dq = double(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

struct Rect {
  Vec2 c, f, l;
  double hl, hw;
};

Rect rectOf(const VehicleParams& v, const Pose2& p) {
  const Vec2 f = p.heading();
  return {p.position() + 0.5 * (v.length_front - v.length_rear) * f, f, Vec2(-f.y(), f.x()),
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
      best = std::min(best, std::hypot(dx, dy));
      const Vec2 w = cs + Vec2(sx * h, sy * h) - r.c;  // square corner vs rectangle
      const double lx = std::max(std::abs(w.dot(r.f)) - r.hl, 0.0);
      const double ly = std::max(std::abs(w.dot(r.l)) - r.hw, 0.0);
      best = std::min(best, std::hypot(lx, ly));
    }
  }
  return best;
}

}  // namespace

FootprintChecker::FootprintChecker(const GridMap& original, const VehicleParams& vehicle)
    : map_(original), vehicle_(vehicle) {
  const int w = map_.width(), h = map_.height();
  pw_ = w + 2;
  ph_ = h + 2;
  const std::size_t n = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(ph_);
  std::vector<double> f(n);
  for (int j = -1; j <= h; ++j)
    for (int i = -1; i <= w; ++i)
      f[static_cast<std::size_t>(j + 1) * pw_ + (i + 1)] = map_.occupied(i, j) ? 0.0 : kInf;
  // Separable EDT: columns, then rows.
  const int m = std::max(pw_, ph_);
  std::vector<double> line(m), out(m), z(m + 1);
  std::vector<int> v(m);
  for (int i = 0; i < pw_; ++i) {
    for (int j = 0; j < ph_; ++j) line[j] = f[static_cast<std::size_t>(j) * pw_ + i];
    edt1d(line.data(), ph_, out.data(), v.data(), z.data());
    for (int j = 0; j < ph_; ++j) f[static_cast<std::size_t>(j) * pw_ + i] = out[j];
  }
  dist_.resize(n);
  for (int j = 0; j < ph_; ++j) {
    double* row = &f[static_cast<std::size_t>(j) * pw_];
    edt1d(row, pw_, out.data(), v.data(), z.data());
    for (int i = 0; i < pw_; ++i) dist_[static_cast<std::size_t>(j) * pw_ + i] = static_cast<float>(std::sqrt(out[i]));
  }
  // Cover the footprint by discs along its length, each about as long as the machine is wide.
  const double len = vehicle_.length();
  const int nd = std::max(1, static_cast<int>(std::ceil(len / std::max(vehicle_.width, 1e-3))));
  const double piece = len / nd;
  disc_radius_ = std::hypot(0.5 * piece, 0.5 * vehicle_.width);
  for (int k = 0; k < nd; ++k) disc_offsets_.emplace_back(-vehicle_.length_rear + (k + 0.5) * piece, 0.0);
}

double FootprintChecker::cellDistance(const Vec2& p) const {
  const Cell c = map_.worldToCell(p);
  const int i = std::clamp(c.i + 1, 0, pw_ - 1), j = std::clamp(c.j + 1, 0, ph_ - 1);
  const double res = map_.resolution();
  // |p - centre| <= res/sqrt2 and an obstacle square reaches res/sqrt2 from its centre.
  return dist_[static_cast<std::size_t>(j) * pw_ + i] * res - std::sqrt(2.0) * res;
}

double FootprintChecker::clearanceLowerBound(const Pose2& pose) const {
  if (dist_.empty()) return -std::numeric_limits<double>::infinity();
  const Vec2 f = pose.heading(), l(-f.y(), f.x());
  double lb = std::numeric_limits<double>::infinity();
  for (const Vec2& o : disc_offsets_)
    lb = std::min(lb, cellDistance(pose.position() + o.x() * f + o.y() * l) - disc_radius_);
  return lb;
}

double FootprintChecker::exactClearance(const Pose2& pose, double cap) const {
  const double res = map_.resolution(), h = 0.5 * res;
  const Rect r = rectOf(vehicle_, pose);
  const auto corners = vehicle_.footprint(pose);
  Vec2 lo = corners[0], hi = corners[0];
  for (const Vec2& c : corners) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  // Beyond the one-cell frame everything is occupied too: a corner out there is a contact.
  const Vec2 mlo = map_.origin() - Vec2(res, res);
  const Vec2 mhi = map_.origin() + Vec2((map_.width() + 1) * res, (map_.height() + 1) * res);
  const double out = std::max({mlo.x() - lo.x(), mlo.y() - lo.y(), hi.x() - mhi.x(), hi.y() - mhi.y()});
  if (out >= 0.0) return -std::max(out, res);
  const Cell c0 = map_.worldToCell(lo - Vec2(cap, cap));
  const Cell c1 = map_.worldToCell(hi + Vec2(cap, cap));
  const int i0 = std::max(c0.i, -1), j0 = std::max(c0.j, -1);
  const int i1 = std::min(c1.i, map_.width()), j1 = std::min(c1.j, map_.height());
  const double reach = std::hypot(r.hl, r.hw) + h * std::sqrt(2.0);
  double best = cap;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (dist_[static_cast<std::size_t>(j + 1) * pw_ + (i + 1)] != 0.0f) continue;  // free
      const Vec2 cs = map_.cellCenter(i, j);
      if ((cs - r.c).norm() - reach >= best) continue;
      best = std::min(best, rectSquareDistance(r, cs, h, best));
    }
  }
  return best;
}

double FootprintChecker::clearance(const Pose2& pose, double cap) const {
  if (dist_.empty()) return -std::numeric_limits<double>::infinity();
  const double lb = clearanceLowerBound(pose);
  if (lb >= cap) return lb;
  return exactClearance(pose, cap);
}

TrajectoryCheck FootprintChecker::check(const Trajectory& traj,
                                        const TrajectoryCheckOptions& opt) const {
  TrajectoryCheck out;
  out.curvature_limit = opt.max_curvature > 0.0 ? opt.max_curvature : vehicle_.maxCurvature();
  out.required_clearance_m = opt.required_clearance_m;
  const double spacing = opt.spacing > 0.0 ? opt.spacing : 0.1;
  struct P {
    CheckViolation v;
    double lb;
    double kappa;
  };
  std::vector<P> ps;
  ps.reserve(static_cast<std::size_t>(traj.length() / spacing * 1.5) + 16);
  double s0 = 0.0;
  for (std::size_t si = 0; si < traj.segments().size(); ++si) {
    const TrajectorySegment& seg = traj.segments()[si];
    const CubicBSpline& cv = seg.curve;
    if (cv.empty()) continue;
    double s = s0;
    Vec2 prev = cv.point(cv.uMin());
    for (std::size_t k = 0; k < cv.spanCount(); ++k) {
      const double a = cv.spanBegin(k), b = cv.spanEnd(k);
      const double chord = cv.arcLengthAt(b) - cv.arcLengthAt(a);
      // Uniform in u; the eq. 7 parameterisation keeps the speed within a small factor of its
      // mean over a span, the 1.5 covers that.
      const int n = std::max(1, static_cast<int>(std::ceil(1.5 * chord / spacing)));
      for (int i = (k == 0 ? 0 : 1); i <= n; ++i) {
        const double u = a + (b - a) * i / n;
        Vec2 p, d1, d2;
        cv.evaluate(u, p, d1, d2);
        s += (p - prev).norm();
        prev = p;
        const double sp = d1.norm();
        const double kappa = sp > 0.0 ? (d1.x() * d2.y() - d1.y() * d2.x()) / (sp * sp * sp) : 0.0;
        const double ty = std::atan2(d1.y(), d1.x());
        const Pose2 pose{p.x(), p.y(), normalizeAngle(seg.direction == Gear::Forward ? ty : ty + kPi)};
        ps.push_back({{static_cast<int>(si), s, u, pose, 0.0}, clearanceLowerBound(pose), kappa});
      }
    }
    s0 += cv.length();
  }
  out.poses_checked = ps.size();
  if (ps.empty()) return out;

  // Curvature: the worst pose of every run over the limit.
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double ak = std::abs(ps[i].kappa);
    if (ak > out.max_abs_curvature) {
      out.max_abs_curvature = ak;
      out.max_curvature_at = ps[i].v;
      out.max_curvature_at.value = ak;
    }
    if (ak > out.curvature_limit) {
      const bool cont = i > 0 && std::abs(ps[i - 1].kappa) > out.curvature_limit &&
                        ps[i - 1].v.segment == ps[i].v.segment;
      if (!cont) out.curvature_excess.push_back(ps[i].v);
      if (!cont || ak > out.curvature_excess.back().value) {
        out.curvature_excess.back() = ps[i].v;
        out.curvature_excess.back().value = ak;
      }
    }
  }

  // Clearance: exact where the bound does not prove the requirement, then branch and bound
  // over the cheap lower bounds for the overall minimum.
  const double req = opt.required_clearance_m;
  std::vector<double> exact(ps.size(), std::numeric_limits<double>::quiet_NaN());
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = 0;
  bool in_run = false;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    bool contact = false;
    if (ps[i].lb <= req) {
      exact[i] = exactClearance(ps[i].v.pose, req + 1.0);
      contact = exact[i] <= req;
      if (exact[i] < best) {
        best = exact[i];
        best_i = i;
      }
    }
    if (contact) {
      if (!in_run || ps[i - 1].v.segment != ps[i].v.segment) {
        out.contacts.push_back(ps[i].v);
        out.contacts.back().value = exact[i];
      } else if (exact[i] < out.contacts.back().value) {
        out.contacts.back() = ps[i].v;
        out.contacts.back().value = exact[i];
      }
    }
    in_run = contact;
  }
  // Exact values only below `limit`; a pose is skipped when its distance-field bound or the
  // bound carried from the last exact pose (clearance is 1-Lipschitz in the motion of the
  // footprint's farthest point) proves it cannot beat the best so far.
  const double limit = req + std::max(opt.exact_below_m, 0.0);
  const double r_far = std::hypot(std::max(vehicle_.length_front, vehicle_.length_rear), 0.5 * vehicle_.width);
  double carried = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i > 0) {
      const double move = (ps[i].v.pose.position() - ps[i - 1].v.pose.position()).norm() +
                          r_far * std::abs(normalizeAngle(ps[i].v.pose.yaw - ps[i - 1].v.pose.yaw));
      carried -= move;
    }
    const double cap = std::min(best, limit);
    if (!std::isnan(exact[i])) {
      carried = exact[i];
      continue;
    }
    if (ps[i].lb >= cap || carried >= cap) continue;
    // Measured 1 m beyond the cap so that the carried bound skips the next poses.
    const double e = exactClearance(ps[i].v.pose, cap + 1.0);
    exact[i] = e;
    carried = e;
    if (e < best) {
      best = e;
      best_i = i;
    }
  }
  if (!(best < limit)) {
    // Everything is far: report the smallest distance-field bound.
    out.min_clearance_exact = false;
    best_i = 0;
    for (std::size_t i = 1; i < ps.size(); ++i)
      if (ps[i].lb < ps[best_i].lb) best_i = i;
    best = std::max(ps[best_i].lb, limit);
  }
  out.min_clearance_m = best;
  out.min_clearance_at = ps[best_i].v;
  out.min_clearance_at.value = best;
  return out;
}

}  // namespace sitenav
