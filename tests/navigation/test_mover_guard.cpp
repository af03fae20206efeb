// The mover guard (issue 24): what a mover CAN do decides where the machine may drive on or hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sitenav/navigation/crossing_choice.hpp"
#include "sitenav/navigation/mover_guard.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

/// A straight plan along y = 0 from x = 0 to x = `end` (forward, waypoints `step` apart), and
/// its speed profile.
struct StraightPlan {
  Trajectory trajectory;
  SpeedProfile profile;
  explicit StraightPlan(double end = 60.0, double step = 10.0) {
    std::vector<Pose2> poses;
    for (double x = 0.0; x <= end + 1e-9; x += step) poses.push_back(Pose2{x, 0.0, 0.0});
    TrajectorySegment seg;
    seg.direction = Gear::Forward;
    seg.curve = interpolateWaypoints(poses, Gear::Forward);
    seg.waypoints = poses;
    trajectory = Trajectory({seg});
    profile = SpeedProfile(trajectory, VehicleParams{}, ControllerConfig{});
  }
};

/// A truck 8 x 3 m on the lane x = 30 (north-south), at y with heading north, speed v.
MoverState truckAt(double y, double v, int id = 0) {
  MoverState m;
  m.box = OrientedBox{Vec2(30.0, y), kPi / 2, 4.0, 1.5};
  m.velocity = Vec2(0.0, v);
  m.id = id;
  m.max_speed = 2.0;
  return m;
}

/// A truck 8 x 3 m at 2 m/s on the path from `a` to `b`, its plan published.
Mover publishedTruck(const Vec2& a, const Vec2& b) {
  Mover m;
  m.length = 8.0;
  m.width = 3.0;
  m.speed = 2.0;
  m.path = {a, b};
  m.plan_known = true;
  return m;
}

/// What the site reports of `m` (id 0) at time t: where it is and its plan.
MoverState withPlan(const Mover& m, double t = 0.0) {
  MoverState s = moverAt(m, t);
  s.id = 0;
  s.plan = m;
  return s;
}

MachineOnPlan at(double s, double speed) {
  MachineOnPlan m;
  m.s = s;
  m.speed = speed;
  m.position = Vec2(s, 0.0);
  return m;
}

/// The rear axle's arc length where the footprint (6 m ahead of it) keeps `gap` from the corridor
/// of the truck on x = 30 whose plan is unknown: its line, as wide as it is long (4 m).
double beforeLane(double gap) { return 30.0 - 4.0 - gap - 6.0; }

}  // namespace

TEST(MoverGuard, WithoutMoversTheMachineDrivesOn) {
  StraightPlan plan;
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  guard.observe(0.0, {});
  EXPECT_EQ(guard.decide(0.0, at(5.0, 1.0)).action, GuardAction::Go);
}

TEST(MoverGuard, ATruckNearTheCrossingMakesTheMachineHoldBeforeTheLane) {
  StraightPlan plan;
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  // The truck 40 m from the crossing, its plan unknown: far before the lane the machine drives
  // on (it can still stop before the lane, apart from where the truck can soon be) ...
  guard.observe(0.0, {truckAt(40.0, 2.0)});
  EXPECT_EQ(guard.decide(0.0, at(2.0, 1.4)).action, GuardAction::Go);
  // ... but not with the truck 12 m from it: wherever it could stop, the truck, which may be
  // anywhere 2 m/s takes it, could be within 5 s of the machine standing there.
  guard.observe(0.0, {truckAt(12.0, 2.0)});
  EXPECT_EQ(guard.decide(0.0, at(2.0, 1.4)).action, GuardAction::Hold);
  // ... standing just before it, it holds: the truck could reach the crossing before it leaves.
  const GuardDecision d = guard.decide(0.0, at(beforeLane(1.2), 0.0));
  EXPECT_EQ(d.action, GuardAction::Hold);
  EXPECT_EQ(d.mover, 0);
  EXPECT_TRUE(d.can_hold);
  EXPECT_EQ(guard.classify(0.0, at(beforeLane(1.2), 0.0), d), YieldReason::Gap);
}

