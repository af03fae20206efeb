#include "sitenav/planning/plan_status.hpp"

namespace sitenav {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::StartOccupied: return "start_occupied";
    case PlanStatus::GoalOccupied: return "goal_occupied";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::BudgetExhausted: return "budget_exhausted";
    case PlanStatus::Infeasible: return "infeasible";
    case PlanStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

}  // namespace sitenav
