// Documented memory limits of a site's preparation (issue 28 point 3, docs/FORMATS.md "Memory
// limits"): a block size whose lattice would exceed the limit is refused before the map is
// grown, naming the option and a block size that fits; the limit itself is allowed.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "sitenav/planning/configuration_space.hpp"
#include "sitenav/planning/planning_map.hpp"

using namespace sitenav;

namespace {

std::string refusal(const GridMap& map, int block) {
  try {
    SiteConfig c;
    c.block_size_cells = block;
    c.growth_cells = 2;
    auto pm = std::make_shared<const PlanningMap>(map, VehicleParams{}, c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(MemoryLimits, LatticeStatesCountTheBorderedBlockMap) {
  EXPECT_EQ(latticeStates(10, 7, 1), std::size_t{12 * 9 * 16});
  EXPECT_EQ(latticeStates(10, 7, 4), std::size_t{(3 + 2) * (2 + 2) * 16});
}

TEST(MemoryLimits, ABlockSizeBeyondTheLimitIsRefusedNamingTheOption) {
  const GridMap map(2000, 2000, 0.05);  // 100 m x 100 m at 0.05 m
  const std::string own = refusal(map, 1);
  EXPECT_NE(own.find("block_size_cells 1 on a 2000 x 2000 map gives 64128064 lattice states"),
            std::string::npos)
      << own;
  EXPECT_NE(own.find("use a block size of at least 2"), std::string::npos) << own;
  EXPECT_EQ(refusal(map, 2), "");
}

TEST(MemoryLimits, AFinerFallbackBeyondTheLimitIsNotBuilt) {
  // Block size 2 fits, its finer fallback (2 / 2 = 1) does not: the site is prepared without it.
  const GridMap map(2000, 2000, 0.05);
  SiteConfig c;
  c.block_size_cells = 2;
  c.growth_cells = 2;
  auto pm = std::make_shared<const PlanningMap>(map, VehicleParams{}, c);
  const ConfigurationSpace beyond(pm, {2}, {});
  EXPECT_TRUE(beyond.fallbacks().empty());
  SiteConfig c4 = c;
  c4.block_size_cells = 4;
  const ConfigurationSpace within(std::make_shared<const PlanningMap>(map, VehicleParams{}, c4),
                                  {2}, {});
  ASSERT_EQ(within.fallbacks().size(), 1u);
  EXPECT_EQ(within.fallbacks()[0]->blockSize(), 2);
}

TEST(MemoryLimits, TheLimitItselfIsAllowed) {
  // (w + 2) (h + 2) 16 = 2^25 exactly: 2046 x 1022 blocks of one cell.
  const GridMap map(2046, 1022, 0.05);
  ASSERT_EQ(latticeStates(2046, 1022, 1), prep_limits::kMaxLatticeStates);
  EXPECT_EQ(refusal(map, 1), "");
  const GridMap over(2047, 1022, 0.05);
  EXPECT_NE(refusal(over, 1), "");
}
