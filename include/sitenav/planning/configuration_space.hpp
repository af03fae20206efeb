#pragma once
/// \file The prepared site as the planner's searches see it (issue 25): one object per site that
/// owns the grown map and the block map (PlanningMap), the fallback block maps of the
/// strategies, the obstacle bit rows and the distance field of the original map
/// (grid/ObstacleField: the footprint checker only reads them), the axle cells of the hybrid
/// search's route field and the 2-D reachability proof, all updated together by withChanges.
/// Immutable: any number of planners and threads share one.
#include <memory>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/obstacle_field.hpp"
#include "sitenav/planning/axle_cells.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {

class ConfigurationSpace {
 public:
  /// `finer_divisors`, `coarser_increments`: the fallback block maps (the site's block size
  /// divided by each divisor > 1, and plus each increment > 0; TrajectoryConfig's
  /// fallback_block_divisors and fallback_block_increments). `checker`: the checker of
  /// map->original() (e.g. one with a finite field cap, for withChanges); null: one is built.
  /// `axle`: the axle cells of that map and vehicle (spaces that share them); null: built from
  /// the checker. \throws std::invalid_argument for a null map, or a checker or axle cells of
  /// another size.
  ConfigurationSpace(std::shared_ptr<const PlanningMap> map, const std::vector<int>& finer_divisors,
                     const std::vector<int>& coarser_increments,
                     std::shared_ptr<const FootprintChecker> checker = nullptr,
                     std::shared_ptr<const AxleCells> axle = nullptr);

  /// The space of the same site after its original map changed inside `changed` (cells): every
  /// part redone only as far as the change reaches (docs/NAVIGATION.md, "Incremental
  /// re-preparation"). `checker`, `axle`: the checker and the axle cells of `original`, already
  /// updated (spaces that share them; null: this space's are updated). \throws
  /// std::invalid_argument for a map of another size or frame.
  ConfigurationSpace withChanges(const GridMap& original, const CellRect& changed,
                                 std::shared_ptr<const FootprintChecker> checker = nullptr,
                                 std::shared_ptr<const AxleCells> axle = nullptr) const;

  const PlanningMap& map() const { return *map_; }
  const std::shared_ptr<const PlanningMap>& mapPtr() const { return map_; }
  /// The fallback block maps: the finer ones first, then the coarser ones.
  const std::vector<std::shared_ptr<const PlanningMap>>& fallbacks() const { return fallbacks_; }
  /// The obstacle bit rows and the exact distance field of the original map (shared with the
  /// checker, which reads them).
  const ObstacleField& obstacles() const { return *checker_->obstacles(); }
  const FootprintChecker& checker() const { return *checker_; }
  const std::shared_ptr<const FootprintChecker>& checkerPtr() const { return checker_; }
  /// Where the rear axle of a clear pose may lie (the hybrid search's route field).
  const AxleCells& axleCells() const { return *axle_; }
  const std::shared_ptr<const AxleCells>& axleCellsPtr() const { return axle_; }

  /// The 2-D reachability proof: false only when no motion of the machine from `start` to
  /// `goal` (any curvature, any gear) can keep the footprint's clearance above `clearance` [m]
  /// all the way. Along such a motion the footprint's centre keeps more than min(length,
  /// width) / 2 + clearance from every obstacle, so it stays in one 8-connected set of cells
  /// where that may hold (a cell is ruled out when all its points are that close to one
  /// obstacle cell): flood fills from both ends, a step each in turn, one exhausted without
  /// meeting the other, prove there is no path. True = not disproved.
  bool mayConnect(const Pose2& start, const Pose2& goal, double clearance) const;

 private:
  std::shared_ptr<const PlanningMap> map_;
  std::vector<std::shared_ptr<const PlanningMap>> fallbacks_;
  std::shared_ptr<const FootprintChecker> checker_;
  std::shared_ptr<const AxleCells> axle_;
};

}  // namespace sitenav
