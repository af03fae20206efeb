// Live navigation on a changing site (issue 16): the Navigator in closed loop
// (simulateNavigation) with boxes that appear and go and machines that move.
#include <gtest/gtest.h>

#include <memory>

#include "live_problem.hpp"
#include "sitenav/navigation/live_scenarios.hpp"
#include "sitenav/simulation/navigation_sim.hpp"

using namespace sitenav;

namespace {

/// A 140 x 60 m yard with a wall across it at x 60..62, open only between y 20 and 40 (a
/// passage 20 m wide) when `passage`, open over y 0..20 and 40..60 too when not.
NavigationProblem yard(bool passage_only) {
  auto map = std::make_shared<GridMap>(140, 60, 1.0);
  for (int j = 0; j < 60; ++j)
    for (int i = 60; i < 62; ++i)
      if ((j < 20 || j >= 40) && (passage_only || (j >= 5 && j < 55))) map->set(i, j, true);
  NavigationProblem p;
  p.map = map;
  p.start = Pose2{20.0, 30.0, 0.0};
  p.goal = Pose2{115.0, 30.0, 0.0};
  p.planner.time_budget_s = 30.0;  // planning is tested, not the deadline
  p.navigator.blocked_after_s = 60.0;
  return p;
}

SiteEvent addBox(double t, int id, double x, double y, double length, double width) {
  SiteEvent e;
  e.t = t;
  e.add = true;
  e.box = SiteBox{x, y, 0.0, length, width};
  e.box_id = id;
  return e;
}

SiteEvent removeBox(double t, const SiteEvent& added) {
  SiteEvent e = added;
  e.t = t;
  e.add = false;
  return e;
}

/// An 8 x 3 m truck driving the polyline at `speed` from t = 0.
Mover truck(std::vector<Vec2> path, double speed) {
  Mover m;
  m.length = 8.0;
  m.width = 3.0;
  m.speed = speed;
  m.start_t = 0.0;
  m.path = std::move(path);
  return m;
}

SimulationConfig config(double max_time = 600.0) {
  SimulationConfig c;
  c.max_time = max_time;
  c.record_trace = false;
  return c;
}

}  // namespace

TEST(Navigation, AStaticSiteIsDrivenAsBefore) {
  const SimResult r = simulateNavigation(yard(true), config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  EXPECT_EQ(r.replans, 0);
  EXPECT_EQ(r.events_seen, 0);
  EXPECT_LE(r.final_position_error_m, 0.10);
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_EQ(r.plans.size(), 1u);
}

TEST(Navigation, APileDroppedOnTheRouteIsDrivenAround) {
  NavigationProblem p = yard(false);
  // 8 s in, a pile fills the 20 m passage the straight route takes; the ways round stay open.
  p.dynamics.events = {addBox(8.0, 0, 61.0, 30.0, 12.0, 22.0)};
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  EXPECT_GE(r.replans, 1);
  EXPECT_EQ(r.events_seen, 1);
  ASSERT_FALSE(r.replan_records.empty());
  EXPECT_EQ(r.replan_records.front().cause, ReplanCause::Blocked);
  EXPECT_TRUE(r.replan_records.back().ok);
  EXPECT_GT(r.min_clearance_m, 0.0);  // against the pile too
  EXPECT_GE(r.plans.size(), 2u);
}

TEST(Navigation, AClosedPassageWithoutADetourEndsBlocked) {
  NavigationProblem p = yard(true);
  p.dynamics.events = {addBox(8.0, 0, 61.0, 30.0, 4.0, 22.0)};
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Blocked) << r.message;
  // Within the documented wait: blocked_after_s after the first failed plan (plus the braking).
  EXPECT_LE(r.duration_s, 8.0 + 20.0 + p.navigator.blocked_after_s);
  EXPECT_GE(r.wait_s, p.navigator.blocked_after_s - 1.0);
  EXPECT_GT(r.min_clearance_m, 0.0);
  for (const ReplanRecord& rec : r.replan_records) EXPECT_FALSE(rec.ok);
  // No replan storm: at most one try per replan_retry_s.
  EXPECT_LE(r.replans,
            static_cast<int>(p.navigator.blocked_after_s / p.navigator.replan_retry_s) + 2);
}

