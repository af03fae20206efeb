#pragma once
/// \file Region growing of obstacles (paper section II, Algorithm 1).
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// Shape of the grown region around each obstacle cell.
enum class GrowthShape {
  Square,  ///< Algorithm 1: `growth` rounds of 8-neighbour dilation (Chebyshev distance)
  Disc,    ///< Euclidean: cells whose centre lies within `growth` cells of an obstacle's centre
};

/// Region growing: a cell becomes occupied iff an original obstacle lies within distance
/// `growth` (in cells). The Square shape is identical to `growth` iterations of Algorithm 1 and
/// runs in O(cells) whatever the growth (separable running max). Outside cells are not obstacles
/// here: growing only spreads the map's own occupied cells. \pre growth >= 0
GridMap regionGrowing(const GridMap& map, int growth, GrowthShape shape = GrowthShape::Square);

/// Incremental region growing: `grown` is regionGrowing(old original, growth, shape) and the
/// original changed only inside `changed`; rewrites the cells of `grown` the change can reach
/// (`changed` grown by `growth`, clipped to the map) from `original` so that `grown` equals
/// regionGrowing(original, growth, shape) again, in O(size of that window). Returns the window.
/// \throws std::invalid_argument for a negative growth or maps of different sizes.
CellRect regrowRegion(const GridMap& original, int growth, const CellRect& changed, GridMap& grown,
                      GrowthShape shape = GrowthShape::Square);

/// The literal Algorithm 1 (O(cells * growth)); the reference the fast version is tested against.
GridMap regionGrowingReference(const GridMap& map, int growth);

/// Default growth for a machine (docs/PLANNING.md): ceil((width / 2 + safety margin) / resolution).
int defaultGrowth(double vehicle_width, double safety_margin, double resolution);

}  // namespace sitenav
