#pragma once
/// \file The closed loop of paper section IV: the simulated machine (VehicleModel at dt), the
/// sensors and the localizer, the path follower at its own rate; clearance measured on the TRUE
/// footprint against the original map. One call = one deterministic run of a seed, so a Monte
/// Carlo runner can call it from any thread.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/localization/localizer.hpp"
#include "sitenav/localization/sensor_config.hpp"
#include "sitenav/navigation/navigator.hpp"
#include "sitenav/simulation/sensor_sim.hpp"
#include "sitenav/simulation/vehicle_model.hpp"
#include "sitenav/tracking/controller_config.hpp"
#include "sitenav/tracking/path_follower.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// Outcome of a run (result.json "status", docs/FORMATS.md).
enum class SimStatus {
  Reached,       ///< the follower arrived within its tolerances
  StoppedShort,  ///< the follower stopped at the end outside its tolerances
  Aborted,       ///< the follower gave up (see SimResult::abort_reason)
  Collision,     ///< the true footprint touched an original obstacle cell
  Timeout,       ///< max_time elapsed
  NoPath,        ///< nothing to drive: the planner failed
  /// the follower stopped because the estimate's uncertainty did not fit the clearance and did
  /// not shrink in time (abort_reason localization)
  StoppedUncertain,
  /// no path to the target for NavigatorConfig::blocked_after_s on a changing site (issue 16)
  Blocked,
};
/// "reached" | "stopped_short" | "aborted" | "collision" | "timeout" | "no_path" |
/// "stopped_uncertain" | "blocked".
const char* toString(SimStatus s);

struct SimulationConfig {
  double dt = 0.01;         ///< [s] vehicle integration step
  double max_time = 600.0;  ///< [s] simulated time limit
  std::uint64_t seed = 1;   ///< seeds every noise source of the run
  LocalizationMode localization = LocalizationMode::Exact;
  SensorConfig sensors;         ///< noisy modes only
  EkfConfig ekf;                ///< mode ekf only
  bool record_trace = true;     ///< fill SimResult::trace / estimates (off for Monte Carlo)
  bool record_gps = false;      ///< keep the GPS fixes (pictures)
  double clearance_cap = 10.0;  ///< [m] clearances are searched up to this distance
};

/// What to drive: the trajectory planned from `start` to `goal` on `map`.
struct SimulationProblem {
  /// Clearance of the TRUE footprint against the ORIGINAL (not grown) map; prepared once per
  /// site and shared by any number of runs. Null: a checker is built from `map` (if set).
  std::shared_ptr<const FootprintChecker> checker;
  const GridMap* map =
      nullptr;            ///< ORIGINAL site map when no checker is given; both null = no check
  Trajectory trajectory;  ///< the planner's trajectory
  Pose2 start;            ///< where the machine stands at t = 0
  Pose2 goal;             ///< the target pose (final errors are measured against it)
  VehicleParams vehicle;
  ControllerConfig controller;
  double planning_time_ms = 0.0;  ///< reported in the result
};

/// One trace row [t, x, y, yaw, v, steer] of the TRUE state (result.json "trace").
struct TraceRow {
  double t = 0.0;      ///< [s]
  double x = 0.0;      ///< [m]
  double y = 0.0;      ///< [m]
  double yaw = 0.0;    ///< [rad]
  double v = 0.0;      ///< [m/s] signed
  double steer = 0.0;  ///< [rad] actual steering angle
};

/// What the machine's footprint touched (result.json `collision.with`).
enum class ContactWith { Obstacle, Box, Mover };
const char* toString(ContactWith w);  ///< "obstacle" | "box" | "mover"

/// The first contact of a run (result.json `collision`): any overlap of the true footprint with
/// an obstacle of the map, a box of the site or a mover, standing or driving.
struct CollisionRecord {
  double t = 0.0;  ///< [s]
  Pose2 pose;      ///< the machine's true pose
  ContactWith with = ContactWith::Obstacle;
  /// obstacle: the touched cell, row * width + column (rows from the bottom); box: its add_box
  /// index; mover: its index in the scenario's movers
  int index = -1;
};

