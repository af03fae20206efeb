#include "sitenav/planning/planning_map.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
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

std::size_t latticeStates(int width, int height, int block_size) {
  const auto blocks = [&](int n) {
    return (static_cast<std::size_t>(n) + block_size - 1) / block_size;
  };
  return (blocks(width) + 2) * (blocks(height) + 2) * 16;
}

namespace {

// Refuses a block size whose lattice would exceed the memory limit, naming the smallest that fits.
void checkLatticeLimit(const GridMap& map, int block_size, const char* what) {
  const std::size_t states = latticeStates(map.width(), map.height(), block_size);
  if (states <= prep_limits::kMaxLatticeStates) return;
  int fits = block_size;
  while (latticeStates(map.width(), map.height(), fits) > prep_limits::kMaxLatticeStates) ++fits;
  const auto mb = [](std::size_t n) {
    return std::to_string((n * prep_limits::kLatticeBytesPerState + 500000) / 1000000);
  };
  throw std::invalid_argument(
      std::string(what) + " " + std::to_string(block_size) + " on a " +
      std::to_string(map.width()) + " x " + std::to_string(map.height()) + " map gives " +
      std::to_string(states) + " lattice states (" + mb(states) +
      " MB of search state), over the limit of " + std::to_string(prep_limits::kMaxLatticeStates) +
      " (" + mb(prep_limits::kMaxLatticeStates) +
      " MB, docs/FORMATS.md \"Memory limits\"): use a block size of at least " +
      std::to_string(fits));
}

}  // namespace

PlanningMap::PlanningMap(GridMap original, const VehicleParams& vehicle, const SiteConfig& config)
    : original_(std::make_shared<const GridMap>(std::move(original))), vehicle_(vehicle) {
  if (original_->empty()) throw std::invalid_argument("PlanningMap: the map is empty");
  const double res = original_->resolution();
  block_size_ = config.block_size_cells.value_or(defaultBlockSize(vehicle, res));
  if (block_size_ < 1)
    throw std::invalid_argument("PlanningMap: block_size_cells must be >= 1, got " +
                                std::to_string(block_size_));
  checkLatticeLimit(*original_, block_size_, "block_size_cells");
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
  grown_ = std::make_shared<const GridMap>(
      regionGrowing(*original_, growth_));  // Algorithm 1 (square, O(cells))
  blocks_ = makeBlockMap(*grown_, block_size_);
}

PlanningMap::PlanningMap(const PlanningMap& site, int block_size)
    : original_(site.original_),
      grown_(site.grown_),
      block_size_(block_size),
      growth_(site.growth_),
      vehicle_(site.vehicle_) {
  if (block_size_ < 1)
    throw std::invalid_argument("PlanningMap: block_size_cells must be >= 1, got " +
                                std::to_string(block_size_));
  checkLatticeLimit(*original_, block_size_, "PlanningMap: fallback block size");
  blocks_ = makeBlockMap(*grown_, block_size_);
}

PlanningMap PlanningMap::withChanges(GridMap original, const CellRect& changed) const {
  if (original.width() != original_->width() || original.height() != original_->height() ||
      original.resolution() != original_->resolution() || original.origin() != original_->origin())
    throw std::invalid_argument(
        "PlanningMap::withChanges: the changed map has another size or frame");
  PlanningMap out = *this;
  auto changed_original = std::make_shared<const GridMap>(std::move(original));
  auto grown = std::make_shared<GridMap>(*grown_);
  const CellRect window =
      regrowRegion(*changed_original, growth_, changed, *grown);  // Algorithm 1, locally
  out.original_ = std::move(changed_original);
  out.grown_ = std::move(grown);
  updateBlockMap(*out.grown_, block_size_, window, out.blocks_);
  return out;
}

PlanningMap PlanningMap::withChangesOf(const PlanningMap& changed_site,
                                       const CellRect& changed) const {
  if (changed_site.grown_->width() != grown_->width() ||
      changed_site.grown_->height() != grown_->height() || changed_site.growth_ != growth_)
    throw std::invalid_argument("PlanningMap::withChangesOf: another site");
  PlanningMap out = *this;
  out.original_ = changed_site.original_;
  out.grown_ = changed_site.grown_;
  // The grown cells the change can reach: regrowRegion's window.
  const int g = std::min(growth_, std::max(grown_->width(), grown_->height()));
  updateBlockMap(*out.grown_, block_size_,
                 changed.grown(g).clipped(grown_->width(), grown_->height()), out.blocks_);
  return out;
}

}  // namespace sitenav
