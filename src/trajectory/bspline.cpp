#include "sitenav/trajectory/bspline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sitenav {
namespace {

// 5-point Gauss-Legendre nodes and weights on [-1, 1]: exact for polynomials of degree 9, so the
// speed |C'(u)| (a square root of a quartic) integrates to ~1e-12 on short intervals.
constexpr std::array<double, 5> kGaussX = {0.0, -0.5384693101056831, 0.5384693101056831,
                                           -0.9061798459386640, 0.9061798459386640};
constexpr std::array<double, 5> kGaussW = {0.5688888888888889, 0.4786286704993665,
                                           0.4786286704993665, 0.2369268850561891,
                                           0.2369268850561891};
constexpr int kTableStepsPerSpan = 4;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double distanceToBox(const Vec2& q, const Eigen::Vector4d& b) {
  const double dx = std::max({b[0] - q.x(), 0.0, q.x() - b[2]});
  const double dy = std::max({b[1] - q.y(), 0.0, q.y() - b[3]});
  return std::hypot(dx, dy);
}

// Closest point of segment a-b to q as the fraction t in [0, 1].
double projectOnSegment(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0.0) return 0.0;
  return std::clamp((q - a).dot(ab) / l2, 0.0, 1.0);
}

// Recursive de Casteljau subdivision of a cubic Bézier piece on [ua, ub] until its control
// polygon lies within `tol` of its chord; appends the end vertex of every linear piece.
void flatten(const std::array<Vec2, 4>& b, double ua, double ub, double tol, int depth,
             std::vector<double>& us, std::vector<Vec2>& ps) {
  const Vec2 chord = b[3] - b[0];
  const double len = chord.norm();
  double dev;
  if (len > 1e-12) {
    dev = std::max(std::abs(cross(chord, b[1] - b[0])), std::abs(cross(chord, b[2] - b[0]))) / len;
  } else {
    dev = std::max((b[1] - b[0]).norm(), (b[2] - b[0]).norm());
  }
  if (dev <= tol || depth >= 24) {
    us.push_back(ub);
    ps.push_back(b[3]);
    return;
  }
  // de Casteljau at t = 1/2.
  const Vec2 p01 = 0.5 * (b[0] + b[1]), p12 = 0.5 * (b[1] + b[2]), p23 = 0.5 * (b[2] + b[3]);
  const Vec2 p012 = 0.5 * (p01 + p12), p123 = 0.5 * (p12 + p23);
  const Vec2 mid = 0.5 * (p012 + p123);
  const double um = 0.5 * (ua + ub);
  flatten({b[0], p01, p012, mid}, ua, um, tol, depth + 1, us, ps);
  flatten({mid, p123, p23, b[3]}, um, ub, tol, depth + 1, us, ps);
}

}  // namespace

CubicBSpline::CubicBSpline(std::vector<double> knots, std::vector<Vec2> control_points)
    : knots_(std::move(knots)), ctrl_(std::move(control_points)) {
  if (ctrl_.size() < 4) throw std::invalid_argument("CubicBSpline: needs >= 4 control points");
  if (knots_.size() != ctrl_.size() + 4)
    throw std::invalid_argument("CubicBSpline: knots must number control points + 4");
  for (double k : knots_)
    if (!std::isfinite(k)) throw std::invalid_argument("CubicBSpline: non-finite knot");
  for (const Vec2& p : ctrl_)
    if (!p.allFinite()) throw std::invalid_argument("CubicBSpline: non-finite control point");
  for (std::size_t i = 1; i < knots_.size(); ++i)
    if (knots_[i] < knots_[i - 1]) throw std::invalid_argument("CubicBSpline: knots decrease");
  const std::size_t m = knots_.size();
  for (int i = 1; i < 4; ++i)
    if (knots_[i] != knots_[0] || knots_[m - 1 - i] != knots_[m - 1])
      throw std::invalid_argument("CubicBSpline: knot vector not clamped (end multiplicity 4)");
  if (!(knots_[m - 1] > knots_[0])) throw std::invalid_argument("CubicBSpline: empty range");
  for (std::size_t k = 3; k < ctrl_.size(); ++k)
    if (knots_[k + 1] > knots_[k]) spans_.push_back(k);
  buildTables();
}

