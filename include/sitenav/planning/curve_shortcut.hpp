#pragma once
/// \file Beyond the paper: drivable-by-construction paths from Reeds-Shepp / Dubins curves.
///
/// The paper interpolates the lattice's block-centre waypoints and hopes the spline is drivable;
/// with 45-degree turns per 4 m block it often is not (docs/TRAJECTORY.md, "measured tension").
/// Here the lattice path is only the guide: its poses become anchors, and a greedy shortcut joins
/// anchors far apart by the cheapest curvature-bounded curve (Dubins in one gear or Reeds-Shepp)
/// whose footprint stays clear of the ORIGINAL map. The first attempt from the start is the
/// direct shot to the exact goal — the analytic expansion of hybrid A* planners (Smac), which
/// also solves tight manoeuvres the lattice cannot represent.
#include <optional>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/reeds_shepp.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// A pose along the lattice path with the lattice cost of reaching it.
struct PathAnchor {
  Pose2 pose;
  int gear = 0;       ///< gear of the motion that reaches it (+1 / -1), 0 for the start
  double cost = 0.0;  ///< [m] lattice cost from the start (docs/PLANNING.md units)
};

/// What a curve connection must satisfy.
struct CurveRules {
  double radius = 5.0;             ///< [m] turning radius of the arcs
  double clearance_m = 0.25;       ///< [m] footprint clearance required along the curve (> this)
  double backward_factor = 2.0;    ///< cost multiplier of backward driving (PlannerConfig)
  double gear_change_cost = 20.0;  ///< [m] per gear change (PlannerConfig)
  bool allow_backward = true;      ///< false: forward Dubins only
  /// [m] the curve's two end poses need only clearance_m - end_relief_m: the trajectory passes
  /// through them exactly (fixed start and goal poses, curve joints with their exact tangents),
  /// so the margin for the spline's deviation is not needed there. The demand rises linearly
  /// back to clearance_m within end_taper_m of arc length from each end. 0: no relief.
  double end_relief_m = 0.0;
  double end_taper_m = 1.0;  ///< [m] > 0
};

/// Lattice cost of driving `path` when the machine arrives in `gear_before` (0 = standing, no
/// gear yet): length x (1 | backward_factor) + gear_change_cost per gear change.
double curveCost(const CurvePath& path, int gear_before, const CurveRules& rules);

/// True when the footprint keeps more than `rules.clearance_m` (less the end relief near the
/// ends) from every obstacle of the checker's map at the poses it measures, and more than
/// clearance_m - end_relief_m everywhere in between: from a pose with clearance c above that
/// floor it moves on by (c - floor) / (1 + r_far / radius) (no footprint point can move further
/// in that arc length), at least 2 mm.
bool curveIsClear(const CurvePath& path, const FootprintChecker& checker, const CurveRules& rules);

/// curveIsClear when the start pose's clearance is already known (`start_clearance`: what this
/// check measured there before, e.g. as the previous curve's end; NaN = measure it). On success
/// `end_clearance` (if not null) receives the end pose's value for the next curve.
bool curveIsClearFrom(const CurvePath& path, const FootprintChecker& checker,
                      const CurveRules& rules, double start_clearance, double* end_clearance);

/// The cheapest clear connection a -> b among Dubins forward, Dubins backward and Reeds-Shepp
/// (backward ones only when allowed) whose cost does not exceed `max_cost`; nullopt if none.
/// `arrival_gear` +1 / -1 keeps only connections that arrive in that gear (0: any).
std::optional<CurvePath> connectPoses(const Pose2& a, int gear_before, const Pose2& b,
                                      double max_cost, const FootprintChecker& checker,
                                      const CurveRules& rules, int arrival_gear = 0);

/// The anchors of a lattice result: the exact start, every state's block-centre pose with its
/// lattice heading, and the exact goal (after the Fig. 5 approach), with cumulative costs.
std::vector<PathAnchor> latticeAnchors(const LatticePlanResult& lattice, const PlanningMap& map,
                                       const SearchConfig& config, const Pose2& start,
                                       const Pose2& goal);

/// Greedy shortcut over `anchors`: from the current anchor, the farthest anchor (the goal first,
/// then galloping and bisection) that a clear connection reaches at no more than the lattice's
/// cost between them plus `cost_slack_m`. nullopt when some anchor cannot be left. When the
/// greedy chain gets stuck (a shortcut that reached an anchor in another gear than the anchors'
/// path can leave the rest of the path unreachable within its cost), it is repeated with every
/// intermediate anchor reached in the anchors' own gear, which the anchors' own chain satisfies.
std::optional<std::vector<CurvePath>> shortcutAnchors(const std::vector<PathAnchor>& anchors,
                                                      const FootprintChecker& checker,
                                                      const CurveRules& rules, double cost_slack_m);

/// Cost of a chain of curves driven one after the other from standing (curveCost summed).
double chainCost(const std::vector<CurvePath>& curves, const CurveRules& rules);

/// Single-gear planner segments of consecutive curves (same-gear neighbours merged), waypoints
/// at most `spacing` [m] apart; the last waypoint is the last curve's exact end.
std::vector<PathSegment> curvesToSegments(const std::vector<CurvePath>& curves, double spacing);

/// The trajectory of curve segments. `exact_tangents`: each spline interpolates the waypoints
/// with the curves' own tangents (eqs. 3-9 with the tangents given instead of eq. 1), so it
/// follows the arcs closely, curvature steps included; otherwise the paper's eqs. 1-9 on the
/// waypoints, which spread each curvature step over the neighbouring spans (easier to steer).
Trajectory curveTrajectory(const std::vector<CurvePath>& curves, double spacing,
                           bool exact_tangents = true,
                           std::vector<PathSegment>* segments = nullptr);

}  // namespace sitenav
