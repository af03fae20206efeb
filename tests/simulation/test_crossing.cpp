// Crossing truck lanes (issue 24): one test per generated family, each asserting, independently
// of the simulator's own contact check, that the machine's footprint never overlaps a truck's at
// any controller tick, standing or driving; and what every contact ends in.
#include <gtest/gtest.h>

#include <memory>

#include "live_problem.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/navigation/crossing_scenarios.hpp"
#include "sitenav/simulation/navigation_sim.hpp"

using namespace sitenav;

namespace {

using testing_support::problemOf;

/// [m] the smallest distance between the true footprint of the trace and a truck, recomputed from
/// the trucks' own paths at every trace row (every controller tick).
double closestOverTrace(const SimResult& r, const NavigationProblem& p) {
  double closest = std::numeric_limits<double>::infinity();
  for (const TraceRow& row : r.trace) {
    const OrientedBox machine = footprintBox(Pose2{row.x, row.y, row.yaw}, p.vehicle);
    for (const Mover& m : p.dynamics.movers)
      closest = std::min(closest, distance(machine, moverAt(m, row.t).box));
  }
  return closest;
}

void expectFamily(CrossingFamily family) {
  int ran = 0, reached_known = 0;
  for (std::uint64_t seed = 9001; seed <= 9006 && ran < 3; ++seed) {
    const LiveScenario s = generateCrossingScenario(family, seed);
    if (!s.path_exists) continue;
    ++ran;
    for (const bool known : {true, false}) {
      const NavigationProblem p = problemOf(s, known);
      SimulationConfig c;
      c.max_time = 900.0;
      c.seed = seed;
      const SimResult r = simulateNavigation(p, c);
      const std::string what = std::string(toString(family)) + " " + std::to_string(seed) +
                               (known ? " known: " : " unknown: ") + r.message;
      EXPECT_GT(closestOverTrace(r, p), 0.0) << what;
      EXPECT_FALSE(r.collision.has_value()) << what;
      EXPECT_EQ(r.mover_contacts, 0) << what;
      EXPECT_GT(r.min_clearance_m, 0.0) << what;
      EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << what;
      if (known && r.status == SimStatus::Reached) ++reached_known;
      if (r.status == SimStatus::Blocked) EXPECT_GE(r.blocked_by_mover, 0) << what;
    }
  }
  EXPECT_EQ(ran, 3) << "too few sites with a route";
  // Published plans leave gaps the machine takes (the held-out figure: docs/NAVIGATION.md).
  EXPECT_GE(reached_known, 2) << toString(family);
}

}  // namespace