TEST(Navigation, APassageClosedAndReopenedIsWaitedFor) {
  NavigationProblem p = yard(true);
  const SiteEvent fence = addBox(8.0, 0, 61.0, 30.0, 4.0, 22.0);
  p.dynamics.events = {fence, removeBox(40.0, fence)};
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  EXPECT_EQ(r.events_seen, 2);
  EXPECT_GT(r.wait_s, 10.0);
  ASSERT_FALSE(r.replan_records.empty());
  EXPECT_EQ(r.replan_records.back().cause, ReplanCause::Reopened);
  EXPECT_TRUE(r.replan_records.back().ok);
}

/// The causes as result.json's replan_records[].reason and the MCAP /events spell them.
TEST(Navigation, ReplanCausesKeepTheirResultNames) {
  EXPECT_STREQ(toString(ReplanCause::Initial), "initial");
  EXPECT_STREQ(toString(ReplanCause::Blocked), "blocked");
  EXPECT_STREQ(toString(ReplanCause::ParkedMover), "parked_mover");
  EXPECT_STREQ(toString(ReplanCause::Crossing), "crossing");
  EXPECT_STREQ(toString(ReplanCause::Retry), "retry");
  EXPECT_STREQ(toString(ReplanCause::Reopened), "reopened");
}

/// Whatever a run did, it never touched anything: no collision record, no tick of overlap with a
/// mover, standing or driving (issue 24: a contact is a contact).
static void expectNoContact(const SimResult& r) {
  EXPECT_FALSE(r.collision.has_value()) << r.message;
  EXPECT_EQ(r.mover_contacts, 0) << r.message;
  EXPECT_GT(r.min_clearance_m, 0.0) << r.message;
  if (r.closest_mover_approach.mover >= 0) EXPECT_GT(r.closest_mover_approach.distance_m, 0.0);
}

TEST(Navigation, AMoverWithAPublishedPlanCrossingTheRouteIsYieldedTo) {
  NavigationProblem p = yard(false);
  p.dynamics.movers = {
      truck({Vec2(45.0, 58.0), Vec2(45.0, 2.0)}, 1.5)};  // crosses x 45 at about t = 19 s
  p.dynamics.movers[0].plan_known = true;
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  // Predicted exactly, the truck never came within the margin the machine keeps (it held for
  // the truck, or crossed where and when the truck was not).
  EXPECT_GT(r.closest_mover_approach.distance_m, p.navigator.mover_margin_m - 0.1);
  for (const YieldRecord& y : r.yield_records) EXPECT_EQ(y.mover, 0);
  expectNoContact(r);
}

TEST(Navigation, AMoverWhosePlanIsUnknownIsNeverTouched) {
  // The same truck, its plan unknown: it may turn round or stop at any moment, so the machine
  // crosses only where it can leave the lane before the truck could be there, or ends blocked
  // (naming the truck) after blocked_after_s.
  NavigationProblem p = yard(false);
  p.dynamics.movers = {truck({Vec2(45.0, 58.0), Vec2(45.0, 2.0)}, 1.5)};
  const SimResult r = simulateNavigation(p, config());
  EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << r.message;
  if (r.status == SimStatus::Blocked) {
    EXPECT_EQ(r.blocked_by_mover, 0);
    EXPECT_NE(r.message.find("mover 0"), std::string::npos) << r.message;
  }
  expectNoContact(r);
}

