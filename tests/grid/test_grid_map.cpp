#include <gtest/gtest.h>

#include <random>

#include "sitenav/grid/block_map.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/region_growing.hpp"

namespace sitenav {
namespace {

TEST(GridMap, WorldCellRoundTripAndOutsideIsOccupied) {
  GridMap m(10, 5, 0.5, Vec2(-2.0, 1.0));
  EXPECT_EQ(m.worldToCell(-2.0, 1.0), (Cell{0, 0}));
  EXPECT_EQ(m.worldToCell(-1.01, 1.49), (Cell{1, 0}));
  const Vec2 c = m.cellCenter(3, 4);
  EXPECT_DOUBLE_EQ(c.x(), -2.0 + 3.5 * 0.5);
  EXPECT_DOUBLE_EQ(c.y(), 1.0 + 4.5 * 0.5);
  EXPECT_EQ(m.worldToCell(c), (Cell{3, 4}));
  EXPECT_FALSE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(-1, 0));
  EXPECT_TRUE(m.occupied(10, 0));
  EXPECT_TRUE(m.occupied(0, 5));
  EXPECT_TRUE(m.occupiedAt(Vec2(1e30, 0.0)));
  EXPECT_THROW(GridMap(1, 1, 0.0), std::invalid_argument);
}

TEST(RegionGrowing, EqualsAlgorithm1OnSeededRandomMaps) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 1000; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 40);
    const int h = 1 + static_cast<int>(rng() % 40);
    const double density = (rng() % 100) / 1000.0;
    GridMap m(w, h, 1.0);
    std::bernoulli_distribution occ(density);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) m.set(i, j, occ(rng));
    const int growth = trial % 7;
    ASSERT_EQ(regionGrowing(m, growth), regionGrowingReference(m, growth))
        << "trial " << trial << " growth " << growth << " size " << w << "x" << h;
  }
}

TEST(RegionGrowing, DiscIsInsideSquareAndContainsCross) {
  GridMap m(21, 21, 1.0);
  m.set(10, 10, true);
  const GridMap disc = regionGrowing(m, 3, GrowthShape::Disc);
  const GridMap square = regionGrowing(m, 3);
  EXPECT_TRUE(disc.occupied(13, 10));
  EXPECT_TRUE(disc.occupied(10, 7));
  EXPECT_FALSE(disc.occupied(13, 13));
  EXPECT_TRUE(square.occupied(13, 13));
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i)
      if (disc.occupied(i, j)) {
        EXPECT_TRUE(square.occupied(i, j));
      }
}

TEST(BlockMap, AnyOccupiedCellAndEdgeBlocks) {
  GridMap m(10, 8, 1.0);
  m.set(4, 4, true);
  const GridMap b = makeBlockMap(m, 4);
  EXPECT_EQ(b.width(), 3);
  EXPECT_EQ(b.height(), 2);
  EXPECT_DOUBLE_EQ(b.resolution(), 4.0);
  EXPECT_FALSE(b.occupied(0, 0));
  EXPECT_TRUE(b.occupied(1, 1));
  EXPECT_FALSE(b.occupied(1, 0));
  EXPECT_TRUE(b.occupied(2, 0));  // reaches beyond the map edge (columns 10, 11)
  EXPECT_EQ(blockOfCell({5, 3}, 4), (Cell{1, 0}));
  EXPECT_EQ(blockOfCell({-1, 3}, 4), (Cell{-1, 0}));
}

}  // namespace
}  // namespace sitenav
