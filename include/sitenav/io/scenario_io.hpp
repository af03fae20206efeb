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
#include "sitenav/simulation/run_setup.hpp"
#include "sitenav/simulation/simulator.hpp"
#include "sitenav/tracking/controller_config.hpp"

namespace sitenav::io {

/// A scenario file's run settings (simulation/run_setup.hpp) and where they came from.
struct Scenario : RunSettings {
  std::string source;        ///< the scenario file as given
  std::string map_path;      ///< resolved against the scenario file's folder
  std::string vehicle_path;  ///< resolved; empty = built-in Thor parameters
};

/// Loads the map and prepares the run (prepareRun). \throws InputError for an unreadable map,
/// a start or goal off the map, or a bad planner config, naming the file and the key.
PreparedRun prepareScenario(const Scenario& scenario);
/// As above on a map given in memory (scenario.map_path is not read), e.g. a generated one.
/// \throws InputError for a start or goal off the map or a bad planner config.
PreparedRun prepareScenario(const Scenario& scenario, GridMap map);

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
