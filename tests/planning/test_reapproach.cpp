// The re-approach the path follower asks the planning stage for (planning/reapproach.hpp): two
// segments from where the machine stands, away to a pre-pose before the target and onto it,
// each verified against the site map with the requested clearance and 90 % of the steering
// limit; the next pre-pose distance when one fails, none when none fits.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/reapproach.hpp"

using namespace sitenav;

namespace {

ReapproachRequest request(const Pose2& from, double clearance) {
  const VehicleParams v;
  ReapproachRequest r;
  r.from = from;
  r.target = Pose2{40.0, 20.0, 0.0};
  r.arrival = Gear::Forward;
  r.distance_m = 2.0 * v.wheelbase + 2.5;
  r.required_clearance_m = clearance;
  r.max_curvature = v.maxCurvature();
  return r;
}

}  // namespace

TEST(Reapproach, OpenGroundTakesThePlannedDistanceAndEndsOnTheTarget) {
  const GridMap map(80, 40, 1.0);
  const FootprintChecker site(map, VehicleParams{});
  // Standing 0.2 m left of the target: back off to the pre-pose, then forward onto the target.
  const ReapproachRequest r = request(Pose2{39.9, 20.2, 0.02}, 0.3);
  const auto a = planReapproach(r, site);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ((*a)[0].direction, Gear::Backward);
  EXPECT_EQ((*a)[1].direction, Gear::Forward);
  const Pose2 pre = (*a)[0].waypoints.back();
  EXPECT_NEAR(pre.x, 40.0 - r.distance_m, 1e-9);  // the first distance (x 1) fits
  EXPECT_NEAR(pre.y, 20.0, 1e-9);
  EXPECT_EQ((*a)[1].waypoints.back().x, r.target.x);
  EXPECT_EQ((*a)[1].waypoints.back().yaw, r.target.yaw);
  for (const auto& seg : *a) EXPECT_TRUE(reapproachSegmentFits(seg, site, r));
  // The Planner of the same site gives the same manoeuvre.
  auto pm = std::make_shared<const PlanningMap>(map, VehicleParams{});
  const auto b = Planner(pm).planReapproach(r);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ((*b)[0].waypoints.back().x, pre.x);
}

TEST(Reapproach, AWallBehindTheTargetShortensItAndAClosedOneRulesItOut) {
  GridMap map(80, 40, 1.0);
  // A wall across the pre-pose of the full distance (8.1 m before the target): the shorter ones
  // (x 0.7 = 5.7 m) stop before it.
  for (int j = 0; j < 40; ++j) map.set(30, j, true);
  const FootprintChecker site(map, VehicleParams{});
  const ReapproachRequest r = request(Pose2{39.9, 20.2, 0.02}, 0.3);
  const auto a = planReapproach(r, site);
  ASSERT_TRUE(a.has_value());
  const double d = 40.0 - (*a)[0].waypoints.back().x;
  EXPECT_LT(d, r.distance_m - 1.0);
  // Demanding more clearance than the site has anywhere near: nothing fits.
  EXPECT_FALSE(planReapproach(request(Pose2{39.9, 20.2, 0.02}, 25.0), site).has_value());
  // Standing on the first pre-pose: that distance is skipped (within 0.5 m), the next is taken.
  const ReapproachRequest on = request(Pose2{40.0 - r.distance_m, 20.0, 0.0}, 0.3);
  const auto c = planReapproach(on, FootprintChecker(GridMap(80, 40, 1.0), VehicleParams{}));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR((*c)[0].waypoints.back().x, 40.0 - 0.7 * r.distance_m, 1e-9);
}