CubicBSpline CubicBSpline::tailFrom(double u) const {
  if (!(u > uMin() && u < uMax())) return *this;
  std::vector<double> U = knots_;
  std::vector<Vec2> P = ctrl_;
  constexpr int p = 3;
  for (;;) {
    const int mult = static_cast<int>(std::count(U.begin(), U.end(), u));
    if (mult >= p) break;
    // Boehm: one insertion of u in the span k with U[k] <= u < U[k+1].
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(U.begin(), U.end(), u) - U.begin()) - 1;
    std::vector<Vec2> Q(P.size() + 1);
    for (std::size_t i = 0; i < Q.size(); ++i) {
      if (i + p <= k) {
        Q[i] = P[i];
      } else if (i > k) {
        Q[i] = P[i - 1];
      } else {
        const double a = (u - U[i]) / (U[i + p] - U[i]);
        Q[i] = a * P[i] + (1.0 - a) * P[i - 1];
      }
    }
    U.insert(U.begin() + static_cast<std::ptrdiff_t>(k) + 1, u);
    P = std::move(Q);
  }
  // The knots after u, clamped by a fourth u; as many last control points as that needs.
  std::vector<double> tail_knots(4, u);
  for (double x : U)
    if (x > u) tail_knots.push_back(x);
  const std::size_t n = tail_knots.size() - 4;
  std::vector<Vec2> tail_ctrl(P.end() - static_cast<std::ptrdiff_t>(n), P.end());
  return CubicBSpline(std::move(tail_knots), std::move(tail_ctrl));
}

double CubicBSpline::uMin() const { return knots_.empty() ? 0.0 : knots_[3]; }
double CubicBSpline::uMax() const { return knots_.empty() ? 0.0 : knots_[ctrl_.size()]; }

std::size_t CubicBSpline::findSpan(double u) const {
  // Last span whose begin <= u (u past the end belongs to the last span).
  auto it = std::upper_bound(spans_.begin(), spans_.end(), u,
                             [this](double v, std::size_t k) { return v < knots_[k]; });
  if (it == spans_.begin()) return spans_.front();
  return *(it - 1);
}

void CubicBSpline::evalSpan(std::size_t k, double u, Vec2* p, Vec2* d1, Vec2* d2) const {
  const double* U = knots_.data();
  // de Boor on the 4 local control points of span k (NURBS Book A3.1 in triangular form).
  std::array<Vec2, 4> c;
  for (int j = 0; j < 4; ++j) c[j] = ctrl_[k - 3 + j];
  if (d1 || d2) {
    // Control points of C' (degree 2) and C'' (degree 1) on the same span.
    std::array<Vec2, 3> e;
    for (int j = 0; j < 3; ++j) {
      const double den = U[k + 1 + j] - U[k - 2 + j];
      e[j] = den > 0.0 ? Vec2(3.0 * (c[j + 1] - c[j]) / den) : Vec2(Vec2::Zero());
    }
    if (d2) {
      std::array<Vec2, 2> f;
      for (int j = 0; j < 2; ++j) {
        const double den = U[k + 1 + j] - U[k - 1 + j];
        f[j] = den > 0.0 ? Vec2(2.0 * (e[j + 1] - e[j]) / den) : Vec2(Vec2::Zero());
      }
      const double a = (u - U[k]) / (U[k + 1] - U[k]);
      *d2 = (1.0 - a) * f[0] + a * f[1];
    }
    if (d1) {
      // Degree 2 with knots U'[t] = U[t + 1], span k - 1 there.
      for (int r = 1; r <= 2; ++r) {
        for (int j = 2; j >= r; --j) {
          const std::size_t i = k - 3 + j;  // index in U'
          const double lo = U[i + 1], hi = U[i + 1 + 3 - r];
          const double a = hi > lo ? (u - lo) / (hi - lo) : 0.0;
          e[j] = (1.0 - a) * e[j - 1] + a * e[j];
        }
      }
      *d1 = e[2];
    }
  }
  if (p) {
    for (int r = 1; r <= 3; ++r) {
      for (int j = 3; j >= r; --j) {
        const std::size_t i = k - 3 + j;
        const double lo = U[i], hi = U[i + 4 - r];
        const double a = hi > lo ? (u - lo) / (hi - lo) : 0.0;
        c[j] = (1.0 - a) * c[j - 1] + a * c[j];
      }
    }
    *p = c[3];
  }
}

