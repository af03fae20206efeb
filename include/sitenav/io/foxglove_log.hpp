#pragma once
/// \file Logs for Foxglove (docs/FORMATS.md, "MCAP logs"): an MCAP file (io/mcap_writer.hpp),
/// JSON message encoding, each channel's schema the JSON Schema of a Foxglove message type:
///   /map       foxglove.Grid             the site map (occupancy 0 free, 100 occupied), once
///   /plan      foxglove.SceneUpdate      the trajectory (a line per gear segment), footprints
///                                        at its waypoints, start and target, the machine's
///                                        footprint locked to base_link; again at each replan
///   /tf        foxglove.FrameTransform   map -> base_link (the rear axle) over time
///   /machine   foxglove.PoseInFrame      the true pose over time
///   /estimate  foxglove.Odometry         the localizer's pose with its covariance over time
///   /movers    foxglove.SceneUpdate      the moving machines over time
///   /boxes     foxglove.SceneUpdate      boxes appearing (entities) and going (deletions)
///   /events    foxglove.Log              the plan, replans, box events, navigation states
///                                        (waiting, yielding, ...) and the outcome
/// Times: log time = simulated time [ns] from 0 (a plan: everything at 0).
#include <cstdint>
#include <string>
#include <vector>

#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::io {

/// One plan: /map, /plan, /tf and /machine at the start pose, /events with the plan's status
/// and message (the other topics are declared, without messages). \throws InputError naming
/// `path` when it cannot be written.
void writePlanMcap(const std::string& path, const PlanningMap& site, const PlanResult& plan,
                   const Pose2& start, const Pose2& goal);

/// One simulated run of a prepared scenario (with its trace, estimates and covariances): every
/// topic. \throws InputError naming `path` when it cannot be written, or when the run has no
/// trace (a Monte Carlo run).
void writeRunMcap(const std::string& path, const Scenario& scenario, const PreparedRun& prepared,
                  const SimResult& run);

/// The Foxglove schema name and JSON Schema text of each topic (for tests and tools).
struct FoxgloveTopic {
  std::string topic, schema_name, schema;
};
std::vector<FoxgloveTopic> foxgloveTopics();

}  // namespace sitenav::io
