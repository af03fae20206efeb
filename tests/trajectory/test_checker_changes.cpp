// The footprint checker updated locally after a map change (issue 16, incremental
// re-preparation) gives exactly what a checker built from scratch gives; a capped distance
// field changes no exact clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sitenav/trajectory/footprint_checker.hpp"

using namespace sitenav;

namespace {

GridMap site(std::mt19937& rng) {
  GridMap m(160, 120, 0.5);
  std::uniform_int_distribution<int> x(0, 159), y(0, 119), len(1, 10);
  for (int k = 0; k < 40; ++k) {
    const int i = x(rng), j = y(rng), a = len(rng), b = len(rng);
    for (int jj = j; jj < j + b; ++jj)
      for (int ii = i; ii < i + a; ++ii) m.set(ii, jj, true);
  }
  return m;
}

std::vector<Pose2> randomPoses(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> x(-5.0, 85.0), y(-5.0, 65.0), yaw(-M_PI, M_PI);
  std::vector<Pose2> out;
  for (int k = 0; k < n; ++k) out.push_back({x(rng), y(rng), yaw(rng)});
  return out;
}

}  // namespace

TEST(CheckerChanges, LocalUpdateEqualsFromScratch) {
  std::mt19937 rng(1603);
  const VehicleParams v;
  GridMap m = site(rng);
  for (double cap : {3.0, 12.0}) {
    FootprintChecker inc(m, v, cap);
    std::uniform_int_distribution<int> x(-3, 159), y(-3, 119), len(0, 24);
    std::bernoulli_distribution add(0.6);
    for (int n = 0; n < 12; ++n) {
      CellRect changed;
      const int i0 = x(rng), j0 = y(rng), i1 = i0 + len(rng), j1 = j0 + len(rng);
      const bool a = add(rng);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          if (m.inside(i, j)) {
            m.set(i, j, a);
            changed.include(Cell{i, j});
          }
      inc = inc.withChanges(m, changed);
      const FootprintChecker scratch(m, v, cap);
      ASSERT_EQ(inc.map(), m);
      ASSERT_EQ(inc.axleCells().free, scratch.axleCells().free) << "cap " << cap << " change " << n;
      for (const Pose2& p : randomPoses(rng, 300)) {
        ASSERT_EQ(inc.clearanceLowerBound(p), scratch.clearanceLowerBound(p))
            << "cap " << cap << " change " << n;
        ASSERT_EQ(inc.clearance(p, 4.0), scratch.clearance(p, 4.0));
      }
    }
  }
}

TEST(CheckerChanges, CappedFieldIsALowerBoundAndChangesNoExactClearance) {
  std::mt19937 rng(1604);
  const VehicleParams v;
  const GridMap m = site(rng);
  const FootprintChecker exact(m, v), capped(m, v, 2.0);
  EXPECT_TRUE(std::isinf(exact.fieldCap()));
  EXPECT_EQ(capped.fieldCap(), 2.0);
  int bounded_lower = 0;
  for (const Pose2& p : randomPoses(rng, 500)) {
    const double c = exact.clearance(p, 6.0);
    // Exact below the cap of the call; at or above it both are lower bounds >= 6.
    EXPECT_EQ(std::min(capped.clearance(p, 6.0), 6.0), std::min(c, 6.0));
    EXPECT_LE(capped.clearanceLowerBound(p), exact.clearanceLowerBound(p));
    EXPECT_LE(capped.clearanceLowerBound(p),
              std::max(c, 0.0) + 1e-9);  // (no depth bound in a contact)
    bounded_lower += capped.clearanceLowerBound(p) < exact.clearanceLowerBound(p);
  }
  EXPECT_GT(bounded_lower, 0);  // the cap did bite somewhere
}

TEST(CheckerChanges, RejectsBadInput) {
  const VehicleParams v;
  const GridMap m(20, 20, 1.0);
  EXPECT_THROW(FootprintChecker(m, v, 0.0), std::invalid_argument);
  EXPECT_THROW(FootprintChecker(m, v, -1.0), std::invalid_argument);
  const FootprintChecker c(m, v, 5.0);
  EXPECT_THROW(c.withChanges(GridMap(21, 20, 1.0), CellRect{0, 0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(c.withChanges(GridMap(20, 20, 0.5), CellRect{0, 0, 1, 1}), std::invalid_argument);
}
