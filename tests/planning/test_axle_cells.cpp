// The axle cells (planning/axle_cells.hpp): the disc growth by definition, and updated
// locally after a map change (issue 16, incremental re-preparation) exactly as built from scratch,
// alone and inside the configuration space.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include "sitenav/planning/axle_cells.hpp"
#include "sitenav/planning/configuration_space.hpp"
#include "support/random_site.hpp"

using namespace sitenav;
using sitenav::test::randomBoxChange;
using sitenav::test::randomBoxSite;

// The axle cells (the hybrid search's 2-D route mask) against their definition, tested cell by
// cell: free where no occupied cell (the outside counts) lies within the disc of g cells, g res
// < r_in - 0.2072 res, and never blocking a cell that holds the axle of a clear pose. Fine cells
// make discs wider than a 64-bit word.
TEST(AxleCells, AreTheDiscGrowth) {
  std::mt19937 rng(23);
  const VehicleParams v;
  const double r_in = std::min({0.5 * v.width, v.length_rear, v.length_front});
  for (double res : {1.0, 0.5, 0.1, 0.015}) {
    const int n = res < 0.05 ? 300 : 90;
    GridMap m(n, n - 7, res, Vec2(1.0, -2.0));
    std::bernoulli_distribution occ(res >= 0.5 ? 0.02 : res >= 0.1 ? 0.001 : 2e-5);
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) m.set(i, j, occ(rng));
    const FootprintChecker fc(m, v);
    const AxleCells cells(fc);
    const PaddedMask& axle = cells.mask();
    ASSERT_EQ(axle.width, m.width());
    ASSERT_EQ(axle.height, m.height());
    const int g = std::max(0, static_cast<int>(std::ceil((r_in - 0.2072 * res) / res)) - 1);
    int free = 0;
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) {
        if (res < 0.05 && (i + 3 * j) % 13 != 0) continue;  // a sample: these discs are large
        bool clear = true;
        for (int dy = -g; dy <= g && clear; ++dy)
          for (int dx = -g; dx <= g && clear; ++dx)
            if (dx * dx + dy * dy <= g * g && m.occupied(i + dx, j + dy)) clear = false;
        ASSERT_EQ(axle.free[axle.index(i, j)], clear ? 1 : 0) << res << " " << i << " " << j;
        free += clear;
      }
    EXPECT_GT(free, 0) << res;
    std::uniform_real_distribution<double> ux(1.0, 1.0 + n * res), uy(-2.0, -2.0 + (n - 7) * res),
        uyaw(-kPi, kPi);
    for (int q = 0; q < 2000; ++q) {
      const Pose2 p{ux(rng), uy(rng), uyaw(rng)};
      if (fc.clearance(p, 0.1) <= 0.0) continue;
      const Cell c = m.worldToCell(p.position());
      EXPECT_EQ(axle.free[axle.index(c.i, c.j)], 1) << res << " " << p.x << " " << p.y;
    }
  }
}

TEST(AxleCells, LocalUpdateEqualsFromScratch) {
  std::mt19937 rng(1603);
  const VehicleParams v;
  GridMap m = randomBoxSite(rng);
  for (double cap : {3.0, 12.0, std::numeric_limits<double>::infinity()}) {
    FootprintChecker fc(m, v, cap);
    AxleCells inc(fc);
    for (int n = 0; n < 12; ++n) {
      const CellRect changed = randomBoxChange(m, rng);
      fc = fc.withChanges(m, changed);
      inc = inc.withChanges(fc, changed);
      ASSERT_EQ(inc.mask().free, AxleCells(FootprintChecker(m, v)).mask().free)
          << "cap " << cap << " change " << n;
    }
  }
}

TEST(AxleCells, ConfigurationSpaceUpdatesThem) {
  std::mt19937 rng(1605);
  const VehicleParams v;
  GridMap m = randomBoxSite(rng);
  auto checker = std::make_shared<const FootprintChecker>(m, v, 4.0);
  ConfigurationSpace space(std::make_shared<const PlanningMap>(m, v), {}, {}, checker);
  // Shared axle cells are taken as they are (another space's, of the same map).
  const ConfigurationSpace twin(space.mapPtr(), {}, {}, checker, space.axleCellsPtr());
  EXPECT_EQ(twin.axleCellsPtr(), space.axleCellsPtr());
  for (int n = 0; n < 6; ++n) {
    const CellRect changed = randomBoxChange(m, rng);
    space = space.withChanges(m, changed);
    ASSERT_EQ(space.axleCells().mask().free, AxleCells(FootprintChecker(m, v)).mask().free) << n;
  }
  const GridMap other(40, 30, 0.5);
  EXPECT_THROW(AxleCells(*checker).withChanges(FootprintChecker(other, v), CellRect{0, 0, 1, 1}),
               std::invalid_argument);
  EXPECT_THROW(ConfigurationSpace(std::make_shared<const PlanningMap>(other, v), {}, {}, nullptr,
                                  space.axleCellsPtr()),
               std::invalid_argument);
}
