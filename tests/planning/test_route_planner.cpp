// RoutePlanner (issue 25, point 4): the wide route for the follower's uncertainty first, the
// ordinary one when there is none, built from one clearance value.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <vector>

#include "sitenav/planning/route_planner.hpp"

using namespace sitenav;

namespace {

// A 60 m x 40 m yard (0.5 m cells) split by a wall at x = 30 m with a gap of `gap_cells` cells
// centred on y = 20 m. Thor (2.55 m wide) passes a 4 m gap with 0.725 m on each side.
GridMap gapYard(int gap_cells) {
  GridMap m(120, 80, 0.5);
  for (int i = 0; i < 120; ++i) m.set(i, 0, true), m.set(i, 79, true);
  for (int j = 0; j < 80; ++j) m.set(0, j, true), m.set(119, j, true);
  for (int j = 0; j < 80; ++j)
    if (j < 40 - gap_cells / 2 || j >= 40 + gap_cells / 2)
      for (int i = 60; i < 62; ++i) m.set(i, j, true);
  return m;
}

RoutePlanner routes(const GridMap& map, double clearance) {
  return RoutePlanner(std::make_shared<const PlanningMap>(map, VehicleParams{}), PlannerConfig{},
                      TrajectoryConfig{}, clearance);
}

const Pose2 kWest{10.0, 20.0, 0.0}, kEast{50.0, 20.0, 0.0};

}  // namespace

TEST(RoutePlanner, NoWidePlannerWhenTheClearanceIsNoWider) {
  const RoutePlanner r = routes(gapYard(8), 0.25);  // Thor's own margin
  EXPECT_EQ(r.wide(), nullptr);
  const RoutePlan p = r.plan(kWest, kEast);
  ASSERT_TRUE(p.result) << p.result.message;
  EXPECT_FALSE(p.wide);
  // The same plan as the ordinary planner's.
  const PlanResult o = r.ordinary().plan(kWest, kEast);
  EXPECT_DOUBLE_EQ(p.result.stats.length_m, o.stats.length_m);
}

TEST(RoutePlanner, TheWideRouteKeepsItsClearance) {
  const RoutePlanner r = routes(gapYard(16), 1.0);  // an 8 m gap: 2.7 m on each side
  ASSERT_NE(r.wide(), nullptr);
  EXPECT_DOUBLE_EQ(r.wide()->requiredClearance(), 1.0);
  EXPECT_GE(r.wide()->map().growth(), r.ordinary().map().growth());
  const RoutePlan p = r.plan(kWest, kEast);
  ASSERT_TRUE(p.result) << p.result.message;
  EXPECT_TRUE(p.wide);
  EXPECT_GE(p.result.stats.min_clearance_m, 1.0);
}

TEST(RoutePlanner, TheOrdinaryRouteWhenTheWideOneDoesNotFit) {
  const RoutePlanner r = routes(gapYard(8), 1.0);  // 0.725 m each side < 1 m
  ASSERT_NE(r.wide(), nullptr);
  EXPECT_FALSE(r.wide()->plan(kWest, kEast));
  const RoutePlan p = r.plan(kWest, kEast);
  ASSERT_TRUE(p.result) << p.result.message;
  EXPECT_FALSE(p.wide);
  EXPECT_LT(p.result.stats.min_clearance_m, 1.0);
  EXPECT_GE(p.result.stats.min_clearance_m, r.ordinary().requiredClearance());
}

TEST(RoutePlanner, OptionsChooseThePlannersAndAskBeforeEach) {
  const RoutePlanner r = routes(gapYard(16), 1.0);
  RouteOptions ordinary_only;
  ordinary_only.wide = false;
  const RoutePlan o = r.plan(kWest, kEast, ordinary_only);
  ASSERT_TRUE(o.result);
  EXPECT_FALSE(o.wide);
  // `before` is asked with the wide planner first; a plan it gives is taken as that planner's.
  std::vector<const Planner*> asked;
  RouteOptions offer;
  offer.before = [&](const Planner& p) -> std::optional<PlanResult> {
    asked.push_back(&p);
    if (&p == &r.ordinary()) return o.result;
    return std::nullopt;
  };
  // The wide route of an unreachable goal fails, then the ordinary planner is offered the plan.
  const Pose2 inside_wall{30.5, 5.0, 0.0};
  const RoutePlan b = r.plan(kWest, inside_wall, offer);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0], r.wide());
  EXPECT_EQ(asked[1], &r.ordinary());
  EXPECT_TRUE(b.from_before);
  EXPECT_FALSE(b.wide);
  EXPECT_DOUBLE_EQ(b.result.stats.length_m, o.result.stats.length_m);
}

TEST(RoutePlanner, WithChangesPlansAsAFreshRoutePlanner) {
  const GridMap before = gapYard(16);
  GridMap after = before;
  // Close the gap's upper half: the wide route no longer fits, the ordinary one does.
  for (int j = 40; j < 48; ++j)
    for (int i = 60; i < 62; ++i) after.set(i, j, true);
  const RoutePlanner updated = routes(before, 1.0).withChanges(after, CellRect{60, 40, 61, 47});
  const RoutePlanner fresh = routes(after, 1.0);
  const RoutePlan u = updated.plan(kWest, kEast), f = fresh.plan(kWest, kEast);
  ASSERT_EQ(u.result.status, f.result.status);
  EXPECT_EQ(u.wide, f.wide);
  EXPECT_DOUBLE_EQ(u.result.stats.length_m, f.result.stats.length_m);
  // One checker and one set of axle cells, shared.
  EXPECT_EQ(&updated.wide()->checker(), &updated.ordinary().checker());
  EXPECT_EQ(&updated.wide()->space().axleCells(), &updated.ordinary().space().axleCells());
}
