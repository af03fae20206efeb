#pragma once
/// \file Beyond the paper: a hybrid A* search for what the block lattice cannot represent —
/// parking in a slot barely longer than the machine, turning across a corridor, goals whose
/// alternate goal poses (Fig. 5) are blocked. The idea is Dolgov, Thrun, Montemerlo and Diebel's
/// ("Path planning for autonomous vehicles in unknown semi-structured environments", IJRR 29(5),
/// 2010), written here from its description:
///  - states are continuous poses; the closed set is discretised in (x, y, heading, gear) cells;
///  - motion primitives are arcs of the curve radius to the left and right and a straight, in
///    both gears, each checked with the footprint against the ORIGINAL map (curveIsClear);
///  - the heuristic is the larger of the obstacle-free Reeds-Shepp (or Dubins) length and the
///    2-D route length on the map grown by the largest disc around the rear axle inside the
///    footprint (a valid pose never has its axle in such a grown cell);
///  - every few expansions (every expansion near the goal) the analytic shot: connectPoses from
///    the expanded pose to the exact goal. A clear shot is a solution; the search goes on for a
///    while to find a cheaper one (HybridSearchConfig::solution_slack).
/// The result is a chain of anchors joined by drivable curves, with costs in the lattice's units,
/// ready for shortcutAnchors / the Planner's curve pipeline.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/planning/axle_cells.hpp"
#include "sitenav/planning/curve_shortcut.hpp"
#include "sitenav/planning/plan_status.hpp"
#include "sitenav/planning/reeds_shepp.hpp"
#include "sitenav/planning/stop_condition.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {

/// Tunables of the hybrid search (defaults in this one place).
struct HybridSearchConfig {
  /// [m] side of a closed-set cell. Default (nullopt): max(map resolution, R_min / 10).
  std::optional<double> cell_m;
  int headings = 72;  ///< heading bins of the closed set (5 degrees)
  /// [m] length of a motion primitive. Default (nullopt): 1.5 cell diagonals, so that every
  /// primitive leaves its cell.
  std::optional<double> step_m;
  std::size_t max_expansions = 300'000;  ///< states taken from the open list (per search)
  double max_time_s = 3.0;               ///< [s] time budget (per search)
  /// A search that runs out of states (no path at this resolution, not the 2-D proof) is
  /// repeated up to `refinements` times with cell and step scaled by refinement_factor each.
  int refinements = 2;
  double refinement_factor = 2.0 / 3.0;  ///< in (0, 1)
  /// The analytic shot is tried at every expansion within this many primitive steps of the goal
  /// (heuristic distance), and every `shot_interval` expansions farther away.
  double shot_radius_steps = 8.0;
  int shot_interval = 8;
  /// A clear shot is a solution, but not necessarily a good one (a shot from far away may take
  /// a long way round). The search goes on until the open list's smallest f (weighted) times
  /// (1 + solution_slack) reaches the best solution's cost, or for improve_expansions more
  /// expansions, and returns the cheapest solution found.
  double solution_slack = 0.05;  ///< see above
  std::size_t improve_expansions = 500;
  /// Weighted A*: f = g + heuristic_weight * h (1: admissible, exhaustive within the slack). A
  /// greedier search expands far fewer states in bays and on long routes; its path is then
  /// shortened by the curve shortcut. 2.5 was chosen on the tuning manoeuvres (seeds 1-30) and
  /// TPCAP (docs/BENCHMARKS.md).
  double heuristic_weight = 2.5;
  /// [m] approach shots: the first pose on the goal's line (behind it for a forward arrival,
  /// ahead of it for a backward one) within this distance that has 1 m of room to turn and a
  /// clear straight onto the goal is an extra shot target (the shot then drives that straight).
  /// A goal tight beside an obstacle is reached by few shots otherwise. 0: off.
  double approach_max_m = 64.0;
  /// Force the arrival gear (nullopt: either).
  std::optional<Gear> arrival;
};

struct HybridSearchResult {
  PlanStatus status = PlanStatus::NoPath;
  std::string message;
  /// The start (gear 0, cost 0), the pose after every primitive, and the exact goal, each with
  /// the gear that reaches it and the cost from the start (curveCost units).
  std::vector<PathAnchor> anchors;
  /// curves[k] joins anchors[k] to anchors[k + 1]; the last one is the analytic shot.
  std::vector<CurvePath> curves;
  std::size_t expansions = 0;
  double cost = 0.0;  ///< [m] anchors.back().cost
  explicit operator bool() const { return status == PlanStatus::Ok; }
};

/// Searches from `start` to `goal` on the checker's map with `rules` (radius, clearance, costs,
/// backward allowed); `axle`: the axle cells of that map (ConfigurationSpace::axleCells), the
/// 2-D route field's mask. Never throws on ordinary failure: NoPath when the reachable space is
/// exhausted, BudgetExhausted on the expansion / time budget or when `cancel` returns true,
/// InvalidInput for a non-finite pose or a bad configuration.
HybridSearchResult hybridSearch(const FootprintChecker& checker, const AxleCells& axle,
                                const CurveRules& rules, const Pose2& start, const Pose2& goal,
                                const HybridSearchConfig& config = {},
                                const std::function<bool()>& cancel = {});
/// The same with the query's stop condition (its deadline and cancel hook), which the search
/// polls with its own time budget every 64 expansions (a stop: budget_exhausted "cancelled").
HybridSearchResult hybridSearch(const FootprintChecker& checker, const AxleCells& axle,
                                const CurveRules& rules, const Pose2& start, const Pose2& goal,
                                const HybridSearchConfig& config, const StopCondition& stop);

}  // namespace sitenav
