// Issue 15 "Any machine": every ROS map_server map of ../shared/data/ros_maps plans with
// vehicles/small_robot.yaml alone (its own safety margin, no planner config), for seeded
// start/goal pairs a 0.5 m robot can drive. Skips cleanly without the data.
#include <gtest/gtest.h>

#include <filesystem>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

class SmallRobotMap : public ::testing::TestWithParam<const char*> {};

TEST_P(SmallRobotMap, PlansWithTheVehicleFileAlone) {
  const auto dir = test::dataDir();
  const auto path = dir / "ros_maps" / (std::string(GetParam()) + ".yaml");
  if (dir.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const VehicleParams robot =
      loadVehicleFile((test::sourceDir() / "vehicles" / "small_robot.yaml").string());
  // Planning, not the deadline, is tested: a sanitizer build is 5-10x slower than the 1 s
  // default was made for.
  PlannerConfig config;
  config.time_budget_s = 30.0;
  const Planner planner(loadMap(path.string()), robot, config);  // the robot's margins apply
  EXPECT_DOUBLE_EQ(planner.requiredClearance(), 0.05);
  const PlanningMap* map = &planner.map();
  // Pairs 1-8 m apart whose footprints are free and in one region of the grown map (what the
  // robot can drive); start and goal away from walls by the robot's margin are the caller's
  // promise, so only pairs whose ends keep it count.
  const FootprintChecker checker(map->original(), robot);
  int planned = 0, tried = 0;
  for (const auto& [s, g] : generateQueries(*map, 40, 1.0, 8.0, 15)) {
    if (checker.clearance(s, 1.0) <= 0.06 || checker.clearance(g, 1.0) <= 0.06) continue;
    if (++tried > 5) break;
    const PlanResult r = planner.plan(s, g);
    EXPECT_TRUE(static_cast<bool>(r)) << GetParam() << ": (" << s.x << ", " << s.y << ") -> ("
                                      << g.x << ", " << g.y << "): " << r.message;
    if (r) ++planned;
  }
  EXPECT_GE(tried, 3) << GetParam() << ": too few drivable pairs";
}

INSTANTIATE_TEST_SUITE_P(RosMaps, SmallRobotMap,
                         ::testing::Values("turtlebot3_world", "tb3_sandbox", "depot", "warehouse",
                                           "100by100_10", "100by100_20"));

}  // namespace
