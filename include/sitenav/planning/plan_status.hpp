#pragma once
/// \file Typed outcome of planning (SPEC §3 plan.json "status").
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

}  // namespace sitenav
