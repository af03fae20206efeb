#pragma once
/// \file Typed outcome of planning (docs/FORMATS.md plan.json "status").
namespace sitenav {

enum class PlanStatus {
  Ok,               ///< a path (and, from the full Planner, a verified trajectory)
  StartOccupied,    ///< the start position's own cell is occupied in the grown map
  GoalOccupied,     ///< the goal position's own cell is occupied in the grown map
  NoPath,           ///< the search space holds no path (proved, not a budget stop)
  BudgetExhausted,  ///< expansions or time budget used up, or cancelled
  Infeasible,       ///< a path exists but no drivable, collision-free trajectory was found
  InvalidInput,     ///< NaN pose, pose outside the map, bad configuration
};

/// The plan.json spelling: "ok", "start_occupied", "goal_occupied", "no_path",
/// "budget_exhausted", "infeasible", "invalid_input".
const char* toString(PlanStatus s);

/// Why a plan failed, finer than the status (plan.json `reason`; machine-readable, so that no
/// caller needs to read the message).
enum class PlanReason {
  None,                    ///< "none": the plan is ok
  InvalidPose,             ///< "invalid_pose": a non-finite start or target pose
  OutsideMap,              ///< "outside_map": the start or target position lies outside the map
  InvalidConfig,           ///< "invalid_config": the planner or trajectory settings are invalid
  StartCellOccupied,       ///< "start_cell_occupied": the start position lies in an obstacle
  StartFootprintTooClose,  ///< "start_footprint_too_close": closer than the required clearance
  StartInGrownObstacle,    ///< "start_in_grown_obstacle": only the grown map holds it, and no
                           ///< fallback left it
  GoalCellOccupied,        ///< "goal_cell_occupied": the target position lies in an obstacle
  GoalFootprintBlocked,    ///< "goal_footprint_blocked": the footprint at the target does not fit
  GoalInGrownObstacle,     ///< "goal_in_grown_obstacle": as for the start
  Unreachable,             ///< "unreachable": the searches found no path
  NoDrivableTrajectory,    ///< "no_drivable_trajectory": paths, but none drivable and clear
  Budget,    ///< "budget": a search stopped on its expansion or time budget, or was cancelled
  Deadline,  ///< "deadline": the query's time_budget_s ran out before a plan was found
};
const char* toString(PlanReason r);

/// The strategy that produced an ok plan (plan.json `stats.strategy`).
enum class PlanStrategy {
  None,            ///< "none": no plan
  AlreadyThere,    ///< "already_there": the start is the target, nothing to drive
  Trivial,         ///< "trivial": the paper's straight path (Fig. 6)
  Lattice,         ///< "lattice": the paper's lattice path with its B-splines
  LatticeCurves,   ///< "lattice_curves": the lattice path shortcut by Reeds-Shepp / Dubins curves
  HybridSearch,    ///< "hybrid_search": hybrid A* over curve primitives
  FinerBlocks,     ///< "finer_blocks": the lattice on a finer block map
  CoarserBlocks,   ///< "coarser_blocks": the lattice on a coarser block map
  AnalyticShot,    ///< "analytic_shot": one curve from the start to the target, at any cost
  RotatedHeading,  ///< "rotated_heading": a lattice path to the target with another heading, curves
                   ///< onto it
};
const char* toString(PlanStrategy s);

/// The reason a failure of status `s` has when nothing finer is known.
PlanReason defaultReason(PlanStatus s);

}  // namespace sitenav
