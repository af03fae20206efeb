#pragma once
/// \file The extended A* of paper section II on the block map: states with heading and driving
/// direction (Fig. 3), start/goal sector rule (Fig. 4), alternate goal poses (Fig. 5), trivial
/// path planning (Fig. 6) and post-processing (Fig. 7) — docs/PLANNING.md.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/planning/plan_status.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/stop_condition.hpp"

namespace sitenav {

/// A lattice state: block, heading h in 0..7 = E, NE, N, NW, W, SW, S, SE, and gear
/// (0 = none yet, only the start state; +1 forward; -1 backward).
struct LatticeState {
  int bx = 0;
  int by = 0;
  std::int8_t heading = 0;
  std::int8_t gear = 0;
  friend bool operator==(const LatticeState&, const LatticeState&) = default;
};

/// Per-query options; the shared PlanningMap is never modified.
struct QueryOptions {
  /// Extra blocks to treat as occupied in this query only (e.g. a trajectory repair).
  std::vector<Cell> blocked_blocks;
  /// Force the arrival direction (nullopt: search both alternate goals, keep the cheaper).
  std::optional<Gear> arrival;
  /// Skip trivial path planning (Fig. 6) even when it would apply.
  bool disable_trivial = false;
  /// Polled every budget_check_interval expansions; returning true stops with BudgetExhausted.
  std::function<bool()> cancel;
  /// Planner::plan: the strategies of this query only, in order (empty: the planner's
  /// SearchConfig::strategies), e.g. a quick lattice-only try before the whole cascade.
  std::vector<StrategyKind> strategies;
};

struct LatticeStats {
  std::size_t expansions = 0;  ///< over both alternate-goal searches
  double cost = 0.0;           ///< lattice cost of the returned path (metres, docs/PLANNING.md)
  double approach_cost = 0.0;  ///< [m] cost of the final straight approach (Fig. 5); the
                               ///< arrival with the smaller cost + approach_cost is kept
  std::size_t workspace_bytes = 0;  ///< scratch memory held by the query's thread [bytes]
  double planning_time_ms = 0.0;
  bool trivial = false;          ///< Fig. 6 shortcut taken
  Gear arrival = Gear::Forward;  ///< direction of the last segment
};

struct LatticePlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::string message;                ///< human-readable reason / summary
  std::vector<PathSegment> segments;  ///< post-processed world poses (docs/PLANNING.md)
  std::vector<LatticeState> states;   ///< raw lattice path, start ... alternate goal
  LatticeStats stats;
  explicit operator bool() const { return status == PlanStatus::Ok; }
};

/// Prepares the calling thread's query scratch for `map` (the A* storage, the block mask and the
/// heuristic field) and the free-space tables of `config`'s costs, so that the first query on a
/// site pays no allocation: part of preparing a site (Planner's constructor calls it).
void prepareLatticeQueries(const PlanningMap& map, const SearchConfig& config);

/// Plans from `start` to `goal` (exact poses; the goal heading is rounded to the nearest of the
/// 8 lattice headings for the search and restored exactly in the output). Never throws on
/// ordinary failure. Thread-safe for concurrent calls on one PlanningMap.
LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start, const Pose2& goal,
                              const QueryOptions& options = {});
/// The same with the query's stop condition (polled every budget_check_interval expansions, a
/// stop reported as budget_exhausted "cancelled"), which replaces options.cancel.
LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start, const Pose2& goal, const QueryOptions& options,
                              const StopCondition& stop);

}  // namespace sitenav
