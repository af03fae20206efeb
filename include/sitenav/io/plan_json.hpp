#pragma once
/// \file plan.json of `sitenav plan` (SPEC §3), key for key, plus a few extra keys.
#include <string>

#include <nlohmann/json.hpp>

#include "sitenav/planning/planner.hpp"

namespace sitenav {

/// The plan.json document: status, message, segments[] {direction, waypoints [[x, y, yaw]],
/// bspline {degree, knots, control_points}, spline_waypoints}, samples[] {s, x, y, yaw,
/// curvature, direction, segment} at `sample_spacing` (<= 0.25 m), stats {planning_time_ms,
/// expansions, length_m, direction_changes, max_abs_curvature, min_clearance_m, trivial, and
/// more}. A failed plan has empty segments and samples and its lattice path (if any) under
/// "lattice_segments". Angles in radians.
nlohmann::json planToJson(const PlanResult& result, double sample_spacing = 0.25);

/// Writes planToJson(result) to `path`. \throws InputError when the file cannot be written.
void writePlanJson(const std::string& path, const PlanResult& result, double sample_spacing = 0.25);

}  // namespace sitenav
