#pragma once
/// \file Coarse block map (paper section II, after Harabor/Botea's block map [12]).
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// k x k cells -> one block; a block is occupied iff any of its cells is occupied (cells beyond
/// the map edge count as occupied). The result is a GridMap with resolution k * res and the same
/// origin, so every grid algorithm (route search, drawing) works on it unchanged. \pre k >= 1
GridMap makeBlockMap(const GridMap& grid, int k);

/// Incremental block map: `blocks` is makeBlockMap(old grid, k) and the grid changed only inside
/// `cells`; recomputes the blocks that hold those cells, so that `blocks` equals
/// makeBlockMap(grid, k) again. \throws std::invalid_argument for k < 1 or a block map of
/// another size.
void updateBlockMap(const GridMap& grid, int k, const CellRect& cells, GridMap& blocks);

/// The block that contains a fine cell.
inline Cell blockOfCell(Cell c, int k) {
  auto fdiv = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  return {fdiv(c.i, k), fdiv(c.j, k)};
}

}  // namespace sitenav
