#pragma once
/// \file Generated changing-site scenarios (issue 16, docs/EXPERIMENTS.md "Changing sites"):
/// a yard split by a wall with passages, the machine driving from the left to the right, and
/// per family what changes while it drives. Seeded: the same family and seed give the same site.
#include <cstdint>
#include <optional>
#include <string>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/navigation/site_changes.hpp"

namespace sitenav {

enum class LiveFamily {
  PileOnRoute,     ///< a pile dropped on the route ahead; the way round stays open
  ClosedDetour,    ///< the passage the route takes is fenced off; another passage is open
  ClosedNoDetour,  ///< the only passage is fenced off for good: no path (blocked)
  ClosedReopened,  ///< the only passage is fenced off, then opened again
  MoverCrossing,   ///< a dumper crosses the route (back and forth)
  MoverAlong,      ///< a slower dumper drives ahead along the route, then turns off it
};
/// "pile_on_route" | "closed_detour" | "closed_no_detour" | "closed_reopened" | "mover_crossing" |
/// "mover_along".
const char* toString(LiveFamily f);
std::optional<LiveFamily> liveFamilyFromString(const std::string& s);

struct LiveScenario {
  GridMap map;  ///< the original site
  Pose2 start, goal;
  SiteDynamics dynamics;
  bool path_exists = true;  ///< a path exists at some time (false: the run must end blocked)
};

LiveScenario generateLiveScenario(LiveFamily family, std::uint64_t seed);

}  // namespace sitenav
