#pragma once
/// \file Shortest curvature-bounded paths between two poses (beyond the paper): Reeds-Shepp
/// (forward and backward, cusps allowed; J. A. Reeds and L. A. Shepp, "Optimal paths for a car
/// that goes both forwards and backwards", Pacific J. Math. 145(2), 1990) and Dubins (one gear
/// only; L. E. Dubins, Amer. J. Math. 79, 1957). The planner uses them as an analytic shot to the
/// exact goal and to shortcut lattice paths, so that every piece it adds is drivable by
/// construction (|curvature| <= 1 / radius).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"

namespace sitenav {

/// Steering of one piece: an arc to the left (counter-clockwise seen from above when driving
/// forward), a straight line, or an arc to the right.
///
/// Convention (also while reversing): the steering wheel's side fixes the circle, the gear the
/// sense of travel on it. The signed curvature of the rear-axle path with respect to the
/// machine heading is +1/r for Left, 0 for Straight, -1/r for Right, so
///   d(yaw)/ds_driven = sign(gear) * steer / r      (s_driven >= 0, the distance driven).
/// A backward Left piece therefore stays on the circle to the machine's left and DEcreases the
/// yaw (the paper's L^-); a backward Right piece increases it.
enum class Steer : std::int8_t { Left = 1, Straight = 0, Right = -1 };

/// One piece of a curvature-bounded path, driven in one gear with constant steering.
struct PathPiece {
  Steer steer = Steer::Straight;
  Gear gear = Gear::Forward;
  double length = 0.0;  ///< [m] arc length of the rear axle, > 0
};

/// A path of pieces from `start`; every arc has radius `radius`.
struct CurvePath {
  Pose2 start;
  double radius = 1.0;            ///< [m] turning radius of the arcs
  std::vector<PathPiece> pieces;  ///< in driving order; consecutive pieces differ in steer or gear

  double length() const;  ///< [m] sum of piece lengths
  int cusps() const;      ///< gear changes along the path
  /// Pose after driving arc length s in [0, length()] (clamped); yaw = machine heading.
  Pose2 poseAt(double s) const;
  /// Gear at arc length s (the gear of the piece containing s; at a cusp, the earlier piece).
  Gear gearAt(double s) const;
  /// Single-gear segments with waypoints at most `spacing` [m] apart, every piece boundary
  /// included, each segment's last waypoint exactly where the next one starts (the cusp), the
  /// path's last waypoint the exact end pose (poseAt(length()), bit for bit). Empty for an
  /// empty path. A `spacing` that is not > 0 (or NaN) gives the piece boundaries only; a spacing
  /// below length() * 1e-5 is raised to that (at most 1e5 + pieces waypoints).
  std::vector<PathSegment> toSegments(double spacing) const;
};

/// The shortest Reeds-Shepp path from `a` to `b` with turning radius `radius` [m] (every word
/// family of the 1990 paper, with the time-flip / reflection / backwards symmetries; lengths
/// agree with OMPL's ReedsSheppStateSpace to 4e-12 relative on 300 000 random pairs, see
/// docs/benchmarks/reeds_shepp.md). Its end pose poseAt(length()) equals `b` to 1e-9 m /
/// 1e-9 rad: every candidate is integrated in closed form and checked (to 5e-10) before it is
/// returned. A goal that is a rounding error off a trivial answer (1e-6 m straight ahead and
/// 1e-14 m aside) gets the trivial answer when it passes that check, not the exact
/// micro-manoeuvre. nullopt only when radius is not finite and > 0 or a pose is not finite.
/// a == b gives an empty path. Ties (lengths within 1e-11 * radius) go to the word with fewer
/// cusps, then fewer pieces. Allocates only the returned pieces vector (about 1-3 us per call
/// on the 2-core build machine, 3x faster than OMPL's).
std::optional<CurvePath> shortestReedsShepp(const Pose2& a, const Pose2& b, double radius);

/// Up to `max_paths` distinct Reeds-Shepp paths from `a` to `b` (every word family, each end
/// self-checked like shortestReedsShepp's), shortest first: the runners-up a planner can try
/// when the shortest one touches an obstacle. Empty for invalid input.
std::vector<CurvePath> reedsSheppPaths(const Pose2& a, const Pose2& b, double radius,
                                       std::size_t max_paths);

/// The shortest Dubins path from `a` to `b` (words LSL, RSR, LSR, RSL, RLR, LRL) driven entirely
/// in gear `gear`. Backward is the time-flipped forward problem, which has the length of the
/// forward Dubins path from b to a driven in reverse. Same guarantees as shortestReedsShepp.
std::optional<CurvePath> shortestDubins(const Pose2& a, const Pose2& b, double radius,
                                        Gear gear = Gear::Forward);

}  // namespace sitenav
