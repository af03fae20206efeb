#pragma once
/// \file The extended A* of paper section II on the block map: states with heading and driving
/// direction (Fig. 3), start/goal sector rule (Fig. 4), alternate goal poses (Fig. 5), trivial
/// path planning (Fig. 6) and post-processing (Fig. 7) — docs/PLANNING.md.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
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
  std::size_t workspace_bytes = 0;  ///< scratch memory held by the query's workspace [bytes]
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

namespace detail {
struct LatticeScratch;  // lattice_planner.cpp
}
class FreeSpaceTables;  // the heuristic's free-space tables (internal: planning/heuristic.hpp)

/// The lattice's working memory for one query at a time: the query's block map, the heuristic's
/// distance field, the A* storage, and the free-space heuristic tables of the costs it met
/// (computed when a query first needs one, then kept). Owned by the caller (the Planner keeps
/// one per concurrent query, all sharing the Planner's tables; nothing is thread_local or
/// global): one workspace must not serve two queries at once. Reused, a query allocates only
/// when it meets a larger map than any before.
class LatticeWorkspace {
 public:
  LatticeWorkspace();  ///< with tables of its own
  /// With `tables` shared with other workspaces (thread-safe; a Planner's pool).
  explicit LatticeWorkspace(std::shared_ptr<FreeSpaceTables> tables);
  ~LatticeWorkspace();
  LatticeWorkspace(LatticeWorkspace&&) noexcept;
  LatticeWorkspace& operator=(LatticeWorkspace&&) noexcept;
  /// Sizes the storage for `map`, so that the first query on a site pays no allocation: part of
  /// preparing a site. (The free-space tables are computed by the queries that need them.)
  void prepare(const PlanningMap& map);
  std::size_t bytes() const;  ///< [bytes] held
  detail::LatticeScratch& scratch() { return *impl_; }

 private:
  std::unique_ptr<detail::LatticeScratch> impl_;
};

/// Plans from `start` to `goal` (exact poses; the goal heading is rounded to the nearest of the
/// 8 lattice headings for the search and restored exactly in the output) with the caller's
/// workspace and the query's stop condition (polled every budget_check_interval expansions, a
/// stop reported as budget_exhausted "cancelled"; it replaces options.cancel). Never throws on
/// ordinary failure. Concurrent calls on one PlanningMap are safe, each with its own workspace.
LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start, const Pose2& goal, const QueryOptions& options,
                              const StopCondition& stop, LatticeWorkspace& workspace);
/// The same with a workspace of its own (allocated for this call) and options.cancel as the stop.
LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start, const Pose2& goal,
                              const QueryOptions& options = {});

}  // namespace sitenav
