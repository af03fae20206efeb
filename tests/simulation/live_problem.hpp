// The navigation problem of a generated site for the simulation tests (test_navigation,
// test_crossing): the machine (Thor unless told) with its margins, a planning budget that tests
// planning, not the deadline.
#pragma once

#include <memory>

#include "sitenav/navigation/live_scenarios.hpp"
#include "sitenav/simulation/navigation_sim.hpp"

namespace sitenav::testing_support {

/// `known`: the site publishes every mover's plan.
inline NavigationProblem problemOf(const LiveScenario& s, bool known,
                                   const VehicleParams& vehicle = {}) {
  NavigationProblem p;
  p.vehicle = vehicle;
  p.map = std::make_shared<const GridMap>(s.map);
  p.start = s.start;
  p.goal = s.goal;
  applyVehicleMargins(p.vehicle, p.planner, p.trajectory);
  p.planner.time_budget_s = 30.0;  // planning is tested, not the deadline
  p.dynamics = s.dynamics;
  for (Mover& m : p.dynamics.movers) m.plan_known = known;
  return p;
}

}  // namespace sitenav::testing_support
