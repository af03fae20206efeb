#pragma once
/// \file Shared test helpers for the incremental re-preparation tests (issue 16): a random site
/// of boxes and a random change of it.
#include <random>

#include "sitenav/grid/grid_map.hpp"

namespace sitenav::test {

/// A 160 x 120 map of 0.5 m cells with 40 boxes of 1 to 10 cells a side.
inline GridMap randomBoxSite(std::mt19937& rng) {
  GridMap m(160, 120, 0.5);
  std::uniform_int_distribution<int> x(0, 159), y(0, 119), len(1, 10);
  for (int k = 0; k < 40; ++k) {
    const int i = x(rng), j = y(rng), a = len(rng), b = len(rng);
    for (int jj = j; jj < j + b; ++jj)
      for (int ii = i; ii < i + a; ++ii) m.set(ii, jj, true);
  }
  return m;
}

/// Sets (60 %) or clears a rectangle of up to 25 x 25 cells of `m`, partly outside it at times;
/// returns the changed cells.
inline CellRect randomBoxChange(GridMap& m, std::mt19937& rng) {
  std::uniform_int_distribution<int> x(-3, m.width() - 1), y(-3, m.height() - 1), len(0, 24);
  const int i0 = x(rng), j0 = y(rng), i1 = i0 + len(rng), j1 = j0 + len(rng);
  const bool a = std::bernoulli_distribution(0.6)(rng);
  CellRect changed;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (m.inside(i, j)) {
        m.set(i, j, a);
        changed.include(Cell{i, j});
      }
  return changed;
}

}  // namespace sitenav::test
