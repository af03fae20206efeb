#pragma once
/// \file The scenario file of `sitenav simulate` (docs/FORMATS.md): map, start, goal, vehicle,
/// planner, controller, localization and simulation settings. Every fault throws InputError naming
/// the file and the key; unknown keys are refused (a typo must not silently fall back to a
/// default).
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/navigation/navigator.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/simulation/navigation_sim.hpp"
#include "sitenav/simulation/simulator.hpp"
#include "sitenav/tracking/controller_config.hpp"

namespace sitenav::io {

struct Scenario {
  std::string source;        ///< the scenario file as given
  std::string map_path;      ///< resolved against the scenario file's folder
  Pose2 start;               ///< start pose (yaw from `yaw_deg`)
  Pose2 goal;                ///< target pose
  std::string vehicle_path;  ///< resolved; empty = built-in Thor parameters
  VehicleParams vehicle;
  PlannerConfig planner;        ///< `planner:` keys (io/config_io.hpp readPlannerConfig)
  TrajectoryConfig trajectory;  ///< `planner: { trajectory: {...} }`
  ControllerConfig controller;
  SimulationConfig simulation;  ///< dt, max_time, seed, localization mode, sensors, EKF
  /// `events`, `movers`, `perception` (issue 16): a changing site; empty = the static one.
  SiteDynamics dynamics;
  NavigatorConfig navigation;  ///< `navigation:` keys (docs/NAVIGATION.md)
};

/// A scenario made ready to drive: its map loaded, the trajectory planned once from the start
/// pose, and the simulation problem filled (footprint checker on the original map, trajectory,
/// poses, vehicle, controller). `plan.status` tells whether planning succeeded.
struct PreparedScenario {
  std::shared_ptr<const PlanningMap> planning_map;  ///< original, grown and block maps
  PlanResult plan;
  SimulationProblem problem;
  /// [m] > 0: the clearance the route was first planned with (uncertaintyClearance).
  double uncertainty_clearance_m = 0.0;
  /// A changing site (the scenario has events or movers): what simulateNavigation drives, the
  /// Navigator planning from the start itself; null on a static site.
  std::shared_ptr<const NavigationProblem> navigation;
};

/// The clearance the follower's uncertainty rule will need of a route under the scenario's
/// receiver: k (sigma + r sigma_yaw) + uncertainty_clearance_m, sigma the nominal fix sigma for a
/// correlated error and for white fixes what the segment-start hold averages them down to
/// (sigma / sqrt(rate x uncertainty_start_hold_s)); 0 for exact localization or the rule off
/// (ControllerConfig::uncertainty_k).
double uncertaintyClearance(const Scenario& scenario);

/// Loads the map and plans. \throws InputError for an unreadable map or a bad planner config.
PreparedScenario prepareScenario(const Scenario& scenario);
/// As above on a map given in memory (scenario.map_path is not read), e.g. a generated one.
/// \throws InputError for a bad planner config.
PreparedScenario prepareScenario(const Scenario& scenario, GridMap map);

/// Reads a scenario file. \throws InputError naming the file and the key.
Scenario loadScenario(const std::string& path);
/// Parses scenario text; relative paths are resolved against `base_dir`.
Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir);

/// A scenario given in parts (the Python module's simulate(map, start, goal, ...)): the exact
/// poses and the text of a mapping with the other scenario keys (vehicle, planner, controller,
/// localization, simulation, events, movers, perception, navigation; none required), read as a
/// scenario file's. The map is given to prepareScenario(scenario, map). \throws InputError
/// naming `source` and the key.
Scenario parseScenarioSettings(const std::string& yaml_text, const std::string& source,
                               const std::string& base_dir, const Pose2& start, const Pose2& goal);

/// The `controller:` mapping: keys are ControllerConfig's member names; unknown keys, wrong
/// types and out-of-range values throw InputError naming `source` and `controller.<key>`.
ControllerConfig readControllerConfig(const YAML::Node& node, const std::string& source,
                                      ControllerConfig base = {});

}  // namespace sitenav::io