/// The closest the true footprint came to a mover's (result.json `closest_mover_approach`).
struct MoverApproach {
  double t = 0.0;           ///< [s]
  double distance_m = 0.0;  ///< [m] 0 = contact
  int mover = -1;           ///< its index in the scenario's movers (-1: no mover)
};

struct SimResult {
  SimStatus status = SimStatus::NoPath;
  AbortReason abort_reason = AbortReason::None;
  std::string message;
  double final_position_error_m = 0.0;   ///< true rear axle to the goal position
  double final_heading_error_deg = 0.0;  ///< |true yaw - goal yaw|
  double rms_lateral_error_m = 0.0;      ///< true rear axle to the current segment, while moving
  double max_lateral_error_m = 0.0;
  double min_clearance_m = 0.0;  ///< true footprint vs original obstacles (<= 0 contact)
  double duration_s = 0.0;       ///< simulated time until the end of the run
  double distance_m = 0.0;       ///< driven distance
  double planning_time_ms = 0.0;
  int segments_driven = 0;        ///< segments started (direction changes + 1)
  Pose2 final_pose;               ///< true pose at the end
  Pose2 final_estimate;           ///< the localizer's pose at the end
  int corrections = 0;            ///< re-approaches driven to get on the mark
  double uncertain_wait_s = 0.0;  ///< [s] stood waiting for the uncertainty to fit
  /// Filter consistency (noisy modes): per controller tick and position axis (x, y), how often
  /// the true error was within twice the estimate's own standard deviation on that axis.
  long consistency_samples = 0;
  long consistency_inside = 0;
  // A changing site (issue 16; zero / empty on a static one).
  int replans = 0;         ///< plans made after the first
  double wait_s = 0.0;     ///< [s] yielding to movers or standing without a path
  int events_seen = 0;     ///< site changes the machine learnt of
  int mover_contacts = 0;  ///< controller ticks with the footprint overlapping a mover's
  std::optional<CollisionRecord> collision;  ///< the contact that ended the run (status collision)
  std::vector<YieldRecord> yield_records;    ///< every hold for movers
  MoverApproach closest_mover_approach;      ///< over the run (mover -1 without movers)
  int blocked_by_mover = -1;  ///< status blocked: the mover whose gap never came (-1: no path)
  /// Lane stretches the navigator kept the route off (short gaps between a mover's passes).
  std::vector<SiteBox> avoided_stretches;
  std::vector<ReplanRecord> replan_records;  ///< every plan after the first
  std::vector<Trajectory> plans;             ///< every plan driven (pictures), the first included
  std::vector<TraceRow> trace;               ///< at the controller rate
  std::vector<Pose2> estimates;              ///< the estimated pose for every trace row
  /// The estimate's covariance (x, y, yaw) for every trace row (logs: io/foxglove_log.hpp).
  std::vector<Eigen::Matrix3d> estimate_covariances;
  /// A changing site, with the trace: the Navigator's state (navigation/navigator.hpp toString)
  /// from each time it changed, e.g. {12.5, "yielding"} (logs).
  std::vector<std::pair<double, std::string>> nav_states;
  std::vector<GpsFix> gps_fixes;  ///< when record_gps
};

/// Runs one closed-loop drive. Deterministic: the same problem and config give the same result,
/// bit for bit. Never throws on ordinary failure (statuses); \throws std::invalid_argument for
/// a non-positive dt or an invalid SensorConfig in a noisy mode (validate first).
SimResult simulate(const SimulationProblem& problem, const SimulationConfig& config);

/// The result of a run that never started because planning failed (status NoPath).
SimResult noPathResult(const std::string& message, double planning_time_ms);

}  // namespace sitenav
