// Incremental region growing and block maps (issue 16): after random local changes the
// locally redone maps equal the maps made from scratch.
#include <gtest/gtest.h>

#include <random>

#include "sitenav/grid/block_map.hpp"
#include "sitenav/grid/region_growing.hpp"

using namespace sitenav;

namespace {

GridMap randomMap(std::mt19937& rng, int w, int h) {
  GridMap m(w, h, 0.5);
  std::bernoulli_distribution occ(0.04);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.set(i, j, occ(rng));
  return m;
}

// Sets or clears a random rectangle (partly outside the map at times); returns the changed cells.
CellRect changeRandomRect(std::mt19937& rng, GridMap& m) {
  std::uniform_int_distribution<int> x(-5, m.width() + 4), y(-5, m.height() + 4), size(0, 12);
  std::bernoulli_distribution add(0.6);
  const int i0 = x(rng), j0 = y(rng), i1 = i0 + size(rng), j1 = j0 + size(rng);
  const bool a = add(rng);
  CellRect r;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (m.inside(i, j)) {
        m.set(i, j, a);
        r.include(Cell{i, j});
      }
  return r;
}

}  // namespace

TEST(CellRect, IncludeGrowClip) {
  CellRect r;
  EXPECT_TRUE(r.empty());
  EXPECT_TRUE(r.grown(3).empty());
  r.include({4, 5});
  r.include({2, 9});
  EXPECT_EQ(r, (CellRect{2, 5, 4, 9}));
  EXPECT_EQ(r.grown(2), (CellRect{0, 3, 6, 11}));
  EXPECT_EQ(r.grown(3).clipped(5, 10), (CellRect{0, 2, 4, 9}));
  EXPECT_TRUE((CellRect{-4, -4, -1, -1}).clipped(5, 5).empty());
}

TEST(IncrementalGrowing, EqualsFromScratchAfterRandomChanges) {
  std::mt19937 rng(1601);
  for (GrowthShape shape : {GrowthShape::Square, GrowthShape::Disc}) {
    for (int growth : {0, 1, 3, 7}) {
      GridMap m = randomMap(rng, 57, 43);
      GridMap grown = regionGrowing(m, growth, shape);
      for (int k = 0; k < 25; ++k) {
        const CellRect changed = changeRandomRect(rng, m);
        const CellRect window = regrowRegion(m, growth, changed, grown, shape);
        ASSERT_EQ(grown, regionGrowing(m, growth, shape)) << "growth " << growth << " change " << k;
        if (!changed.empty())
          EXPECT_EQ(window, changed.grown(growth).clipped(m.width(), m.height()));
      }
    }
  }
}

TEST(IncrementalGrowing, RejectsBadInput) {
  GridMap m(10, 10, 1.0), other(11, 10, 1.0);
  EXPECT_THROW(regrowRegion(m, -1, CellRect{0, 0, 1, 1}, m), std::invalid_argument);
  EXPECT_THROW(regrowRegion(m, 2, CellRect{0, 0, 1, 1}, other), std::invalid_argument);
  GridMap b = makeBlockMap(m, 4);
  EXPECT_THROW(updateBlockMap(m, 3, CellRect{0, 0, 1, 1}, b), std::invalid_argument);
  EXPECT_THROW(updateBlockMap(m, 0, CellRect{0, 0, 1, 1}, b), std::invalid_argument);
}

TEST(IncrementalBlockMap, EqualsFromScratchAfterRandomChanges) {
  std::mt19937 rng(1602);
  for (int k : {1, 3, 4, 8}) {
    GridMap m = randomMap(rng, 61, 38);  // not a multiple of k: edge blocks hold outside cells
    GridMap blocks = makeBlockMap(m, k);
    for (int n = 0; n < 25; ++n) {
      const CellRect changed = changeRandomRect(rng, m);
      updateBlockMap(m, k, changed, blocks);
      ASSERT_EQ(blocks, makeBlockMap(m, k)) << "k " << k << " change " << n;
    }
  }
}
