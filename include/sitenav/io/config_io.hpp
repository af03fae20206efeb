#pragma once
/// \file YAML configuration files: the machine (vehicles/*.yaml, keys = VehicleParams field
/// names, angles as `*_deg`) and the planner (PlannerConfig keys plus an optional `trajectory:`
/// mapping of TrajectoryConfig keys). Only the keys present override the defaults; unknown keys
/// and bad values throw InputError naming the file and the key
/// (`<file>: <key>: ...`); every number has the range of docs/FORMATS.md.
#include <yaml-cpp/yaml.h>

#include <string>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

/// Overrides the fields of `vehicle` named in `node` (a mapping). \throws InputError
void readVehicle(const YAML::Node& node, const std::string& source, VehicleParams& vehicle);

/// Overrides the fields of `config` named in `node`. A `trajectory:` key is read into
/// `*trajectory`; when `trajectory` is null that key is refused. \throws InputError
/// Keys are named `prefix.key` in errors (e.g. `planner.gear_change_cost` in a scenario).
void readPlannerConfig(const YAML::Node& node, const std::string& source, PlannerConfig& config,
                       TrajectoryConfig* trajectory = nullptr, const std::string& prefix = "");

/// Overrides the fields of `config` named in `node`. \throws InputError
void readTrajectoryConfig(const YAML::Node& node, const std::string& source,
                          TrajectoryConfig& config, const std::string& prefix = "trajectory");

/// A vehicle file: every key of VehicleParams (docs/FORMATS.md), or `defaults: thor` and any of
/// them. \throws InputError naming the file and the key
VehicleParams loadVehicleFile(const std::string& path);
/// The text of a vehicle file, as loadVehicleFile reads it. \throws InputError naming `source`
VehicleParams parseVehicleFile(const std::string& text, const std::string& source);

/// A planner file on the defaults (a `trajectory:` mapping is refused here). \throws InputError
PlannerConfig loadPlannerConfigFile(const std::string& path);

/// A planner file with its optional `trajectory:` mapping. \throws InputError
void loadPlannerSettingsFile(const std::string& path, PlannerConfig& config,
                             TrajectoryConfig& trajectory);
/// The text of a planner file, as loadPlannerSettingsFile reads it. \throws InputError
void parsePlannerSettings(const std::string& text, const std::string& source, PlannerConfig& config,
                          TrajectoryConfig& trajectory);

}  // namespace sitenav
