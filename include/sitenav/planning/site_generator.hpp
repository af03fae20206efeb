#pragma once
/// \file Seeded generator of construction-site maps for tests and benchmarks (issue 3 "Speed"):
/// a fenced yard divided into plots by a connected road grid, the plots holding buildings,
/// material piles, container rows and walled passages, sized for a 9 m x 2.55 m machine.
/// Deterministic: the same config gives the same map on every platform (own PRNG, no
/// std::distributions).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

class PlanningMap;

struct SiteGeneratorConfig {
  double size_m = 500.0;           ///< [m] side of the square site (the map is size_m x size_m)
  double resolution = 1.0;         ///< [m] cell side
  std::uint64_t seed = 1;          ///< every random choice follows from this
  double fence_thickness_m = 1.0;  ///< [m] the perimeter fence
  double min_passage_m = 12.0;     ///< [m] narrowest free gap the generator leaves between objects
  double plot_min_m = 45.0;        ///< [m] smallest plot side between roads
  double plot_max_m = 90.0;        ///< [m] largest plot side between roads
  double road_min_m = 14.0;        ///< [m] narrowest road between plots (>= min_passage_m)
  double road_max_m = 22.0;        ///< [m] widest road between plots
  double open_plot_share = 0.15;   ///< share of plots left empty (storage/parking areas)
};

/// Generates a site. \throws std::invalid_argument for a non-positive size or resolution, or a
/// site of more than 100 million cells.
GridMap generateSite(const SiteGeneratorConfig& config);

/// `n` start/goal pose pairs on `map`, seeded: both poses have the machine's footprint free on
/// the original map (every cell under the rectangle, VehicleParams::footprint), their own cell
/// free in the grown map, lie in the same 8-connected free region of the grown map, and are
/// min_dist..max_dist [m] apart (Euclidean). Yaws are uniform in (-pi, pi]. Returns fewer pairs
/// when the map does not allow n within a bounded number of attempts.
std::vector<std::pair<Pose2, Pose2>> generateQueries(const PlanningMap& map, std::size_t n,
                                                     double min_dist, double max_dist,
                                                     std::uint64_t seed);

/// True iff every original-map cell touched by the machine's footprint at `pose` is free.
bool footprintFree(const PlanningMap& map, const Pose2& pose);

/// The families of generated manoeuvres (held-out evaluation, docs/BENCHMARKS.md), each sized
/// for Thor (9 m x 2.55 m, R_min 4.85 m):
enum class ManoeuvreFamily {
  ParallelMove,  ///< "parallel": 4-8 m to the side, -6..6 m along, an obstacle 3-8 m ahead; target
                 ///< heading kept or turned 180 degrees; the scene at a random yaw
  Bay,           ///< "bay": from the aisle, reversing into a bay 4.8-6.5 m wide between containers
  DeadEnd,       ///< "dead_end": turning round in a closed corridor 13-17 m wide
  Yard,  ///< "yard": a generated site 250-1000 m across, a query 30 m to the site's size apart
};
const char* toString(ManoeuvreFamily f);

struct Manoeuvre {
  ManoeuvreFamily family = ManoeuvreFamily::ParallelMove;
  std::uint64_t seed = 0;
  GridMap map;  ///< 0.5 m cells (1 m for yards)
  Pose2 start, goal;
};

/// One seeded manoeuvre of `family`, deterministic in (family, seed). In the parallel, bay and
/// dead-end scenes both end poses keep the footprint at least 0.5 m from every obstacle; a
/// yard's poses are generateQueries' (footprint free, possibly closer than the planner's
/// required clearance, which the planner then reports as start / goal occupied).
Manoeuvre generateManoeuvre(ManoeuvreFamily family, std::uint64_t seed);

}  // namespace sitenav
