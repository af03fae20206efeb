#pragma once
/// \file The per-site preparation shared by every query: grown grid and block map (paper
/// section II). Immutable after construction: any number of threads may plan on it at once.
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

/// Default block size k [cells] (docs/PLANNING.md, "Preparation"): round(0.8 * R_min / resolution),
/// at least 1, so that a 45-degree turn per block is drivable (4 cells for Thor at 1 m).
int defaultBlockSize(const VehicleParams& vehicle, double resolution);

class PlanningMap {
 public:
  /// Grows the obstacles (Algorithm 1) and builds the block map. \throws std::invalid_argument
  /// for an empty map or a non-positive block size / negative growth in the config.
  PlanningMap(GridMap original, const VehicleParams& vehicle, const SiteConfig& config = {});

  /// The preparation of `original` (this map's size), which differs from this map's original
  /// only inside `changed`: region growing and blocks are redone only as far as the change
  /// reaches (docs/NAVIGATION.md, "Incremental re-preparation"). The result equals
  /// PlanningMap(original, vehicle, same config). \throws std::invalid_argument for another size.
  PlanningMap withChanges(GridMap original, const CellRect& changed) const;

  const GridMap& original() const { return original_; }  ///< the map as loaded
  const GridMap& grown() const { return grown_; }        ///< after region growing
  const GridMap& blocks() const { return blocks_; }      ///< block map of the grown map
  int blockSize() const { return block_size_; }          ///< k [cells]
  int growth() const { return growth_; }                 ///< [cells]
  double blockLength() const { return block_size_ * original_.resolution(); }  ///< [m]
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  GridMap original_;
  GridMap grown_;
  GridMap blocks_;
  int block_size_ = 1;
  int growth_ = 0;
  VehicleParams vehicle_;
};

}  // namespace sitenav