TEST(MoverGuard, AFarTruckLeavesAGapThatIsTaken) {
  StraightPlan plan;
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  // 200 m away: even at 2 m/s in any direction it cannot be at the crossing before the machine
  // has left it.
  guard.observe(0.0, {truckAt(200.0, -2.0)});
  EXPECT_EQ(guard.decide(0.0, at(beforeLane(1.5), 0.0)).action, GuardAction::Go);
}

TEST(MoverGuard, NeverStopsInsideTheLane) {
  // Driving at cruise towards the lane with the truck coming: it must brake before the lane, not
  // in it (the stop, its stopping distance included, lies outside every corridor).
  StraightPlan plan;
  const VehicleParams thor;
  MoverGuard guard(thor, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  guard.observe(0.0, {truckAt(10.0, 2.0)});
  for (double s = 0.0; s < 40.0; s += 0.25) {
    const GuardDecision d = guard.decide(0.0, at(s, 1.4));
    if (d.drives()) continue;
    ASSERT_EQ(d.action, GuardAction::Hold) << "s " << s;
    // Where braking from here ends: outside the truck's corridor, with the margin.
    const double stop = s + 1.4 * guard.config().reaction_s + stoppingDistance(1.4, thor);
    EXPECT_GT(guard.corridorDistance(Pose2{stop, 0.0, 0.0}, 0, 0.0), guard.config().margin_m)
        << "first hold at s " << s;
    return;
  }
  FAIL() << "never held";
}

TEST(MoverGuard, APublishedPlanIsPredictedUntilTheMoverLeavesIt) {
  StraightPlan plan;
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  Mover m = publishedTruck(Vec2(30.0, 12.0), Vec2(30.0, 200.0));  // drives away north, then stands
  MoverState s = withPlan(m);
  guard.observe(0.0, {s});
  EXPECT_TRUE(guard.planFollowed(0));
  // Known to drive away: the machine at the lane's edge may cross now (unknown, it may not).
  EXPECT_EQ(guard.decide(0.0, at(beforeLane(1.5), 0.0)).action, GuardAction::Go);
  MoverGuard unknown(VehicleParams{}, ControllerConfig{});
  unknown.setPlan(plan.trajectory, plan.profile);
  MoverState u = s;
  u.plan.reset();
  unknown.observe(0.0, {u});
  EXPECT_EQ(unknown.decide(0.0, at(beforeLane(1.5), 0.0)).action, GuardAction::Hold);
  // Perceived 2 m off its plan: from then on it is an unknown mover.
  MoverState off = moverAt(m, 1.0);
  off.id = 0;
  off.plan = m;
  off.box.centre.x() += 2.0;
  guard.observe(1.0, {off});
  EXPECT_FALSE(guard.planFollowed(0));
}

TEST(MoverGuard, CaughtInALaneItDrivesOutToStandBeforeTheNextNotStopsInIt) {
  // Pair 80110 (RTK float): mid-lane with a wide uncertainty, no hold outside every corridor is
  // left. Driving on along the whole plan would meet the second lane's truck (9 s) later than
  // standing meets the first's (11 s); but driving on, the machine stands again between the
  // lanes, where neither truck comes: it must drive out, not stop in the lane.
  StraightPlan plan;
  const VehicleParams thor;
  MoverGuard guard(thor, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  const auto published = [](const Vec2& from, const Vec2& to, int id) {
    MoverState s = withPlan(publishedTruck(from, to));
    s.id = id;
    return s;
  };
  guard.observe(0.0, {published(Vec2(30.0, -28.0), Vec2(30.0, 200.0), 0),
                      published(Vec2(50.0, 22.0), Vec2(50.0, -200.0), 1)});
  MachineOnPlan m = at(31.0, 0.5);  // its rear (3 m behind the axle) in the first lane
  m.sigma_m = 3.0;
  const GuardDecision d = guard.decide(0.0, m);
  EXPECT_FALSE(d.can_hold);
  EXPECT_EQ(d.action, GuardAction::EmergencyGo);
}

TEST(MoverGuard, StandingBesideALaneIsAllowedStandingInItIsNot) {
  StraightPlan plan;
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  guard.observe(0.0, {truckAt(40.0, 2.0)});
  // The corridor of a mover whose plan is unknown: its line, as wide as it is long (4 m).
  EXPECT_TRUE(guard.mayStandAt(Pose2{30.0 - 4.0 - 1.5 - 6.0, 0.0, 0.0}, 0.0, 0.0));
  EXPECT_FALSE(guard.mayStandAt(Pose2{27.0, 0.0, 0.0}, 0.0, 0.0));
  // Far along the line (the machine may stand long; the truck may come): still not.
  EXPECT_FALSE(guard.mayStandAt(Pose2{27.0, -500.0, 0.0}, 0.0, 0.0));
}

TEST(MoverGuard, RandomTrucksNeverLetTheMachineStopInTheirLane) {
  // Seeded invariant: whatever the truck and the machine's state, a Hold that the guard grants
  // (can_hold) ends outside the truck's lane proper (its width along its line).
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> y(-60.0, 60.0), v(-2.5, 2.5), s(0.0, 50.0),
      speed(0.0, 1.4);
  StraightPlan plan;
  const VehicleParams thor;
  MoverGuard guard(thor, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  int holds = 0;
  for (int k = 0; k < 2000; ++k) {
    guard.observe(static_cast<double>(k), {truckAt(y(rng), v(rng))});
    const MachineOnPlan m = at(s(rng), speed(rng));
    const GuardDecision d = guard.decide(static_cast<double>(k), m);
    if (d.action != GuardAction::Hold || !d.can_hold) continue;
    ++holds;
    const double stop = m.s + m.speed * guard.config().reaction_s + stoppingDistance(m.speed, thor);
    // The footprint's front (6 m ahead of the rear axle) stays before the lane's edge (x 28.5).
    if (m.s + 6.0 < 28.5) EXPECT_LT(stop + 6.0, 28.5 + 1e-6) << "k " << k;
  }
  EXPECT_GT(holds, 30);
}

namespace {
/// An 8 x 3 m truck shuttling at 2 m/s from a to b and back.
Mover shuttle(const Vec2& a, const Vec2& b) {
  Mover m;
  m.length = 8.0;
  m.width = 3.0;
  m.speed = 2.0;
  m.loop = true;
  m.path = {a, b};
  return m;
}
}  // namespace

TEST(CrossingChoice, AShuttleLeavesItsLongestGapsNearTheEnds) {
  const Mover m = shuttle(Vec2(0.0, 0.0), Vec2(0.0, 80.0));
  const LaneGaps g = laneGaps(MoverPath(m), 0.0);
  ASSERT_FALSE(g.s.empty());
  EXPECT_NEAR(g.length, 80.0, 1e-9);
  auto gapAt = [&](double s) {
    for (std::size_t k = 0; k < g.s.size(); ++k)
      if (std::abs(g.s[k] - s) < 0.5) return g.longest[k];
    return -1.0;
  };
  // The truck passes the middle twice per period (80 s), a point 10 m from an end once.
  EXPECT_GT(gapAt(10.0), gapAt(40.0) + 20.0);
  EXPECT_GT(gapAt(70.0), gapAt(40.0) + 20.0);
  // The best crossing (clear of 8 m at the ends): where the machine, from 100 m west at 1.4 m/s,
  // gets to the goal 100 m east soonest through a gap of 15 s.
  GapConfig c;
  c.machine = Vec2(-100.0, 40.0);
  c.machine_speed = 1.4;
  c.goal = Vec2(100.0, 40.0);
  c.need_s = 15.0;
  const LaneGaps h = laneGaps(MoverPath(m), 0.0, c);
  const auto best = bestCrossing(h, 8.0, {}, 10.0);
  ASSERT_TRUE(best.has_value());
  double soonest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.s.size(); ++k)
    if (h.s[k] >= 8.0 && h.s[k] <= 72.0) soonest = std::min(soonest, h.arrival[k]);
  ASSERT_TRUE(std::isfinite(soonest));
  for (std::size_t k = 0; k < h.s.size(); ++k)
    if (std::abs(h.s[k] - *best) < 0.5) EXPECT_EQ(h.arrival[k], soonest);
  // Tried there already: another one, away from it.
  const auto next = bestCrossing(h, 8.0, {*best}, 10.0);
  ASSERT_TRUE(next.has_value());
  EXPECT_GT(std::abs(*next - *best), 10.0);
}

TEST(CrossingChoice, ACrossingBesideAPileIsChosenOnlyWhenNoneHasRoom) {
  // A lane on x = 30 from y = 4 to 56 in a 60 x 60 m yard; a pile 6 m east of the lane's edge
  // at y = 7..9: Thor (9 m long) square to the lane there cannot stand clear of both.
  GridMap map(60, 60, 1.0);
  for (int i = 38; i < 44; ++i)
    for (int j = 7; j < 9; ++j) map.set(i, j, true);
  const VehicleParams thor;
  const FootprintChecker checker(map, thor);
  const Mover m = shuttle(Vec2(30.0, 4.0), Vec2(30.0, 56.0));
  // The machine comes from the south-west and goes south-east: the soonest crossing is in the
  // south.
  GapConfig c;
  c.machine = Vec2(10.0, 8.0);
  c.machine_speed = 1.4;
  c.goal = Vec2(55.0, 8.0);
  c.need_s = 15.0;
  LaneGaps g = laneGaps(MoverPath(m), 0.0, c);
  const double axle_off = 0.5 * m.width + 1.5 + thor.length_rear;
  markRoom(g, m, axle_off, 1.5, [&](const Pose2& p) { return checker.clearance(p, 3.0); });
  ASSERT_EQ(g.roomy.size(), g.s.size());
  for (std::size_t k = 0; k < g.s.size(); ++k) {
    const double y = 4.0 + g.s[k];
    // Beside the pile (within the machine's half width and 1.5 m of it): no room.
    if (y > 7.0 - 0.5 * thor.width - 1.4 && y < 9.0 + 0.5 * thor.width + 1.4) {
      EXPECT_FALSE(g.roomy[k]) << "y = " << y;
    }
    if (y > 9.0 + 0.5 * thor.width + 1.6 && y < 50.0) EXPECT_TRUE(g.roomy[k]) << "y = " << y;
  }
  // Without the rule the soonest crossing is beside the pile; with it, north of it.
  LaneGaps off = g;
  off.roomy.clear();
  const auto plain = bestCrossing(off, 3.0, {}, 1.0);
  ASSERT_TRUE(plain.has_value());
  EXPECT_LT(4.0 + *plain, 9.0 + 0.5 * thor.width + 1.4);
  const auto best = bestCrossing(g, 3.0, {}, 1.0);
  ASSERT_TRUE(best.has_value());
  EXPECT_GT(4.0 + *best, 9.0 + 0.5 * thor.width + 1.4);
  // No point with room: the gaps alone decide (as without the rule).
  LaneGaps none = g;
  none.roomy.assign(g.s.size(), false);
  EXPECT_EQ(bestCrossing(none, 3.0, {}, 1.0), plain);
}

TEST(CrossingChoice, LaneStretchesCoverTheLaneAndReachBeyondItsEnds) {
  Mover m;
  m.width = 3.0;
  m.path = {Vec2(0.0, 0.0), Vec2(0.0, 20.0), Vec2(20.0, 20.0)};
  const std::vector<SiteBox> all = laneStretch(m, -4.0, 44.0, 3.0);
  ASSERT_EQ(all.size(), 2u);
  // The first piece reaches 4 m below its start, the last 4 m beyond its end.
  EXPECT_NEAR(all[0].length, 24.0, 1e-9);
  EXPECT_NEAR(all[0].y, 8.0, 1e-9);
  EXPECT_NEAR(all[1].length, 24.0, 1e-9);
  EXPECT_NEAR(all[1].x, 12.0, 1e-9);
  // A stretch inside the first piece only.
  const std::vector<SiteBox> part = laneStretch(m, 5.0, 15.0, 5.0);
  ASSERT_EQ(part.size(), 1u);
  EXPECT_NEAR(part[0].y, 10.0, 1e-9);
  EXPECT_NEAR(part[0].length, 10.0, 1e-9);
  EXPECT_NEAR(part[0].width, 5.0, 1e-9);
}

TEST(MoverPath, AxesAreTheRectangleAtTheSameTime) {
  // axesAt() is at().box without trigonometry: the same rectangle at every time (shuttling,
  // turning a corner, standing before its start and after its end).
  Mover m;
  m.length = 9.0;
  m.width = 2.5;
  m.speed = 3.0;
  m.start_t = 5.0;
  m.path = {Vec2(1.0, 2.0), Vec2(40.0, 7.0), Vec2(40.0, 60.0), Vec2(-5.0, 61.0)};
  for (const bool loop : {true, false}) {
    m.loop = loop;
    const MoverPath path(m);
    for (double t = 0.0; t < 200.0; t += 0.37) {
      const OrientedBox b = path.at(t).box;
      const BoxAxes a = path.axesAt(t);
      EXPECT_NEAR((a.c - b.centre).norm(), 0.0, 1e-9) << t;
      // The same set: corners equal up to the order (the axes may point the other way).
      const OrientedBox probe{Vec2(20.0, 30.0), 0.3, 1.0, 1.0};
      EXPECT_NEAR(distance(BoxAxes(probe), a), distance(probe, b), 1e-9) << t;
    }
  }
}

TEST(MoverGuard, APlanThatPassesAPileInTheLaneClosely) {
  // Held-out corner 96042 (RTK): the crossing passed the fence 0.35 m off in a tight turn; a few
  // degrees of heading error made the follower's rule stop the machine in the lane, and the
  // truck on its published plan came. Where the plan passes the site this closely in a lane, the
  // machine may stand there: it crosses only when standing there is safe too.
  StraightPlan plan;
  const VehicleParams thor;
  const auto decideWithPileAt = [&](double pile_top) {
    // A pile east of the lane's edge (x 32-34), its north edge at y = pile_top (0.25 m cells).
    GridMap map(320, 160, 0.25, Vec2(-10.0, -20.0));
    const int top = static_cast<int>(std::lround((pile_top + 20.0) / 0.25));
    for (int i = 168; i < 176; ++i)
      for (int j = top - 4; j < top; ++j) map.set(i, j, true);
    const FootprintChecker site(map, thor);
    MoverGuard guard(thor, ControllerConfig{});
    guard.setPlan(plan.trajectory, plan.profile, &site);
    Mover m;
    m.length = 8.0;
    m.width = 3.0;
    m.speed = 2.0;
    m.path = {Vec2(30.0, 150.0), Vec2(30.0, -100.0)};  // far off now, coming south
    m.plan_known = true;
    MoverState s = moverAt(m, 0.0);
    s.id = 0;
    s.plan = m;
    guard.observe(0.0, {s});
    // Held at the last stop before the lane (its front 3 m short of the truck's edge).
    return guard.decide(0.0, at(19.5, 0.0), true);
  };
  // The pile 5 m beside the plan: a wide gap, the machine drives on.
  EXPECT_TRUE(decideWithPileAt(-6.0).drives());
  // The footprint's edge (1.275 m off the plan) 0.475 m off the pile: it holds.
  EXPECT_FALSE(decideWithPileAt(-1.75).drives());
}

TEST(MoverGuard, ASettleStopInTheLaneIsNoReasonToWait) {
  // Held-out shuttle 99019 (correlated GNSS, the truck's plan published): the target 5 m past the
  // lane put the settle stop (8 m before it) in the lane; the guard took it for a stop the
  // follower may make there and waited 600 s for a gap that could never come. The follower makes
  // no hold where the machine may not stand (Settle.NoHoldWhereTheMachineMayNotStand): the
  // crossing goes when the gap allows it.
  const StraightPlan plan(38.0, 9.5);
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  guard.setPlan(plan.trajectory, plan.profile);
  Mover m = publishedTruck(Vec2(30.0, 200.0), Vec2(30.0, -100.0));  // far off, coming south
  guard.observe(0.0, {withPlan(m)});
  MachineOnPlan standing = at(19.5, 0.0);  // held before the lane, its front 3 m short of it
  standing.sigma_m = 0.3;  // an uncertain estimate (k sigma): the follower would settle
  // The settle stop (rear axle at 30) is in the lane, the target (rear at 38) 4 m past its edge.
  EXPECT_LT(guard.corridorDistance(Pose2{30.0, 0.0, 0.0}, 0, 0.0), 0.0 + 1e-9);
  EXPECT_GT(guard.corridorDistance(Pose2{38.0, 0.0, 0.0}, 0, 0.0), 3.0);
  EXPECT_TRUE(guard.decide(0.0, standing, true).drives());
  // The truck 20 s from the crossing: no gap, it holds (the guard still looks).
  m.path = {Vec2(30.0, 40.0), Vec2(30.0, -100.0)};
  guard.observe(0.0, {withPlan(m)});
  EXPECT_FALSE(guard.decide(0.0, standing, true).drives());
}

TEST(MoverGuard, AMoverSeenOnThreeLinesMayTurnAnywhereInTheAreaItDrives) {
  // A circuit or a loader working an area (unseen probe yards, 25 December): the heading lines
  // and the track seen leave the middle of the area free, where the mover turns next. Seen on a
  // third line, the area the track spans is its corridor too.
  MoverGuard guard(VehicleParams{}, ControllerConfig{});
  const auto seen = [](const Vec2& c, const Vec2& v) {
    MoverState m;
    m.box = OrientedBox{c, std::atan2(v.y(), v.x()), 3.0, 1.5};
    m.velocity = v;
    m.id = 0;
    m.max_speed = 2.0;
    return m;
  };
  double t = 0.0;
  const auto drive = [&](const Vec2& from, const Vec2& to) {
    const Vec2 v = 2.0 * (to - from).normalized();
    for (double s = 0.0; s <= (to - from).norm(); s += 1.0, t += 0.5)
      guard.observe(t, {seen(from + s * (to - from).normalized(), v)});
  };
  const Pose2 inside{14.0, 45.0, 0.0};  // 15 m from the first and third lines, 14 m from the second
  drive(Vec2(0.0, 30.0), Vec2(40.0, 30.0));
  drive(Vec2(40.0, 30.0), Vec2(40.0, 60.0));
  EXPECT_TRUE(guard.mayStandAt(inside, t, 0.0)) << "two lines (a corner): their corridors only";
  drive(Vec2(40.0, 60.0), Vec2(28.0, 60.0));
  EXPECT_FALSE(guard.mayStandAt(inside, t, 0.0));
  EXPECT_TRUE(guard.mayStandAt(Pose2{-20.0, 45.0, 0.0}, t, 0.0)) << "outside the area";
}
