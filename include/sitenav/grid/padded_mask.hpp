#pragma once
/// \file A free-cell mask with a blocked border, the input of the exact distance fields
/// (planning/heuristic.hpp) and of the planner's axle cells (planning/axle_cells.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// A GridMap's free cells with one occupied cell of border: index (j + 1) * (width + 2) + i + 1.
struct PaddedMask {
  int width = 0;                   ///< unpadded width [cells]
  int height = 0;                  ///< unpadded height [cells]
  int stride = 2;                  ///< width + 2
  std::vector<std::uint8_t> free;  ///< 1 = free

  void assign(const GridMap& map);
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j + 1) * static_cast<std::size_t>(stride) +
           static_cast<std::size_t>(i + 1);
  }
  std::size_t size() const { return free.size(); }
};

}  // namespace sitenav
