#pragma once
/// \file Generated crossing scenarios (issue 24, docs/NAVIGATION.md "Evaluation among moving
/// machines"): a fenced yard with one or two truck lanes running from wall to wall, so that the
/// machine's route must cross them (there is no way round), the machine's start and target at
/// least 4 m outside every lane. Seeded: the same family and seed give the same site.
#include <cstdint>
#include <optional>
#include <string>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/navigation/live_scenarios.hpp"

namespace sitenav {

enum class CrossingFamily {
  Shuttle,      ///< one truck shuttling back and forth on a straight lane
  Pair,         ///< two trucks on one lane, at different phases and speeds
  Corner,       ///< a truck shuttling on an L-shaped lane: it turns a corner (wall to wall)
  ParkedStart,  ///< a truck parked on the lane starts after a while (then shuttles or parks)
  TwoLanes,     ///< two lanes, a shuttling truck on each: the route crosses both
  Fast,         ///< one truck shuttling at 4-5 m/s
};
/// "shuttle" | "pair" | "corner" | "parked_start" | "two_lanes" | "fast".
const char* toString(CrossingFamily f);
std::optional<CrossingFamily> crossingFamilyFromString(const std::string& s);

/// The machine and the cell size the site is drawn for: the yard, its lanes and trucks are the
/// same in metres for every machine and cell size; the start and target keep the machine's
/// footprint >= 4 m outside every lane, and the route is planned for it.
struct CrossingSiteOptions {
  VehicleParams vehicle{};    ///< default: Thor
  double resolution_m = 1.0;  ///< [m] cell size
};

/// The site with its lanes' movers (Mover::plan_known false; the caller may publish the plans).
/// path_exists: a route on the static site exists (the movers leave gaps long enough for the
/// machine to cross: 30 s for Thor, longer for a longer or slower machine).
LiveScenario generateCrossingScenario(CrossingFamily family, std::uint64_t seed,
                                      const CrossingSiteOptions& options = {});

}  // namespace sitenav