void CubicBSpline::evaluate(double u, Vec2& p, Vec2& d1, Vec2& d2) const {
  u = std::clamp(u, uMin(), uMax());
  evalSpan(findSpan(u), u, &p, &d1, &d2);
}

Vec2 CubicBSpline::point(double u) const {
  if (empty()) return Vec2::Zero();
  u = std::clamp(u, uMin(), uMax());
  Vec2 p;
  evalSpan(findSpan(u), u, &p, nullptr, nullptr);
  return p;
}

Vec2 CubicBSpline::derivative(double u, int order) const {
  if (empty()) return Vec2::Zero();
  u = std::clamp(u, uMin(), uMax());
  Vec2 d;
  if (order == 1) {
    evalSpan(findSpan(u), u, nullptr, &d, nullptr);
  } else if (order == 2) {
    evalSpan(findSpan(u), u, nullptr, nullptr, &d);
  } else if (order >= 3) {
    return Vec2::Zero();  // piecewise-cubic: C''' is piecewise constant; not needed
  } else {
    return point(u);
  }
  return d;
}

double CubicBSpline::curvature(double u) const {
  if (empty()) return 0.0;
  u = std::clamp(u, uMin(), uMax());
  Vec2 d1, d2;
  evalSpan(findSpan(u), u, nullptr, &d1, &d2);
  const double sp = d1.norm();
  if (sp < 1e-300) return 0.0;
  return cross(d1, d2) / (sp * sp * sp);
}

Vec2 CubicBSpline::tangent(double u) const {
  const Vec2 d = derivative(u, 1);
  const double n = d.norm();
  return n > 0.0 ? Vec2(d / n) : Vec2(1.0, 0.0);
}

double CubicBSpline::spanArcLength(std::size_t k, double a, double b) const {
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double s = 0.0;
  for (int i = 0; i < 5; ++i) {
    Vec2 d;
    evalSpan(k, m + h * kGaussX[i], nullptr, &d, nullptr);
    s += kGaussW[i] * d.norm();
  }
  return s * h;
}

void CubicBSpline::buildTables() {
  u_table_.clear();
  s_table_.clear();
  piece_u_.clear();
  piece_p_.clear();
  span_piece_.clear();
  span_box_.clear();
  span_bezier_.clear();
  span_bezier_.reserve(spans_.size());
  u_table_.reserve(spans_.size() * kTableStepsPerSpan + 1);
  s_table_.reserve(spans_.size() * kTableStepsPerSpan + 1);
  u_table_.push_back(uMin());
  s_table_.push_back(0.0);
  piece_u_.push_back(uMin());
  piece_p_.push_back(point(uMin()));
  for (std::size_t k : spans_) {
    const double a = knots_[k], b = knots_[k + 1];
    // Bézier form of the span from its end points and end derivatives (exact for a cubic).
    Vec2 pa, da, pb, db;
    evalSpan(k, a, &pa, &da, nullptr);
    evalSpan(k, b, &pb, &db, nullptr);
    const std::array<Vec2, 4> bz = {pa, pa + da * (b - a) / 3.0, pb - db * (b - a) / 3.0, pb};
    // Arc length per table step: Gauss-Legendre on the speed |dC/dt| in the Bézier parameter
    // t in [0, 1] (the same integral as over u; Horner instead of de Boor per node).
    const Vec2 c1 = 3.0 * (bz[1] - bz[0]), c2 = 3.0 * (bz[2] - 2.0 * bz[1] + bz[0]);
    const Vec2 c3 = bz[3] - 3.0 * bz[2] + 3.0 * bz[1] - bz[0];
    for (int i = 1; i <= kTableStepsPerSpan; ++i) {
      const double t0 = double(i - 1) / kTableStepsPerSpan, h = 0.5 / kTableStepsPerSpan;
      double len = 0.0;
      for (int g = 0; g < 5; ++g) {
        const double t = t0 + h * (1.0 + kGaussX[g]);
        len += kGaussW[g] * Vec2(c1 + t * (2.0 * c2 + 3.0 * t * c3)).norm();
      }
      s_table_.push_back(s_table_.back() + len * h);
      u_table_.push_back(i == kTableStepsPerSpan ? b : a + (b - a) * i / kTableStepsPerSpan);
    }
    Eigen::Vector4d box(bz[0].x(), bz[0].y(), bz[0].x(), bz[0].y());
    for (const Vec2& v : bz) {
      box[0] = std::min(box[0], v.x());
      box[1] = std::min(box[1], v.y());
      box[2] = std::max(box[2], v.x());
      box[3] = std::max(box[3], v.y());
    }
    span_box_.push_back(box);
    span_bezier_.push_back(bz);
    span_piece_.push_back(piece_u_.size() - 1);
    flatten(bz, a, b, kFlatness, 0, piece_u_, piece_p_);
  }
  span_piece_.push_back(piece_u_.size() - 1);
}

