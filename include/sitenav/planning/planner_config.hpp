#pragma once
/// \file Every tunable of the lattice planner, defaults in exactly this one place
/// (docs/PLANNING.md).
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/plan_status.hpp"

namespace sitenav {

/// The strategies of Planner::plan, the ones PlannerConfig::strategies allows: the direct curve
/// first (with analytic_shot), then the search the query's findings favour, then the others in
/// the listed order, until one gives a verified plan (docs/PLANNING.md, "The strategies"): the
/// listable values of the one
/// strategy enum, PlanStrategy (plan_status.hpp) — Lattice, HybridSearch, FinerBlocks,
/// CoarserBlocks, AnalyticShot, RotatedHeading — which also names what gave a plan.
using StrategyKind = PlanStrategy;
/// The listable strategy named `name` (as toString spells it); nullopt when there is none.
std::optional<StrategyKind> strategyKindFromString(std::string_view name);

/// The site's preparation, fixed once by PlanningMap: region growing and block size.
struct SiteConfig {
  /// Block size k in cells. Default (nullopt): derived from the machine's minimum turning radius
  /// so that a 45-degree turn per block is drivable: k = round(0.8 * R_min / resolution), >= 1.
  std::optional<int> block_size_cells;
  /// Region growing in cells. Default (nullopt): ceil((width / 2 + safety_margin) / resolution).
  std::optional<int> growth_cells;
  /// [m] added to half the machine width for the default growth. Default (nullopt): the
  /// machine's own margin, VehicleParams::safety_margin_m (wherever a vehicle is given, its
  /// margin applies unless a config sets this).
  std::optional<double> safety_margin;
  /// The margin used for `vehicle`: safety_margin, or the machine's own when unset.
  double safetyMargin(const VehicleParams& vehicle) const {
    return safety_margin.value_or(vehicle.safety_margin_m);
  }
};

/// The planner's search on a prepared site: costs, budgets, the deadline, the strategies.
struct SearchConfig {
  double backward_factor =
      2.0;                 ///< cost multiplier of a backward step (>= 1 keeps forward preferred)
  double turn_cost = 1.0;  ///< [m] added when the heading changes by 45 degrees
  double gear_change_cost = 20.0;  ///< [m] added when the gear differs from the state's gear
  /// [m] distance of the alternate goal pose behind (forward arrival) or in front of (backward
  /// arrival) the target (Fig. 5). Default (nullopt): two blocks.
  std::optional<double> approach_distance;
  bool allow_backward = true;  ///< false: forward motions only (and forward arrival only)
  double trivial_opening_angle_deg = 10.0;   ///< Fig. 6: opening angle of trivial path planning
  std::size_t max_expansions = 5'000'000;    ///< search budget (states taken from the open list)
  double max_time_s = 5.0;                   ///< [s] search time budget
  std::size_t budget_check_interval = 1024;  ///< check time / cancel every N expansions
  /// [s] one deadline for the whole Planner::plan call: every strategy gets what is left, none
  /// starts without time for it; the call returns within about this (docs/PLANNING.md).
  double time_budget_s = 1.0;
  /// The strategies allowed, in the order they are tried after the direct curve and the first
  /// search the findings choose (docs/PLANNING.md, "The strategies").
  std::vector<StrategyKind> strategies = {StrategyKind::Lattice,      StrategyKind::HybridSearch,
                                          StrategyKind::FinerBlocks,  StrategyKind::CoarserBlocks,
                                          StrategyKind::AnalyticShot, StrategyKind::RotatedHeading};
};

/// A planner settings file (`--config`, scenario `planner:`) holds both, as flat keys:
/// PlanningMap takes the site part, Planner the search part (one configuration per object).
struct PlannerConfig : SiteConfig, SearchConfig {};

}  // namespace sitenav
