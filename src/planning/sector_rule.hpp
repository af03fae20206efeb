#pragma once
/// \file The start/goal sector rule of paper Fig. 4 (docs/PLANNING.md) and the per-query block map
/// overlay it lives in. The shared PlanningMap is never modified.
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/planning_map.hpp"

namespace sitenav {

/// Sector rule for a position whose own cell is free but whose block is occupied: the block's
/// k x k patch of the grown map is split into 8 sectors of 45 degrees centred on `position`
/// (sector c covers compass direction c +- 22.5 degrees, judged by the cell centre); for every
/// sector that holds an occupied cell (cells beyond the map edge count as occupied) the
/// neighbouring block in that compass direction is marked occupied in `blocks`. Freeing the
/// position's own block is left to the caller (buildQueryBlocks), so that the rules of the start
/// and the goal do not undo each other. Returns the number of sectors found occupied.
int applySectorRule(const GridMap& grown, int k, const Vec2& position, GridMap& blocks);

/// The block map of one search, written into `out` (its storage is reused): the PlanningMap's
/// blocks, plus `blocked` blocks, then the sector rule for `start` and `goal` wherever their
/// block is occupied at that point, then both blocks marked free. Positions whose own grown cell
/// is occupied must be rejected by the caller before.
void buildQueryBlocks(const PlanningMap& map, const std::vector<Cell>& blocked, const Vec2& start,
                      const Vec2& goal, GridMap& out);

/// The block that contains a world position.
Cell blockOfPosition(const PlanningMap& map, const Vec2& position);

}  // namespace sitenav
