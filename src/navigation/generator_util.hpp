#pragma once
// What the seeded scenario generators of this stage share (internal header).
#include <algorithm>
#include <cstdint>
#include <random>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav::detail {

/// Uniform numbers from a 64-bit Mersenne Twister, computed here so a seed means the same site
/// with every standard library.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ULL + 16) {}
  double operator()(double a, double b) {
    return a + (b - a) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }

 private:
  std::mt19937_64 rng_;
};

/// Marks the cells from (x0, y0) to (x1, y1) [m] occupied.
inline void fill(GridMap& map, double x0, double y0, double x1, double y1) {
  const Cell a = map.worldToCell(x0, y0), b = map.worldToCell(x1, y1);
  for (int j = std::max(0, a.j); j <= std::min(map.height() - 1, b.j); ++j)
    for (int i = std::max(0, a.i); i <= std::min(map.width() - 1, b.i); ++i) map.set(i, j, true);
}

/// The route the machine (default: Thor) would take on the static site (the default planner, a
/// 30 s budget so that the generator does not depend on the machine's load); empty when there is
/// none.
Trajectory plannedRoute(const GridMap& map, const Pose2& start, const Pose2& goal,
                        const VehicleParams& vehicle = VehicleParams{});

}  // namespace sitenav::detail
