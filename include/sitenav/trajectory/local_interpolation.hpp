#pragma once
/// \file Local cubic B-spline interpolation of waypoints, paper equations 1-9 (Piegl & Tiller,
/// The NURBS Book §9.3.4) with the corrections of docs/TRAJECTORY.md: end tangents in the direction
/// of travel and the parameter step u_{k+1} = u_k + 3 |P_{k,1} - P_{k,0}| (eq. 7 as corrected).
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/trajectory/bspline.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// Drops consecutive waypoints closer than `tol` [m] to the previous kept one (zero-length
/// chords make eq. 1 undefined). The first and the last waypoint are always kept; when the last
/// coincides with a kept interior one, the interior one is dropped.
std::vector<Pose2> removeRepeatedWaypoints(const std::vector<Pose2>& waypoints, double tol = 1e-6);

/// Unit tangents T_0..T_n: eq. 1 for the interior ones (alpha_k = 1/2 when its denominator is 0),
/// T_0 = t_start and T_n = t_end (eq. 2, already the direction of travel, normalised here).
/// \pre points.size() >= 2, no two consecutive points equal.
std::vector<Vec2> localTangents(const std::vector<Vec2>& points, const Vec2& t_start,
                                const Vec2& t_end);

/// The C1 cubic B-spline through `points` with the given unit tangents (eqs. 3-9): 2n+2 control
/// points, 2n+6 knots normalised to [0, 1], double interior knots.
/// \throws std::invalid_argument for fewer than 2 points, size mismatch, equal consecutive points.
CubicBSpline interpolateWithTangents(const std::vector<Vec2>& points,
                                     const std::vector<Vec2>& tangents);

/// Eqs. 1-9 for one gear segment: tangents from eq. 1, end tangents from the first and last
/// pose in the direction of travel (eq. 2; T = -(cos yaw, sin yaw) when backward).
/// \throws std::invalid_argument for fewer than 2 distinct waypoints (after removal of repeats).
CubicBSpline interpolateWaypoints(const std::vector<Pose2>& waypoints, Gear direction);

/// A trajectory segment from a planner segment (repeats removed, then eqs. 1-9).
/// \throws std::invalid_argument for fewer than 2 distinct waypoints.
TrajectorySegment interpolateSegment(const PathSegment& segment);

/// The paper's trajectory: one eq. 1-9 spline per segment; segments with fewer than two
/// distinct waypoints are skipped (nothing to drive).
Trajectory interpolatePath(const std::vector<PathSegment>& segments);

}  // namespace sitenav
