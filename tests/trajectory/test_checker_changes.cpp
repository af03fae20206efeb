// The footprint checker updated locally after a map change (issue 16, incremental
// re-preparation) gives exactly what a checker built from scratch gives; a capped distance
// field changes no exact clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sitenav/trajectory/footprint_checker.hpp"
#include "support/random_site.hpp"

using namespace sitenav;
using sitenav::test::randomBoxChange;
using sitenav::test::randomBoxSite;

namespace {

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
  GridMap m = randomBoxSite(rng);
  for (double cap : {3.0, 12.0}) {
    FootprintChecker inc(m, v, cap);
    for (int n = 0; n < 12; ++n) {
      const CellRect changed = randomBoxChange(m, rng);
      inc = inc.withChanges(m, changed);
      const FootprintChecker scratch(m, v, cap);
      ASSERT_EQ(inc.map(), m);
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
  const GridMap m = randomBoxSite(rng);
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
