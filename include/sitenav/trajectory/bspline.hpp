#pragma once
/// \file Cubic B-spline curve (paper section II, trajectory generation; NURBS Book §9.3.4).
#include <array>
#include <cstddef>
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// Result of a closest-point query.
struct ClosestPoint {
  double u = 0.0;  ///< curve parameter of the closest point
  Vec2 point = Vec2::Zero();
  double distance = 0.0;  ///< [m]
};

/// A clamped cubic B-spline in the plane: knots U (size = control points + 4), control points.
/// Value type; evaluation by de Boor; an arc-length table built once at construction.
class CubicBSpline {
 public:
  CubicBSpline() = default;
  /// \throws std::invalid_argument when the knot vector does not fit the control points
  /// (size, order, not clamped, zero range) or a value is not finite.
  CubicBSpline(std::vector<double> knots, std::vector<Vec2> control_points);

  /// The part of the curve from parameter u on (Boehm's knot insertion up to multiplicity 3 at
  /// u, NURBS Book A5.1): the same points for the same parameters, clamped at u.
  /// \pre uMin() < u < uMax() (else the whole curve is returned)
  CubicBSpline tailFrom(double u) const;

  static constexpr int degree() { return 3; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Vec2>& controlPoints() const { return ctrl_; }
  bool empty() const { return ctrl_.empty(); }
  double uMin() const;
  double uMax() const;

  Vec2 point(double u) const;                      ///< C(u)
  Vec2 derivative(double u, int order = 1) const;  ///< C'(u) (order 1) or C''(u) (order 2)
  /// C(u), C'(u) and C''(u) in one de Boor pass (u clamped to the parameter range).
  void evaluate(double u, Vec2& p, Vec2& d1, Vec2& d2) const;
  /// Signed curvature in the curve's own parameter direction (left turn positive) [1/m].
  double curvature(double u) const;
  /// Unit tangent in the parameter direction.
  Vec2 tangent(double u) const;

  double length() const;                    ///< [m] total arc length
  double arcLengthAt(double u) const;       ///< [m] arc length from uMin to u
  double paramAtArcLength(double s) const;  ///< inverse of arcLengthAt, s clamped to [0, length]

  /// Global closest point: de Casteljau subdivision into short linear pieces, then Newton.
  ClosestPoint closestPoint(const Vec2& q) const;
  /// Warm-started closest point, searched only within +-window [m] of arc length around u_prev,
  /// so a self-crossing path cannot make the result jump to another branch.
  ClosestPoint closestPointNear(const Vec2& q, double u_prev, double window) const;

  /// Number of non-empty knot spans (= cubic Bézier pieces).
  std::size_t spanCount() const { return spans_.size(); }
  /// Parameter interval of span i.
  double spanBegin(std::size_t i) const { return knots_[spans_[i]]; }
  double spanEnd(std::size_t i) const { return knots_[spans_[i] + 1]; }
  /// Bézier control points of span i (the same cubic on [spanBegin(i), spanEnd(i)] mapped to
  /// t in [0, 1]); the convex hull of b[1]-b[0], b[2]-b[1], b[3]-b[2] (times 3) bounds C'(t).
  const std::array<Vec2, 4>& spanBezier(std::size_t i) const { return span_bezier_[i]; }
  /// Largest |curvature| sampled `samples_per_span` times uniformly in u over every span [1/m].
  double maxAbsCurvature(int samples_per_span = 32) const;
  /// Upper bound of |curvature| over the whole of span i [1/m] (infinity when the speed may
  /// vanish there): |C' x C''| (a quadratic) at its maximum over |C'|^3 at the distance of the
  /// origin from the Bézier hull of C', on both halves of the span.
  double spanCurvatureBound(std::size_t i) const;

  /// Chord tolerance [m] of the linear pieces used by the closest-point search.
  static constexpr double kFlatness = 2e-3;

 private:
  std::size_t findSpan(double u) const;  // index k with U[k] <= u < U[k+1], k a non-empty span
  void evalSpan(std::size_t k, double u, Vec2* p, Vec2* d1, Vec2* d2) const;
  double spanArcLength(std::size_t k, double a, double b) const;  // Gauss-Legendre
  void buildTables();
  void refine(const Vec2& q, double lo, double hi, ClosestPoint& cp) const;
  void scanPieces(const Vec2& q, std::size_t first, std::size_t last, double ulo, double uhi,
                  ClosestPoint& best) const;

  std::vector<double> knots_;
  std::vector<Vec2> ctrl_;
  std::vector<std::size_t> spans_;  // knot index k of every non-empty span, increasing
  // Arc-length table: u_table_[k] <-> s_table_[k], dense enough for linear interpolation.
  std::vector<double> u_table_;
  std::vector<double> s_table_;
  // Linear pieces from de Casteljau subdivision: vertex (piece_u_[i], piece_p_[i]); the pieces of
  // span j are vertices span_piece_[j] .. span_piece_[j+1]; span_box_ = control-polygon boxes.
  std::vector<double> piece_u_;
  std::vector<Vec2> piece_p_;
  std::vector<std::size_t> span_piece_;
  std::vector<Eigen::Vector4d> span_box_;  // min x, min y, max x, max y
  std::vector<std::array<Vec2, 4>> span_bezier_;
};

}  // namespace sitenav
