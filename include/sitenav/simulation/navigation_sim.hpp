#pragma once
/// \file Closed loop on a changing site (issue 16): the simulated machine, its sensors and
/// localizer, and the Navigator (plan, follow, monitor, replan) instead of a single follower;
/// boxes appear and go at their times, movers drive their paths, the machine learns of them
/// within its perception range. Clearance and contacts are of the TRUE footprint against the
/// site as it is at each instant (original map, boxes present, movers).
#include <memory>

#include "sitenav/navigation/navigator.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav {

struct NavigationProblem {
  std::shared_ptr<const GridMap> map;  ///< the ORIGINAL site map (required)
  Pose2 start, goal;
  VehicleParams vehicle;
  PlannerConfig planner;
  TrajectoryConfig trajectory;
  ControllerConfig controller;
  NavigatorConfig navigator;
  SiteDynamics dynamics;
};

/// One deterministic run (as simulate()); the first plan is made at t = 0 from the start.
/// result.status: reached | blocked | collision | timeout | no_path (no plan at the start and
/// none within blocked_after_s is `blocked`) | the follower's ending. \throws
/// std::invalid_argument for a null map or dt <= 0.
SimResult simulateNavigation(const NavigationProblem& problem, const SimulationConfig& config);

}  // namespace sitenav
