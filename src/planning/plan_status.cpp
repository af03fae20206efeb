#include "sitenav/planning/plan_status.hpp"

#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::StartOccupied:
      return "start_occupied";
    case PlanStatus::GoalOccupied:
      return "goal_occupied";
    case PlanStatus::NoPath:
      return "no_path";
    case PlanStatus::BudgetExhausted:
      return "budget_exhausted";
    case PlanStatus::Infeasible:
      return "infeasible";
    case PlanStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

const char* toString(PlanReason r) {
  switch (r) {
    case PlanReason::None:
      return "none";
    case PlanReason::InvalidPose:
      return "invalid_pose";
    case PlanReason::OutsideMap:
      return "outside_map";
    case PlanReason::InvalidConfig:
      return "invalid_config";
    case PlanReason::StartCellOccupied:
      return "start_cell_occupied";
    case PlanReason::StartFootprintTooClose:
      return "start_footprint_too_close";
    case PlanReason::StartInGrownObstacle:
      return "start_in_grown_obstacle";
    case PlanReason::GoalCellOccupied:
      return "goal_cell_occupied";
    case PlanReason::GoalFootprintBlocked:
      return "goal_footprint_blocked";
    case PlanReason::GoalInGrownObstacle:
      return "goal_in_grown_obstacle";
    case PlanReason::Unreachable:
      return "unreachable";
    case PlanReason::NoDrivableTrajectory:
      return "no_drivable_trajectory";
    case PlanReason::Budget:
      return "budget";
    case PlanReason::Deadline:
      return "deadline";
  }
  return "unknown";
}

const char* toString(PlanStrategy s) {
  switch (s) {
    case PlanStrategy::None:
      return "none";
    case PlanStrategy::AlreadyThere:
      return "already_there";
    case PlanStrategy::Trivial:
      return "trivial";
    case PlanStrategy::Lattice:
      return "lattice";
    case PlanStrategy::LatticeCurves:
      return "lattice_curves";
    case PlanStrategy::HybridSearch:
      return "hybrid_search";
    case PlanStrategy::FinerBlocks:
      return "finer_blocks";
    case PlanStrategy::CoarserBlocks:
      return "coarser_blocks";
    case PlanStrategy::AnalyticShot:
      return "analytic_shot";
    case PlanStrategy::RotatedHeading:
      return "rotated_heading";
  }
  return "unknown";
}

std::optional<StrategyKind> strategyKindFromString(std::string_view name) {
  for (StrategyKind k :
       {StrategyKind::Lattice, StrategyKind::HybridSearch, StrategyKind::FinerBlocks,
        StrategyKind::CoarserBlocks, StrategyKind::AnalyticShot, StrategyKind::RotatedHeading})
    if (name == toString(k)) return k;
  return std::nullopt;
}

PlanReason defaultReason(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok:
      return PlanReason::None;
    case PlanStatus::StartOccupied:
      return PlanReason::StartInGrownObstacle;
    case PlanStatus::GoalOccupied:
      return PlanReason::GoalInGrownObstacle;
    case PlanStatus::NoPath:
      return PlanReason::Unreachable;
    case PlanStatus::BudgetExhausted:
      return PlanReason::Budget;
    case PlanStatus::Infeasible:
      return PlanReason::NoDrivableTrajectory;
    case PlanStatus::InvalidInput:
      return PlanReason::InvalidConfig;
  }
  return PlanReason::None;
}

}  // namespace sitenav