double CubicBSpline::length() const { return s_table_.empty() ? 0.0 : s_table_.back(); }

double CubicBSpline::arcLengthAt(double u) const {
  if (empty()) return 0.0;
  if (u <= uMin()) return 0.0;
  if (u >= uMax()) return length();
  auto it = std::upper_bound(u_table_.begin(), u_table_.end(), u);
  const std::size_t i = static_cast<std::size_t>(it - u_table_.begin()) - 1;
  return s_table_[i] + spanArcLength(findSpan(u), u_table_[i], u);
}

double CubicBSpline::paramAtArcLength(double s) const {
  if (empty()) return 0.0;
  if (s <= 0.0) return uMin();
  if (s >= length()) return uMax();
  auto it = std::upper_bound(s_table_.begin(), s_table_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - s_table_.begin()) - 1;
  const double lo = u_table_[i], hi = u_table_[i + 1];
  const double ds = s_table_[i + 1] - s_table_[i];
  double u = ds > 0.0 ? lo + (hi - lo) * (s - s_table_[i]) / ds : lo;
  // Newton on s(u) - s = 0 within the table interval (s' = |C'|).
  const std::size_t k = findSpan(0.5 * (lo + hi));
  for (int it2 = 0; it2 < 3; ++it2) {
    Vec2 d;
    evalSpan(k, u, nullptr, &d, nullptr);
    const double sp = d.norm();
    if (sp <= 0.0) break;
    const double f = s_table_[i] + spanArcLength(k, lo, u) - s;
    const double nu = std::clamp(u - f / sp, lo, hi);
    if (std::abs(nu - u) < 1e-15 * (1.0 + std::abs(u))) break;
    u = nu;
  }
  return u;
}

void CubicBSpline::refine(const Vec2& q, double lo, double hi, ClosestPoint& cp) const {
  // Newton on f(u) = |C(u) - q|^2 / 2: f' = (C - q).C', f'' = C'.C' + (C - q).C''.
  double u = std::clamp(cp.u, lo, hi);
  Vec2 p, d1, d2;
  evaluate(u, p, d1, d2);
  double best = (p - q).norm();
  cp = {u, p, best};
  for (int it = 0; it < 12; ++it) {
    const Vec2 r = p - q;
    const double f1 = r.dot(d1);
    double f2 = d1.squaredNorm() + r.dot(d2);
    if (f2 <= 1e-12 * d1.squaredNorm()) f2 = d1.squaredNorm();
    if (f2 <= 0.0) break;
    const double nu = std::clamp(u - f1 / f2, lo, hi);
    if (nu == u) break;
    u = nu;
    evaluate(u, p, d1, d2);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      cp = {u, p, d};
    }
    if (std::abs(f1 / f2) < 1e-13 * (1.0 + std::abs(hi - lo))) break;
  }
}

