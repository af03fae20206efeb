#pragma once
/// \file The planner's output path: segments of world poses, split where the gear changes
/// (docs/PLANNING.md). This is the trajectory stage's input.
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// One drive in a single gear: the first waypoint is where it starts, the last where it stops.
struct PathSegment {
  Gear direction = Gear::Forward;  ///< driving direction of the whole segment
  std::vector<Pose2> waypoints;    ///< world poses; yaw = machine heading (also when reversing)
};

}  // namespace sitenav