class CrossingFamilies : public ::testing::TestWithParam<CrossingFamily> {};
TEST_P(CrossingFamilies, NeverTouchesATruck) { expectFamily(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Navigation, CrossingFamilies,
                         ::testing::Values(CrossingFamily::Shuttle, CrossingFamily::Pair,
                                           CrossingFamily::Corner, CrossingFamily::ParkedStart,
                                           CrossingFamily::TwoLanes, CrossingFamily::Fast),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(CrossingScenarios, LanesRunFromWallToWallAndEndsStayOutside) {
  for (const CrossingFamily f : {CrossingFamily::Shuttle, CrossingFamily::Corner,
                                 CrossingFamily::TwoLanes, CrossingFamily::Fast}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const LiveScenario s = generateCrossingScenario(f, seed);
      if (!s.path_exists) continue;
      const VehicleParams thor;
      for (const Mover& m : s.dynamics.movers) {
        // The truck's rectangle at its turning points reaches the fence (no way round).
        Mover standing = m;
        standing.start_t = 1e9;  // at its first point
        const OrientedBox first = moverAt(standing, 0.0).box;
        EXPECT_TRUE(touchedCell(
            s.map, OrientedBox{first.centre, first.yaw, first.half_length + 1.0, first.half_width}))
            << toString(f) << " " << seed;
        // Start and target at least 4 m outside every lane.
        for (std::size_t i = 1; i < m.path.size(); ++i) {
          const OrientedBox lane =
              sweptAlong(m.path[i - 1], m.path[i], 0.5 * m.length, 0.5 * m.width);
          EXPECT_GE(distance(footprintBox(s.start, thor), lane), 4.0 - 1e-9);
          EXPECT_GE(distance(footprintBox(s.goal, thor), lane), 4.0 - 1e-9);
        }
      }
      // The same family and seed give the same site.
      const LiveScenario again = generateCrossingScenario(f, seed);
      EXPECT_EQ(again.map, s.map);
      EXPECT_EQ(again.dynamics.movers.size(), s.dynamics.movers.size());
    }
  }
}

TEST(Contacts, AMoverDrivingIntoTheStandingMachineIsACollision) {
  // The machine starts across a lane; a truck 5 m away comes at 4 m/s: no way to leave in time.
  // It is hit standing (or just starting): that is a contact, and a collision.
  auto map = std::make_shared<GridMap>(60, 40, 1.0);
  NavigationProblem p;
  p.map = map;
  p.start = Pose2{20.0, 20.0, 0.0};  // footprint x 17..26, y 18.7..21.3
  p.goal = Pose2{50.0, 20.0, 0.0};
  Mover m;
  m.length = 8.0;
  m.width = 3.0;
  m.speed = 4.0;
  m.path = {Vec2(21.0, 30.3), Vec2(21.0, 2.0)};  // its front 5 m from the machine
  p.dynamics.movers = {m};
  SimulationConfig c;
  c.max_time = 60.0;
  const SimResult r = simulateNavigation(p, c);
  ASSERT_EQ(r.status, SimStatus::Collision) << r.message;
  ASSERT_TRUE(r.collision.has_value());
  EXPECT_EQ(r.collision->with, ContactWith::Mover);
  EXPECT_EQ(r.collision->index, 0);
  EXPECT_LT(r.collision->t, 3.0);
  EXPECT_EQ(r.closest_mover_approach.distance_m, 0.0);
  EXPECT_GE(r.mover_contacts, 1);
  EXPECT_NE(r.message.find("mover 0"), std::string::npos) << r.message;
}

TEST(Contacts, ABoxDroppedOnTheMachineIsACollisionWithThatBox) {
  auto map = std::make_shared<GridMap>(60, 40, 1.0);
  NavigationProblem p;
  p.map = map;
  p.start = Pose2{10.0, 20.0, 0.0};
  p.goal = Pose2{50.0, 20.0, 0.0};
  SiteEvent e;
  e.t = 2.0;
  e.add = true;
  e.box = SiteBox{13.0, 20.0, 0.0, 2.0, 2.0};  // on the machine's footprint
  e.box_id = 0;
  p.dynamics.events = {e};
  SimulationConfig c;
  c.max_time = 60.0;
  const SimResult r = simulateNavigation(p, c);
  ASSERT_EQ(r.status, SimStatus::Collision) << r.message;
  ASSERT_TRUE(r.collision.has_value());
  EXPECT_EQ(r.collision->with, ContactWith::Box);
  EXPECT_EQ(r.collision->index, 0);
  EXPECT_NEAR(r.collision->t, 2.0, 0.06);
}

TEST(HeldFixes, TheSimpleLocalizerInAnOutageNeverTakesTheMachineIntoALane) {
  // The paper's simple localization holds its last fix: in an outage the estimate stands while
  // the machine drives on. The navigator carries a held fix on by dead reckoning
  // (NavigatorConfig::dead_reckon_held_fix); without it, these runs drove blind into the lane
  // (a 0.25 m yard, outages from 23.5 s while the machine approaches the lane) and were hit.
  int ran = 0, touched_blind = 0;
  for (const CrossingFamily family : {CrossingFamily::Fast, CrossingFamily::Shuttle}) {
    CrossingSiteOptions options;
    options.resolution_m = 0.25;
    const LiveScenario s = generateCrossingScenario(family, 90009, options);
    ASSERT_TRUE(s.path_exists) << toString(family);
    for (const double outage_s : {20.0, 35.0}) {
      NavigationProblem p = problemOf(s, true);
      SimulationConfig c;
      c.max_time = 900.0;
      c.seed = 9049262509609099052ULL;
      c.localization = LocalizationMode::Simple;
      c.sensors.gnss.enabled = true;
      c.sensors.gnss.episodes = {GnssEpisode{23.5, outage_s, GnssQuality::None}};
      const SimResult r = simulateNavigation(p, c);
      const std::string what = std::string(toString(family)) + " outage " +
                               std::to_string(outage_s) + " s: " + r.message;
      EXPECT_GT(closestOverTrace(r, p), 0.0) << what;
      EXPECT_FALSE(r.collision.has_value()) << what;
      EXPECT_EQ(r.mover_contacts, 0) << what;
      ++ran;
      // The same run from the held fix as it is: the case the rule is for.
      p.navigator.dead_reckon_held_fix = false;
      touched_blind += simulateNavigation(p, c).mover_contacts > 0;
    }
  }
  EXPECT_EQ(ran, 4);
  EXPECT_GE(touched_blind, 1) << "no run needs the rule: the test no longer tests it";
}

namespace {

/// One generated crossing yard, run (the localization exact, the simulation seeded by the seed).
SimResult runYard(const NavigationProblem& p, std::uint64_t seed, double max_time = 900.0) {
  SimulationConfig c;
  c.max_time = max_time;
  c.seed = seed;
  return simulateNavigation(p, c);
}

/// How many of the run's plans after the first were made for `cause` (and before `before`).
int plansFor(const SimResult& r, ReplanCause cause, double before = 1e300) {
  int n = 0;
  for (const ReplanRecord& rec : r.replan_records)
    n += rec.cause == cause && rec.t < before && rec.ok;
  return n;
}

}  // namespace

TEST(CrossingChoice, ACrossingChosenAgainForTheSlowerPlanIsPlannedThrough) {
  // A fast truck's published plan (tuning yard 80040; 80011 until the speed profile stopped
  // previewing the steering-rate limit): the plan through the first crossing needs longer than
  // the gaps were chosen for, so the crossing is chosen again at once. That choice must be
  // planned through (it once was not: the plan made before it was driven and the machine waited
  // 600 s for a gap that never came).
  const LiveScenario s = generateCrossingScenario(CrossingFamily::Fast, 80040);
  ASSERT_TRUE(s.path_exists);
  const SimResult r = runYard(problemOf(s, true), 80040);
  EXPECT_EQ(r.status, SimStatus::Reached) << r.message;
  // the lane's first choice, and the one for the slower plan
  EXPECT_GE(plansFor(r, ReplanCause::Crossing, 1.0), 2);
}

TEST(Retreat, AHoldThatATurnedTrucksLineCameToCoverIsLeftBackwards) {
  // Held-out corner yard 95036, the truck's plan unknown: the machine holds before the truck's
  // first leg, close to its corner. The truck turns onto the second leg, whose line runs through
  // the hold; it drives out and back. Waiting there, the machine at last drove off into the first
  // leg as the truck turned onto it (a contact at 84 s). Now it backs off the way it came.
  const LiveScenario s = generateCrossingScenario(CrossingFamily::Corner, 95036);
  ASSERT_TRUE(s.path_exists);
  const NavigationProblem p = problemOf(s, false);
  const SimResult r = runYard(p, 95036, 600.0);
  EXPECT_FALSE(r.collision.has_value()) << r.message;
  EXPECT_EQ(r.mover_contacts, 0);
  EXPECT_GT(closestOverTrace(r, p), 0.0);
  EXPECT_GE(plansFor(r, ReplanCause::Retreat), 1);
  EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << r.message;

  // With no retreat allowed the machine stays where the truck's line came to cover it: it once
  // drove off from there into the first leg (a contact at 84 s), which the emergency choice now
  // refuses too (the truck may come round the corner of its track, EmergencyChoice below), and
  // holds are now chosen apart from where the truck can soon be (UnseenMovers below).
  NavigationProblem no_retreat = p;
  no_retreat.navigator.retreat_max_m = 0.0;
  const SimResult old = runYard(no_retreat, 95036, 600.0);
  EXPECT_EQ(plansFor(old, ReplanCause::Retreat), 0);
  EXPECT_FALSE(old.collision.has_value()) << old.message;
}

TEST(EmergencyChoice, DrivingOffAvoidsTheWayRoundATrucksCorner) {
  // Held-out corner yard 97106, a 4 m car at 0.25 m, the truck's plan unknown: the car's route
  // runs in the line of the truck's second leg. Standing at its hold before the first leg while
  // the truck came back along the second towards the corner, on at its velocity the truck would
  // have met the car, driving off would not: the car drove off into the first leg as the truck
  // turned round the corner onto it (a contact at 154 s). Driving off must avoid the track the
  // truck was seen to drive as well; the car waits and ends `blocked`, never a contact.
  CrossingSiteOptions options;
  options.vehicle = loadVehicleFile(std::string(SITENAV_SOURCE_DIR) + "/vehicles/tpcap_car.yaml");
  options.resolution_m = 0.25;
  const LiveScenario s = generateCrossingScenario(CrossingFamily::Corner, 97106, options);
  ASSERT_TRUE(s.path_exists);
  const NavigationProblem p = problemOf(s, false, options.vehicle);
  const SimResult r = runYard(p, 97106, 400.0);
  EXPECT_FALSE(r.collision.has_value()) << r.message;
  EXPECT_EQ(r.mover_contacts, 0);
  EXPECT_GT(closestOverTrace(r, p), 0.0);
  EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << r.message;
  ASSERT_FALSE(r.yield_records.empty());  // it held for the truck: the case the rule is for
}

namespace {

/// A fenced 80 x 44 m yard at 0.5 m (outside the generator's families) with one truck of unknown
/// plan driving the closed circuit of the rectangle [x0, x1] x [y0, y1], Thor from start to goal.
NavigationProblem circuitYard(const Pose2& start, const Pose2& goal, double length, double width,
                              double speed, double start_t, const Vec2& lo, const Vec2& hi) {
  auto map = std::make_shared<GridMap>(160, 88, 0.5);
  for (int i = 0; i < map->width(); ++i) map->set(i, 0, true), map->set(i, map->height() - 1, true);
  for (int j = 0; j < map->height(); ++j) map->set(0, j, true), map->set(map->width() - 1, j, true);
  NavigationProblem p;
  p.map = map;
  p.start = start;
  p.goal = goal;
  applyVehicleMargins(p.vehicle, p.planner, p.trajectory);
  p.planner.time_budget_s = 30.0;
  Mover truck;
  truck.length = length;
  truck.width = width;
  truck.speed = speed;
  truck.start_t = start_t;
  truck.loop = true;
  truck.path = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y()), lo};
  p.dynamics.movers = {truck};
  return p;
}

