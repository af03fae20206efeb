#include "sitenav/grid/block_map.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace sitenav {

GridMap makeBlockMap(const GridMap& grid, int k) {
  if (k < 1) throw std::invalid_argument("makeBlockMap: block size must be >= 1");
  const int bw = (grid.width() + k - 1) / k;
  const int bh = (grid.height() + k - 1) / k;
  GridMap blocks(bw, bh, grid.resolution() * k, grid.origin());
  auto& out = blocks.mutableData();
  const auto& in = grid.data();
  const int w = grid.width();
  for (int j = 0; j < grid.height(); ++j) {
    const std::uint8_t* row = &in[grid.index(0, j)];
    std::uint8_t* brow = &out[blocks.index(0, j / k)];
    for (int bi = 0, i0 = 0; bi < bw; ++bi, i0 += k) {  // a block is occupied by any of its cells
      const int i1 = std::min(i0 + k, w);
      std::uint8_t any = 0;
      for (int i = i0; i < i1; ++i) any |= row[i];
      if (any != 0) brow[bi] = 1;
    }
  }
  // Blocks that reach beyond the map edge hold outside (occupied) cells.
  if (grid.width() % k != 0)
    for (int bj = 0; bj < bh; ++bj) blocks.set(bw - 1, bj, true);
  if (grid.height() % k != 0)
    for (int bi = 0; bi < bw; ++bi) blocks.set(bi, bh - 1, true);
  return blocks;
}

void updateBlockMap(const GridMap& grid, int k, const CellRect& cells, GridMap& blocks) {
  if (k < 1) throw std::invalid_argument("updateBlockMap: block size must be >= 1");
  if (blocks.width() != (grid.width() + k - 1) / k ||
      blocks.height() != (grid.height() + k - 1) / k)
    throw std::invalid_argument("updateBlockMap: the block map does not fit the grid");
  const CellRect c = cells.clipped(grid.width(), grid.height());
  if (c.empty()) return;
  for (int bj = c.j0 / k; bj <= c.j1 / k; ++bj)
    for (int bi = c.i0 / k; bi <= c.i1 / k; ++bi) {
      bool occ = false;  // cells beyond the map edge count as occupied (grid.occupied)
      for (int j = bj * k; j < (bj + 1) * k && !occ; ++j)
        for (int i = bi * k; i < (bi + 1) * k && !occ; ++i) occ = grid.occupied(i, j);
      blocks.set(bi, bj, occ);
    }
}

}  // namespace sitenav