void CubicBSpline::scanPieces(const Vec2& q, std::size_t first, std::size_t last, double ulo,
                              double uhi, ClosestPoint& best) const {
  // Linear pieces first..last-1 (vertex indices); candidates within 2 * flatness of the best
  // chord distance are refined: the true minimum is always among them (chords lie within the
  // flatness of the curve).
  struct Cand {
    std::size_t piece;
    double u;
    double d;
  };
  std::array<Cand, 16> cands;
  std::size_t nc = 0;
  double dmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = first; i < last; ++i) {
    const Vec2& a = piece_p_[i];
    const Vec2& b = piece_p_[i + 1];
    const double t = projectOnSegment(q, a, b);
    const double d = (a + t * (b - a) - q).norm();
    if (d > dmin + 2.0 * kFlatness) continue;
    if (d < dmin) dmin = d;
    const double u = piece_u_[i] + t * (piece_u_[i + 1] - piece_u_[i]);
    if (nc == cands.size()) {
      // Drop the worst stale candidate.
      std::size_t w = 0;
      for (std::size_t c = 1; c < nc; ++c)
        if (cands[c].d > cands[w].d) w = c;
      if (cands[w].d <= d) continue;
      cands[w] = {i, u, d};
    } else {
      cands[nc++] = {i, u, d};
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    if (cands[c].d > dmin + 2.0 * kFlatness) continue;
    const std::size_t i = cands[c].piece;
    const double lo = std::max(ulo, piece_u_[i > 0 ? i - 1 : 0]);
    const double hi = std::min(uhi, piece_u_[std::min(i + 2, piece_u_.size() - 1)]);
    ClosestPoint cp;
    cp.u = std::clamp(cands[c].u, lo, hi);
    refine(q, lo, hi, cp);
    if (cp.distance < best.distance) best = cp;
  }
}

ClosestPoint CubicBSpline::closestPoint(const Vec2& q) const {
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (empty()) return best;
  // Visit the span nearest by its control-polygon box first, then every span whose box could
  // hold a closer point (the curve lies in the convex hull of its Bézier points).
  const std::size_t ns = spans_.size();
  std::size_t first = 0;
  double lb_first = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < ns; ++j) {
    const double lb = distanceToBox(q, span_box_[j]);
    if (lb < lb_first) {
      lb_first = lb;
      first = j;
    }
  }
  scanPieces(q, span_piece_[first], span_piece_[first + 1], uMin(), uMax(), best);
  for (std::size_t j = 0; j < ns; ++j) {
    if (j == first) continue;
    if (distanceToBox(q, span_box_[j]) > best.distance + 2.0 * kFlatness) continue;
    scanPieces(q, span_piece_[j], span_piece_[j + 1], uMin(), uMax(), best);
  }
  return best;
}

ClosestPoint CubicBSpline::closestPointNear(const Vec2& q, double u_prev, double window) const {
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (empty()) return best;
  u_prev = std::clamp(u_prev, uMin(), uMax());
  // The window bounds only need table accuracy: linear interpolation in the arc-length table.
  auto approxS = [this](double u) {
    auto it = std::upper_bound(u_table_.begin(), u_table_.end(), u);
    if (it == u_table_.begin()) return 0.0;
    if (it == u_table_.end()) return length();
    const std::size_t i = static_cast<std::size_t>(it - u_table_.begin()) - 1;
    const double du = u_table_[i + 1] - u_table_[i];
    return s_table_[i] + (s_table_[i + 1] - s_table_[i]) * (du > 0 ? (u - u_table_[i]) / du : 0.0);
  };
  auto approxU = [this](double s) {
    if (s <= 0.0) return uMin();
    if (s >= length()) return uMax();
    auto it = std::upper_bound(s_table_.begin(), s_table_.end(), s);
    const std::size_t i = static_cast<std::size_t>(it - s_table_.begin()) - 1;
    const double ds = s_table_[i + 1] - s_table_[i];
    return u_table_[i] + (u_table_[i + 1] - u_table_[i]) * (ds > 0 ? (s - s_table_[i]) / ds : 0.0);
  };
  const double s0 = approxS(u_prev);
  const double w = std::max(window, 0.0);
  const double ulo = approxU(s0 - w), uhi = approxU(s0 + w);
  // Pieces overlapping [ulo, uhi].
  auto lo_it = std::upper_bound(piece_u_.begin(), piece_u_.end(), ulo);
  std::size_t first =
      lo_it == piece_u_.begin() ? 0 : static_cast<std::size_t>(lo_it - piece_u_.begin()) - 1;
  auto hi_it = std::lower_bound(piece_u_.begin(), piece_u_.end(), uhi);
  std::size_t last =
      std::min(static_cast<std::size_t>(hi_it - piece_u_.begin()), piece_u_.size() - 1);
  if (last <= first) last = std::min(first + 1, piece_u_.size() - 1);
  scanPieces(q, first, last, ulo, uhi, best);
  return best;
}

