#pragma once
/// \file plan.json of `sitenav plan` (docs/FORMATS.md, schema docs/schema/plan.schema.json).
#include <nlohmann/json.hpp>
#include <string>

#include "sitenav/planning/planner.hpp"

namespace sitenav {

/// The plan.json document: status, message, segments[] {direction, waypoints [[x, y, yaw]],
/// bspline {degree, knots, control_points}, spline_waypoints}, samples[] {s, x, y, yaw,
/// curvature, direction, segment} at `sample_spacing` (<= 0.25 m), stats {planning_time_ms,
/// expansions, length_m, direction_changes, max_abs_curvature, min_clearance_m, trivial, and
/// more}. A failed plan has empty segments and samples and its lattice path (if any) under
/// "lattice_segments". Angles in radians.
nlohmann::json planToJson(const PlanResult& result, double sample_spacing = 0.25);

/// The text of plan.json as `sitenav plan -o` writes it (one writer for the CLI and the Python
/// module): planToJson indented by one space, a final newline.
std::string planJsonText(const PlanResult& result, double sample_spacing = 0.25);

/// Writes planJsonText(result) to `path`. \throws InputError when the file cannot be written.
void writePlanJson(const std::string& path, const PlanResult& result, double sample_spacing = 0.25);

}  // namespace sitenav
