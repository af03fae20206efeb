#pragma once
/// \file Trivial path planning of paper Fig. 6 (docs/PLANNING.md) and the straight-line check it
/// uses.
#include <optional>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// True iff every cell the segment a-b passes through (exact grid traversal, corners touched
/// count as passed) is free in `grid`.
bool segmentFree(const GridMap& grid, const Vec2& a, const Vec2& b);

/// Fig. 6: the target lies in front of (behind) the machine within `opening_angle` [rad], its
/// heading is within the same angle of the start heading, and the straight line between the two
/// positions crosses no occupied cell of `grown`: one straight forward (backward) segment
/// [start, goal]. nullopt otherwise (also when start and goal positions coincide).
std::optional<PathSegment> trivialPath(const GridMap& grown, const Pose2& start, const Pose2& goal,
                                       double opening_angle, bool allow_backward);

}  // namespace sitenav