namespace {

// Distance of the origin from the triangle a, b, c (0 inside).
double originToTriangle(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double s1 = cross(b - a, -a), s2 = cross(c - b, -b), s3 = cross(a - c, -c);
  if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) return 0.0;
  auto seg = [](const Vec2& p, const Vec2& q) {
    const Vec2 pq = q - p;
    const double l2 = pq.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp(-p.dot(pq) / l2, 0.0, 1.0) : 0.0;
    return (p + t * pq).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

}  // namespace

double CubicBSpline::spanCurvatureBound(std::size_t i) const {
  const std::array<Vec2, 4>& b = span_bezier_[i];
  // Power basis in t in [0, 1]: C' = c1 + 2 c2 t + 3 c3 t^2, C'' = 2 c2 + 6 c3 t, and
  // C' x C'' = 2 (c1 x c2) + 6 (c1 x c3) t + 6 (c2 x c3) t^2 (the cubic terms cancel).
  const Vec2 c1 = 3.0 * (b[1] - b[0]);
  const Vec2 c2 = 3.0 * (b[2] - 2.0 * b[1] + b[0]);
  const Vec2 c3 = b[3] - 3.0 * b[2] + 3.0 * b[1] - b[0];
  const double x12 = cross(c1, c2), x13 = cross(c1, c3), x23 = cross(c2, c3);
  auto q = [&](double t) { return 2.0 * x12 + t * (6.0 * x13 + 6.0 * x23 * t); };
  auto d1 = [&](double t) { return Vec2(c1 + t * (2.0 * c2 + 3.0 * t * c3)); };
  auto d2 = [&](double t) { return Vec2(2.0 * c2 + 6.0 * t * c3); };
  double bound = 0.0;
  for (int h = 0; h < 2; ++h) {
    const double t0 = 0.5 * h, t1 = t0 + 0.5;
    double qmax = std::max(std::abs(q(t0)), std::abs(q(t1)));
    if (x23 != 0.0) {
      const double tv = -x13 / (2.0 * x23);
      if (tv > t0 && tv < t1) qmax = std::max(qmax, std::abs(q(tv)));
    }
    // C' on [t0, t1] is the quadratic Bézier d1(t0), d1(t0) + (t1 - t0) / 2 d2(t0), d1(t1).
    const Vec2 p0 = d1(t0);
    const double vmin = originToTriangle(p0, p0 + 0.5 * (t1 - t0) * d2(t0), d1(t1));
    if (!(vmin > 0.0)) return std::numeric_limits<double>::infinity();
    bound = std::max(bound, qmax / (vmin * vmin * vmin));
  }
  return bound;
}

double CubicBSpline::maxAbsCurvature(int samples_per_span) const {
  double m = 0.0;
  const int n = std::max(samples_per_span, 1);
  for (std::size_t k : spans_) {
    const double a = knots_[k], b = knots_[k + 1];
    for (int i = 0; i <= n; ++i) {
      Vec2 d1, d2;
      evalSpan(k, a + (b - a) * i / n, nullptr, &d1, &d2);
      const double sp = d1.norm();
      if (sp > 1e-300) m = std::max(m, std::abs(cross(d1, d2)) / (sp * sp * sp));
    }
  }
  return m;
}

}  // namespace sitenav
