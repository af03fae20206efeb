#pragma once
// The planner's messages (planner.cpp, planner_strategies.cpp): internal.
#include <string>

#include "sitenav/planning/planner.hpp"

namespace sitenav::detail {

/// `v` with `prec` decimals.
std::string fmt(double v, int prec = 2);
/// "lattice shortcut by N curve(s), ..." / "analytic shot, ..." of a curve plan.
std::string curveMessage(const PlanResult& r);

}  // namespace sitenav::detail
