#pragma once
/// \file The built-in construction site of `sitenav demo`: hand-designed and deterministic, in
/// the spirit of the paper's simulated site (section IV, Fig. 10 and Fig. 12): 200 m x 120 m at
/// 1 m cells, origin (0, 0).
///
/// Layout (x east, y north, metres): a fence around the site; the west yard holds the site
/// office containers (north-west), material piles (one gravel pile right on the way east) and a
/// stack of precast concrete elements; a construction fence at x = 85 splits the site, and the
/// only way east is a walled passage (x 85..125, 18 m between its walls, y 49..68); the east
/// yard holds the building under construction (walls, openings and a grid of columns), a tower
/// crane base, stacked rebar and pipes, and the open excavation pit with its spoil heap.
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// The demo site's occupancy grid (200 x 120 cells of 1 m, origin (0, 0)).
GridMap demoSite();

/// One driving job on the demo site: from `start` to the target pose `goal`.
struct DemoTask {
  Pose2 start;       ///< rear-axle pose where the machine stands
  Pose2 goal;        ///< target rear-axle pose (position and heading)
  const char* name;  ///< short identifier, used in file names (demo_plan_<name>.png)
};

/// The demo's jobs: `long_drive` — across the site from the west yard through the walled
/// passage to the excavation pit, around the gravel pile (the paper's Fig. 12 experiments);
/// `parallel_move` — 5 m to the left with the concrete stack in front, which forces reversing
/// (Fig. 13). Every start and goal footprint (VehicleParams defaults) is free with at least 3 m
/// clearance to the site's obstacles.
std::vector<DemoTask> demoTasks();

}  // namespace sitenav
