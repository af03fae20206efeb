// The public way in (issue 27): wherever a vehicle is given, its margins apply; one obvious
// way to build a planner from (map, vehicle, optional configs).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "sitenav/planning/planner.hpp"

using namespace sitenav;

namespace {

// A 60 m x 40 m yard (0.5 m cells) split by a wall at x = 30 m with a 4 m gap at y = 18..22 m:
// Thor (2.55 m wide) passes it with 0.725 m on each side.
GridMap gapYard() {
  GridMap m(120, 80, 0.5);
  for (int i = 0; i < 120; ++i) m.set(i, 0, true), m.set(i, 79, true);
  for (int j = 0; j < 80; ++j) m.set(0, j, true), m.set(119, j, true);
  for (int j = 0; j < 80; ++j)
    if (j < 36 || j >= 44)
      for (int i = 60; i < 62; ++i) m.set(i, j, true);
  return m;
}

VehicleParams wideMarginThor(double margin) {
  VehicleParams v;
  v.safety_margin_m = margin;
  return v;
}

TEST(PlannerApi, TheVehiclesMarginIsTheDefaultEverywhere) {
  const VehicleParams v = wideMarginThor(0.8);
  // PlanningMap alone: growth ceil((1.275 + 0.8) / 0.5) = 5 cells (Thor's 0.25 would give 4).
  const auto site = std::make_shared<const PlanningMap>(gapYard(), v);
  EXPECT_EQ(site->growth(), 5);
  EXPECT_EQ(PlanningMap(gapYard(), VehicleParams{}).growth(), 4);
  // Planner on that site: the required clearance is the machine's.
  EXPECT_DOUBLE_EQ(Planner(site).requiredClearance(), 0.8);
  // The one-call form: the same preparation and requirement.
  const Planner p(gapYard(), v);
  EXPECT_EQ(p.map().growth(), 5);
  EXPECT_DOUBLE_EQ(p.requiredClearance(), 0.8);
  // A config that sets the margins wins over the machine's.
  PlannerConfig c;
  c.safety_margin = 0.25;
  TrajectoryConfig t;
  t.required_clearance_m = 0.1;
  const Planner q(gapYard(), v, c, t);
  EXPECT_EQ(q.map().growth(), 4);
  EXPECT_DOUBLE_EQ(q.requiredClearance(), 0.1);
  EXPECT_DOUBLE_EQ(q.trajectoryConfig().required_clearance_m.value(), 0.1);
}

// The obvious code (a PlanningMap of the machine, a Planner on it) plans what the one-call form
// plans, with the machine's margins: through the gap for Thor's 0.25 m, not for 0.8 m.
TEST(PlannerApi, TheObviousCodePlansWithTheMachinesMargins) {
  const Pose2 s{10.0, 20.0, 0.0}, g{50.0, 20.0, 0.0};
  const PlanResult thor = Planner(gapYard(), VehicleParams{}).plan(s, g);
  ASSERT_TRUE(thor) << thor.message;
  EXPECT_LT(thor.stats.min_clearance_m, 0.8);  // it used the gap
  EXPECT_GT(thor.stats.min_clearance_m, 0.25);
  const VehicleParams v = wideMarginThor(0.8);
  const PlanResult one = Planner(gapYard(), v).plan(s, g);
  const PlanResult obvious = Planner(std::make_shared<const PlanningMap>(gapYard(), v)).plan(s, g);
  EXPECT_FALSE(one) << one.message;  // the gap keeps 0.725 m < 0.8 m: no way through
  EXPECT_EQ(obvious.status, one.status);
  EXPECT_EQ(obvious.reason, one.reason);
  // With the margins made explicit (the former way) the result is the same.
  PlannerConfig c;
  TrajectoryConfig t;
  applyVehicleMargins(v, c, t);
  EXPECT_EQ(Planner(gapYard(), VehicleParams{}, c, t).plan(s, g).status, one.status);
}

}  // namespace

// Messages that say what to fix (issue 27): an overlap as a depth and a place, both ends, no
// "-0.0000 m", the deadline without an empty "lattice gave".
GridMap yardWithWall() {  // 60 m x 40 m, 1 m cells, fenced, a wall filling x >= 40 m
  GridMap m(60, 40, 1.0);
  for (int i = 0; i < 60; ++i) m.set(i, 0, true), m.set(i, 39, true);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i)
      if (i == 0 || i >= 40) m.set(i, j, true);
  return m;
}

TEST(PlannerMessages, AnOverlapIsADepthAndAPlace) {
  const Planner p(yardWithWall(), VehicleParams{});
  // Thor's front reaches 6 m ahead: at x = 35.275 its front edge is 1.275 m inside the wall.
  const PlanResult r = p.plan({35.275, 20.0, 0.0}, {15.0, 20.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::StartOccupied);
  EXPECT_EQ(r.reason, PlanReason::StartFootprintTooClose);
  EXPECT_NE(r.message.find("the start footprint overlaps an obstacle by 1.275 m at (40.50, "),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("a plan keeps more than 0.250 m"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("-"), std::string::npos) << r.message;  // no negative clearance
  // Exactly touching: no "-0.0000 m", the word says it.
  const PlanResult t = p.plan({34.0, 20.0, 0.0}, {15.0, 20.0, 0.0});
  EXPECT_NE(t.message.find("the start footprint touches an obstacle at (40.50, "),
            std::string::npos)
      << t.message;
  EXPECT_EQ(t.message.find("0.0000"), std::string::npos) << t.message;
  // Near but clear of it: the distance, with the place.
  const PlanResult n = p.plan({15.0, 20.0, 0.0}, {33.9, 20.0, 0.0});
  EXPECT_EQ(n.reason, PlanReason::GoalFootprintBlocked);
  EXPECT_NE(n.message.find("the target footprint is only 0.1000 m from an obstacle at (40.50, "),
            std::string::npos)
      << n.message;
}

TEST(PlannerMessages, BothEndsAreReported) {
  const Planner p(yardWithWall(), VehicleParams{});
  const PlanResult r = p.plan({35.275, 20.0, 0.0}, {45.0, 20.0, 0.0});  // target in the wall
  EXPECT_EQ(r.status, PlanStatus::StartOccupied);
  EXPECT_NE(r.message.find("the start footprint overlaps"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the target position (45.00, 20.00) lies in an obstacle"),
            std::string::npos)
      << r.message;
  const PlanResult o = p.plan({70.0, 20.0, 0.0}, {15.0, -3.0, 0.0});
  EXPECT_EQ(o.status, PlanStatus::InvalidInput);
  EXPECT_EQ(o.reason, PlanReason::OutsideMap);
  EXPECT_NE(o.message.find("the start position (70.00, 20.00) lies outside the map (x in [0, 60] "
                           "m, y in [0, 40] m)"),
            std::string::npos)
      << o.message;
  EXPECT_NE(o.message.find("the target position (15.00, -3.00) lies outside"), std::string::npos)
      << o.message;
}

TEST(PlannerMessages, AnExpiredBudgetSaysSo) {
  PlannerConfig c;
  c.time_budget_s = 1e-9;
  const Planner p(yardWithWall(), VehicleParams{}, c);
  const PlanResult r = p.plan({10.0, 10.0, 0.0}, {25.0, 30.0, 90.0 * kPi / 180.0});
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted);
  EXPECT_EQ(r.reason, PlanReason::Deadline);
  EXPECT_EQ(r.message,
            "the query's time budget of 1e-09 s ran out before a plan was found (no strategy had "
            "time to run)");
}
