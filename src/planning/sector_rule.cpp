#include "planning/sector_rule.hpp"

#include <cmath>

#include "planning/lattice.hpp"
#include "sitenav/grid/block_map.hpp"

namespace sitenav {

Cell blockOfPosition(const PlanningMap& map, const Vec2& position) {
  return blockOfCell(map.grown().worldToCell(position), map.blockSize());
}

int applySectorRule(const GridMap& grown, int k, const Vec2& position, GridMap& blocks) {
  const Cell b = blockOfCell(grown.worldToCell(position), k);
  bool sector_occupied[8] = {false, false, false, false, false, false, false, false};
  for (int j = b.j * k; j < (b.j + 1) * k; ++j)
    for (int i = b.i * k; i < (b.i + 1) * k; ++i) {
      if (!grown.occupied(i, j)) continue;  // outside the map counts as occupied
      const Vec2 d = grown.cellCenter(i, j) - position;
      // Sector c covers compass direction c +- 22.5 degrees (Fig. 4b: lines centred on the
      // position).
      sector_occupied[lattice::nearestHeading(std::atan2(d.y(), d.x()))] = true;
    }
  int count = 0;
  for (int c = 0; c < 8; ++c) {
    if (!sector_occupied[c]) continue;
    ++count;
    blocks.set(b.i + lattice::kStepX[c], b.j + lattice::kStepY[c], true);  // Fig. 4c arrows
  }
  return count;
}

void buildQueryBlocks(const PlanningMap& map, const std::vector<Cell>& blocked, const Vec2& start,
                      const Vec2& goal, GridMap& out) {
  out = map.blocks();  // copy-assignment reuses out's storage
  for (const Cell& c : blocked) out.set(c, true);
  const Cell sb = blockOfPosition(map, start);
  const Cell gb = blockOfPosition(map, goal);
  // Decide both rules on the same base map, then apply, then free: the order of start and goal
  // must not matter, and a block freed for one position must not be re-occupied by the other.
  const bool start_rule = out.occupied(sb);
  const bool goal_rule = out.occupied(gb);
  if (start_rule) applySectorRule(map.grown(), map.blockSize(), start, out);
  if (goal_rule) applySectorRule(map.grown(), map.blockSize(), goal, out);
  out.set(sb, false);
  out.set(gb, false);
}

}  // namespace sitenav