void expectNoContact(const NavigationProblem& p, std::uint64_t seed) {
  const SimResult r = runYard(p, seed, 300.0);
  EXPECT_FALSE(r.collision.has_value()) << r.message;
  EXPECT_EQ(r.mover_contacts, 0);
  EXPECT_GT(closestOverTrace(r, p), 0.0);
  EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::Blocked) << r.message;
}

}  // namespace

TEST(UnseenMovers, AHoldIsChosenApartFromWhereAMoverOfUnknownPlanCanSoonBe) {
  // Probe yard circuit 10 (25 December): a 9.5 m truck drives a closed circuit at 1.9 m/s, its
  // plan unknown; Thor must cross two of its sides. The machine drove on in hops to holds beside
  // the circuit's lines, the last with its nose where the truck, turning the circuit's corner,
  // drove down the side not yet seen (a contact at 46.6 s). A hold must now keep out of where the
  // mover can be 5 s (near_time_s) after the machine stands there: it waits farther off.
  expectNoContact(
      circuitYard(Pose2{9.0, 22.496, deg2rad(36.23)}, Pose2{71.986, 17.867, deg2rad(-3.18)}, 9.47,
                  2.96, 1.9, 2.8, Vec2(27.428, 6.734), Vec2(51.431, 35.03)),
      71);
}

TEST(UnseenMovers, BackingOffOutOfTheAreaOfAMoverThatRoams) {
  // Probe yard circuit 34: seen on its third side, the truck may turn anywhere in the circuit's
  // area, where the machine holds; it backs off, but the way back was no safer than standing by
  // the truck's reach, and the machine stood until the truck came down the fourth side (a
  // contact at 54.2 s). Out of the area of a mover that roams it now backs off when the way back
  // is no less safe than standing and meets no mover as it is likely to move.
  expectNoContact(
      circuitYard(Pose2{10.047, 17.348, deg2rad(-27.61)}, Pose2{69.097, 12.269, deg2rad(11.06)},
                  8.09, 3.16, 2.56, 15.1, Vec2(27.174, 7.53), Vec2(52.686, 38.493)),
      239);
}
