#pragma once
/// \file The per-site preparation shared by every query: grown grid and block map (paper
/// section II). Immutable after construction: any number of threads may plan on it at once.
#include <cstddef>
#include <memory>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

/// Default block size k [cells] (docs/PLANNING.md, "Preparation"): round(0.8 * R_min / resolution),
/// at least 1, so that a 45-degree turn per block is drivable (4 cells for Thor at 1 m).
int defaultBlockSize(const VehicleParams& vehicle, double resolution);

/// Memory limits of a site's preparation (docs/FORMATS.md, "Memory limits"), checked before
/// anything of that size is allocated.
namespace prep_limits {
/// Lattice states of one block map: 8 headings x 2 gears per block of the block map with a
/// one-block border. The lattice's search keeps kLatticeBytesPerState per state (A* node and
/// stamp), so the limit is about 537 MB of search state.
inline constexpr std::size_t kMaxLatticeStates = std::size_t{1} << 25;
inline constexpr std::size_t kLatticeBytesPerState = 16;
}  // namespace prep_limits

/// The lattice states of a width x height map at block size k (see prep_limits). \pre k >= 1
std::size_t latticeStates(int width, int height, int block_size);

class PlanningMap {
 public:
  /// Grows the obstacles (Algorithm 1) and builds the block map. \throws std::invalid_argument
  /// for an empty map or a non-positive block size / negative growth in the config, or a block
  /// size whose lattice would exceed prep_limits::kMaxLatticeStates (the message names
  /// block_size_cells and the smallest block size within the limit).
  PlanningMap(GridMap original, const VehicleParams& vehicle, const SiteConfig& config = {});

  /// The preparation of `original` (this map's size), which differs from this map's original
  /// only inside `changed`: region growing and blocks are redone only as far as the change
  /// reaches (docs/NAVIGATION.md, "Incremental re-preparation"). The result equals
  /// PlanningMap(original, vehicle, same config). \throws std::invalid_argument for another size.
  PlanningMap withChanges(GridMap original, const CellRect& changed) const;

  /// The block map of `site` at another block size, sharing its original and grown maps (the
  /// configuration space's fallbacks: one region growing and one copy of each map per site).
  /// Equals PlanningMap(site.original(), site.vehicle(), {block_size, site.growth()}).
  /// \throws std::invalid_argument for a block size < 1 or beyond the lattice limit.
  PlanningMap(const PlanningMap& site, int block_size);
  /// withChanges() for a map made by PlanningMap(site, block size): `changed_site` is
  /// site.withChanges(original, changed); its maps are shared and only this map's blocks the
  /// change reaches are redone.
  PlanningMap withChangesOf(const PlanningMap& changed_site, const CellRect& changed) const;

  const GridMap& original() const { return *original_; }  ///< the map as loaded
  const GridMap& grown() const { return *grown_; }        ///< after region growing
  /// The original map, shared (e.g. with the footprint checker).
  const std::shared_ptr<const GridMap>& sharedOriginal() const { return original_; }
  const GridMap& blocks() const { return blocks_; }  ///< block map of the grown map
  int blockSize() const { return block_size_; }      ///< k [cells]
  int growth() const { return growth_; }             ///< [cells]
  double blockLength() const { return block_size_ * original_->resolution(); }  ///< [m]
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  std::shared_ptr<const GridMap> original_;
  std::shared_ptr<const GridMap> grown_;
  GridMap blocks_;
  int block_size_ = 1;
  int growth_ = 0;
  VehicleParams vehicle_;
};

}  // namespace sitenav
