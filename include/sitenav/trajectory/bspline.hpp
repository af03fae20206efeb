#pragma once
/// \file Cubic B-spline curve (paper section II, trajectory generation; NURBS Book §9.3.4).
#include <cstddef>
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// Result of a closest-point query.
struct ClosestPoint {
  double u = 0.0;        ///< curve parameter of the closest point
  Vec2 point = Vec2::Zero();
  double distance = 0.0; ///< [m]
};

/// A clamped cubic B-spline in the plane: knots U (size = control points + 4), control points.
/// Value type; evaluation by de Boor; an arc-length table built once at construction.
class CubicBSpline {
 public:
  CubicBSpline() = default;
  /// \throws std::invalid_argument when the knot vector does not fit the control points.
  CubicBSpline(std::vector<double> knots, std::vector<Vec2> control_points);

  static constexpr int degree() { return 3; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Vec2>& controlPoints() const { return ctrl_; }
  bool empty() const { return ctrl_.empty(); }
  double uMin() const;
  double uMax() const;

  Vec2 point(double u) const;                       ///< C(u)
  Vec2 derivative(double u, int order = 1) const;   ///< C'(u) (order 1) or C''(u) (order 2)
  /// Signed curvature in the curve's own parameter direction (left turn positive) [1/m].
  double curvature(double u) const;
  /// Unit tangent in the parameter direction.
  Vec2 tangent(double u) const;

  double length() const;                  ///< [m] total arc length
  double arcLengthAt(double u) const;     ///< [m] arc length from uMin to u
  double paramAtArcLength(double s) const;///< inverse of arcLengthAt, s clamped to [0, length]

  /// Global closest point: de Casteljau subdivision into short linear pieces, then Newton.
  ClosestPoint closestPoint(const Vec2& q) const;
  /// Warm-started closest point, searched only within +-window [m] of arc length around u_prev,
  /// so a self-crossing path cannot make the result jump to another branch.
  ClosestPoint closestPointNear(const Vec2& q, double u_prev, double window) const;

 private:
  std::vector<double> knots_;
  std::vector<Vec2> ctrl_;
  // Arc-length table: u_table_[k] <-> s_table_[k], dense enough for linear interpolation.
  std::vector<double> u_table_;
  std::vector<double> s_table_;
};

}  // namespace sitenav
