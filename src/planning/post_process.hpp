#pragma once
/// \file Post-processing of the lattice path (paper Fig. 7).
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/lattice_planner.hpp"

namespace sitenav {

/// Indices of the states kept by the straight-run simplification (Fig. 7): the first and last
/// state, and every state where the heading or the gear of the next motion differs from the
/// motion that reached it.
std::vector<std::size_t> simplifyStraightRuns(const std::vector<LatticeState>& states);

/// Turns a raw lattice path (states[0] = start with gear 0, states.back() = alternate goal) into
/// segments: straight runs simplified; split wherever the gear changes (the state at a change
/// ends one segment and starts the next); block centres of `blocks` and heading angles as world
/// poses; the first pose replaced by the actual `start`; the exact `target` appended to the last
/// segment; the last pose of each segment given the orientation of the next segment's first
/// pose. `arrival` is the gear of the final approach (used when the path has a single state).
std::vector<PathSegment> postProcess(const std::vector<LatticeState>& states, const GridMap& blocks,
                                     const Pose2& start, const Pose2& target, Gear arrival);

}  // namespace sitenav
