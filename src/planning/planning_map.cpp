#include "sitenav/planning/planning_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "sitenav/grid/block_map.hpp"
#include "sitenav/grid/region_growing.hpp"

namespace sitenav {

int defaultBlockSize(const VehicleParams& vehicle, double resolution) {
  // Paper section II: a 45-degree turn per block must be drivable. The turn's chord spans about
  // 0.77 R_min (2 R sin 22.5 deg), so k = round(0.8 R_min / res): 4 cells for Thor at 1 m.
  const double k = std::round(0.8 * vehicle.minTurningRadius() / resolution);
  return std::isfinite(k) && k >= 1.0 ? static_cast<int>(k) : 1;
}

PlanningMap::PlanningMap(GridMap original, const VehicleParams& vehicle, const SiteConfig& config)
    : original_(std::move(original)), vehicle_(vehicle) {
  if (original_.empty()) throw std::invalid_argument("PlanningMap: the map is empty");
  const double res = original_.resolution();
  block_size_ = config.block_size_cells.value_or(defaultBlockSize(vehicle, res));
  if (block_size_ < 1)
    throw std::invalid_argument("PlanningMap: block_size_cells must be >= 1, got " +
                                std::to_string(block_size_));
  if (config.growth_cells) {
    growth_ = *config.growth_cells;
  } else {
    const double margin = config.safetyMargin(vehicle);
    if (!(margin >= 0.0) || !std::isfinite(margin))
      throw std::invalid_argument("PlanningMap: safety_margin must be finite and >= 0");
    growth_ = defaultGrowth(vehicle.width, margin, res);
  }
  if (growth_ < 0)
    throw std::invalid_argument("PlanningMap: growth_cells must be >= 0, got " +
                                std::to_string(growth_));
  grown_ = regionGrowing(original_, growth_);  // Algorithm 1 (square, O(cells))
  blocks_ = makeBlockMap(grown_, block_size_);
}

PlanningMap PlanningMap::withChanges(GridMap original, const CellRect& changed) const {
  if (original.width() != original_.width() || original.height() != original_.height() ||
      original.resolution() != original_.resolution() || original.origin() != original_.origin())
    throw std::invalid_argument(
        "PlanningMap::withChanges: the changed map has another size or frame");
  PlanningMap out = *this;
  out.original_ = std::move(original);
  const CellRect grown =
      regrowRegion(out.original_, growth_, changed, out.grown_);  // Algorithm 1, locally
  updateBlockMap(out.grown_, block_size_, grown, out.blocks_);
  return out;
}

}  // namespace sitenav
