#pragma once
/// \file A closed-loop run as `sitenav simulate` sets it up, from whatever front end (a scenario
/// file, the Python module, a generator): its settings, the route planned once from the start
/// (RoutePlanner with the clearance the follower's uncertainty rule will need), the simulation
/// problem of a static site or the navigation problem of a changing one, and the drive.
#include <memory>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/navigation/navigator.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/navigation_sim.hpp"
#include "sitenav/simulation/simulator.hpp"
#include "sitenav/tracking/controller_config.hpp"

namespace sitenav {

/// What a run is made of, besides its map (docs/FORMATS.md, the scenario file's keys).
struct RunSettings {
  Pose2 start;  ///< start pose
  Pose2 goal;   ///< target pose
  VehicleParams vehicle;
  PlannerConfig planner;        ///< `planner:` keys
  TrajectoryConfig trajectory;  ///< `planner: { trajectory: {...} }`
  ControllerConfig controller;
  SimulationConfig simulation;  ///< dt, max_time, seed, localization mode, sensors, EKF
  /// `events`, `movers`, `perception` (issue 16): a changing site; empty = the static one.
  SiteDynamics dynamics;
  NavigatorConfig navigation;  ///< `navigation:` keys (docs/NAVIGATION.md)
};

/// A run made ready to drive: the trajectory planned once from the start pose, and the
/// simulation problem filled (footprint checker on the original map, trajectory, poses, vehicle,
/// controller). `plan.status` tells whether planning succeeded.
struct PreparedRun {
  std::shared_ptr<const PlanningMap> planning_map;  ///< original, grown and block maps
  PlanResult plan;
  SimulationProblem problem;
  /// [m] > 0: the clearance the route was first planned with (routeClearance).
  double uncertainty_clearance_m = 0.0;
  /// A changing site (the run has events or movers): what simulateNavigation drives, the
  /// Navigator planning from the start itself; null on a static site.
  std::shared_ptr<const NavigationProblem> navigation;
};

/// The clearance the follower's uncertainty rule will need of a route under the run's receiver:
/// k (sigma + r sigma_yaw) + uncertainty_clearance_m, sigma the nominal fix sigma for a
/// correlated error and for white fixes what the segment-start hold averages them down to
/// (sigma / sqrt(rate x uncertainty_start_hold_s)); 0 for exact localization or the rule off
/// (ControllerConfig::uncertainty_k).
double routeClearance(const RunSettings& settings);

/// Plans the route from the start (RoutePlanner: the wide route of routeClearance first, the
/// ordinary one when there is none) and fills the problems. The poses must lie on the map.
/// \throws std::invalid_argument for planner settings the site preparation refuses.
PreparedRun prepareRun(const RunSettings& settings, GridMap map);

/// One closed-loop run with its trace. When planning failed, the no_path result: nothing
/// driven, the final pose is the start and the final errors are measured from it.
/// `record_gps` keeps the GPS fixes (for a picture).
SimResult driveRun(const RunSettings& settings, const PreparedRun& prepared,
                   bool record_gps = false);

/// `mc.runs` seeded runs of a prepared run whose plan succeeded, without their full traces
/// (`mc.trace_spacing_m` as given). \throws std::invalid_argument when the plan failed.
MonteCarloResult driveRuns(const RunSettings& settings, const PreparedRun& prepared,
                           const MonteCarloConfig& mc);

}  // namespace sitenav