TEST(Navigation, AMoverParkedBesideTheRouteIsTakenIntoTheMapAndDrivenAround) {
  // A truck drives up to the route and parks for good with its front 0.5 m short of the straight
  // route along y 30 (the machine's footprint reaches y 28.7): the 1 m the machine keeps from
  // movers does not fit, but a way round it does. Its plan is published: it stays parked.
  NavigationProblem p = yard(false);
  p.dynamics.movers = {
      truck({Vec2(40.0, 2.0), Vec2(40.0, 24.2)}, 1.5)};  // parked: its front at y 28.2
  p.dynamics.movers[0].plan_known = true;
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  ASSERT_FALSE(r.replan_records.empty());
  // Planned around: as a parked truck, or as a lane whose crossing is chosen.
  const ReplanCause why = r.replan_records.front().cause;
  EXPECT_TRUE(why == ReplanCause::ParkedMover || why == ReplanCause::Crossing) << toString(why);
  expectNoContact(r);

  // Neither: the truck stays in the way, blocked after known_plan_wait_s.
  p.navigator.parked_mover_after_s = 0.0;
  p.navigator.choose_crossings = false;
  p.navigator.known_plan_wait_s = 60.0;
  const SimResult b = simulateNavigation(p, config());
  EXPECT_EQ(b.status, SimStatus::Blocked) << b.message;
  EXPECT_EQ(b.blocked_by_mover, 0);
  expectNoContact(b);
}

TEST(Navigation, ChangesBeyondThePerceptionRangeAreLearntLate) {
  NavigationProblem p = yard(false);
  p.dynamics.events = {addBox(1.0, 0, 61.0, 30.0, 12.0, 22.0)};
  p.dynamics.perception_range_m = 15.0;
  const SimResult r = simulateNavigation(p, config());
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  ASSERT_FALSE(r.replan_records.empty());
  // The pile is 41 m away at t = 1 s: the machine learns of it only when it is within 15 m.
  EXPECT_GT(r.replan_records.front().t, 10.0);
  EXPECT_GT(r.min_clearance_m, 0.0);
}

// One test per generated family (navigation/live_scenarios.hpp) on seeds of their own, with
// exact localization and with the EKF under white 1 m GNSS: never a contact, standing or driving;
// with the movers' plans published, reached where a path exists, blocked where none does; with
// their plans unknown, reached or blocked.
namespace {
void expectFamily(LiveFamily f, LocalizationMode mode) {
  for (std::uint64_t seed = 901; seed <= 903; ++seed)
    for (const bool known : {true, false}) {
      const LiveScenario s = generateLiveScenario(f, seed);
      if (!known && s.dynamics.movers.empty()) continue;
      NavigationProblem p = testing_support::problemOf(s, known);
      SimulationConfig c = config(900.0);
      c.localization = mode;
      c.seed = seed;
      const SimResult r = simulateNavigation(p, c);
      const std::string what = std::string(toString(f)) + " " + std::to_string(seed) +
                               (known ? " known: " : " unknown: ") + r.message;
      expectNoContact(r);
      if (known) {
        EXPECT_EQ(r.status, s.path_exists ? SimStatus::Reached : SimStatus::Blocked) << what;
      } else {
        EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << what;
      }
      if (!s.path_exists) {
        EXPECT_LE(r.wait_s, p.navigator.blocked_after_s + 1.0) << what;
      }
    }
}
}  // namespace

class LiveFamilies : public ::testing::TestWithParam<LiveFamily> {};
TEST_P(LiveFamilies, ExactLocalization) { expectFamily(GetParam(), LocalizationMode::Exact); }
TEST_P(LiveFamilies, EkfWithWhiteGnss) { expectFamily(GetParam(), LocalizationMode::Ekf); }
INSTANTIATE_TEST_SUITE_P(Navigation, LiveFamilies,
                         ::testing::Values(LiveFamily::PileOnRoute, LiveFamily::ClosedDetour,
                                           LiveFamily::ClosedNoDetour, LiveFamily::ClosedReopened,
                                           LiveFamily::MoverCrossing, LiveFamily::MoverAlong),
                         [](const auto& info) { return std::string(toString(info.param)); });
