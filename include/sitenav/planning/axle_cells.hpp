#pragma once
/// \file The map cells where the rear axle of a collision-free pose may lie: the 2-D model of
/// the free space that the hybrid search's route field runs on (its heuristic and its proof).
/// Owned by the ConfigurationSpace, prepared once per site and updated locally by withChanges.
#include <utility>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/padded_mask.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {

/// The map grown by the largest disc about the rear axle inside the footprint, as discs of g
/// cells with g res < r_in - (sqrt 2 - 1) res / 2 (a valid pose's axle is farther than r_in
/// from every obstacle square, its cell centre farther than that from every obstacle centre):
/// a cell is free when no occupied cell (the outside counts) lies in its disc. A 2-D route
/// through the free cells is necessary for any valid motion. Immutable.
class AxleCells {
 public:
  AxleCells() = default;
  /// From the checker's padded occupancy (FootprintChecker::occupancy), its map's resolution
  /// and its vehicle (r_in: the smallest of the half width, length_rear and length_front).
  explicit AxleCells(const FootprintChecker& checker);
  /// The cells of `checker` (already updated), whose map differs from this one's only inside
  /// `changed` (map cells): only the cells whose disc reaches the change are redone; the result
  /// equals AxleCells(checker). \throws std::invalid_argument for a checker of another size.
  AxleCells withChanges(const FootprintChecker& checker, const CellRect& changed) const;

  /// 1 = the axle may lie in the cell; the frame is blocked.
  const PaddedMask& mask() const { return mask_; }

 private:
  // mask_ in the padded-cell rectangle (its frame stays blocked), from `occupancy`.
  void update(const PaddedBits& occupancy, const CellRect& padded);

  PaddedMask mask_;
  std::vector<std::pair<int, int>> disc_;  // (row offset, half-width) of the disc growth
};

}  // namespace sitenav
