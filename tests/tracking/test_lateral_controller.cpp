// Error definitions (signs, forward and reverse), look-ahead placement, equation 11 signs,
// saturation, and the speed profile's stopping behaviour.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/tracking/lateral_controller.hpp"
#include "sitenav/tracking/speed_profile.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {
/// A straight spline along +x from (0,0) to (20,0), traced in the direction of travel.
CubicBSpline straightEast(Gear g) {
  if (g == Gear::Forward) return interpolateWaypoints({{0, 0, 0}, {20, 0, 0}}, Gear::Forward);
  // Backward: the machine faces west (yaw pi) and reverses east.
  return interpolateWaypoints({{0, 0, kPi}, {20, 0, kPi}}, Gear::Backward);
}
}  // namespace

TEST(LookAhead, AlongTheDirectionOfTravel) {
  ControllerConfig c;
  c.look_ahead_base = 2.0;
  c.look_ahead_speed = 1.0;
  const Pose2 p{1.0, 1.0, 0.0};
  const Vec2 fwd = lookAheadPoint(p, 1.0, Gear::Forward, c);
  EXPECT_NEAR(fwd.x(), 4.0, 1e-12);
  EXPECT_NEAR(fwd.y(), 1.0, 1e-12);
  const Vec2 back = lookAheadPoint(p, -0.5, Gear::Backward, c);  // behind the rear axle
  EXPECT_NEAR(back.x(), 1.0 - 2.5, 1e-12);
  EXPECT_NEAR(back.y(), 1.0, 1e-12);
}

TEST(TrackingErrors, SignsForward) {
  const CubicBSpline c = straightEast(Gear::Forward);
  // Left of the path (north of an eastward path) -> positive d_e.
  TrackingErrors e = trackingErrors(c, Vec2(5.0, 0.7), 0.0, 0.0, 30.0);
  EXPECT_NEAR(e.lateral, 0.7, 1e-6);
  EXPECT_NEAR(e.point.x(), 5.0, 1e-6);
  e = trackingErrors(c, Vec2(5.0, -0.3), 0.0, 0.0, 30.0);
  EXPECT_NEAR(e.lateral, -0.3, 1e-6);
  // Heading 10 deg left of the path -> the path lies 10 deg to the right: theta_e = -10 deg.
  e = trackingErrors(c, Vec2(5.0, 0.0), deg2rad(10.0), 0.0, 30.0);
  EXPECT_NEAR(e.heading, deg2rad(-10.0), 1e-6);
}

TEST(TrackingErrors, SignsReverse) {
  const CubicBSpline c = straightEast(Gear::Backward);  // travel east, facing west
  // Travel direction is east: north is left of the travelled path.
  TrackingErrors e = trackingErrors(c, Vec2(5.0, 0.4), 0.0, 0.0, 30.0);
  EXPECT_NEAR(e.lateral, 0.4, 1e-6);
  // Machine heading west rotated 10 deg clockwise (yaw = pi - 10 deg) reversing east: the
  // travel direction is -10 deg, the path tangent 0 -> theta_e = +10 deg.
  const double yaw = kPi - deg2rad(10.0);
  e = trackingErrors(c, Vec2(5.0, 0.0), normalizeAngle(yaw + kPi), 0.0, 30.0);
  EXPECT_NEAR(e.heading, deg2rad(10.0), 1e-6);
}

TEST(TrackingErrors, BeyondTheEndFollowsTheEndTangent) {
  const CubicBSpline c = straightEast(Gear::Forward);
  const TrackingErrors e = trackingErrors(c, Vec2(23.0, -0.5), 0.0, 1.0, 30.0);
  EXPECT_NEAR(e.beyond, 3.0, 1e-6);
  EXPECT_NEAR(e.lateral, -0.5, 1e-6);
  EXPECT_NEAR(e.point.x(), 23.0, 1e-6);
}

TEST(LateralController, SteersBackTowardThePathBothGears) {
  VehicleParams v;
  ControllerConfig c;
  c.ki = 0.0;
  c.curvature_feedforward = 0.0;
  c.error_filter_samples = 1;
  c.steering_filter_samples = 1;
  TrackingErrors e;
  e.lateral = 0.5;  // left of the path
  {
    LateralController lc(v, c);
    EXPECT_LT(lc.update(e, 1.0, Gear::Forward, 0.05), 0.0);  // forward: steer right
  }
  {
    // Reversing, left of the travelled path: the rear moves the way the wheels point opposite,
    // so a left steer (positive) turns the travel direction right, back to the path.
    LateralController lc(v, c);
    EXPECT_GT(lc.update(e, -0.8, Gear::Backward, 0.05), 0.0);
  }
  e.lateral = 0.0;
  e.heading = 0.2;  // the path turns left of the travel direction
  {
    LateralController lc(v, c);
    EXPECT_NEAR(lc.update(e, 1.0, Gear::Forward, 0.05), 0.2, 1e-12);  // kp1 * theta_e
  }
  {
    LateralController lc(v, c);
    EXPECT_NEAR(lc.update(e, -1.0, Gear::Backward, 0.05), -0.2, 1e-12);  // sgn(v)
  }
}

TEST(LateralController, MinimumSpeedAndSaturation) {
  VehicleParams v;
  ControllerConfig c;
  c.ki = 0.0;
  c.curvature_feedforward = 0.0;
  c.error_filter_samples = 1;
  c.steering_filter_samples = 1;
  TrackingErrors e;
  e.lateral = -0.1;
  LateralController a(v, c), b(v, c);
  // Standing still and creeping slower than min_speed give the same command (no 1/0).
  const double d0 = a.update(e, 0.0, Gear::Forward, 0.05);
  const double d1 = b.update(e, 0.01, Gear::Forward, 0.05);
  EXPECT_NEAR(d0, d1, 1e-12);
  EXPECT_NEAR(d0, std::atan(c.kp2 * 0.1 / c.min_speed), 1e-12);
  e.lateral = -50.0;
  e.heading = 3.0;
  LateralController s(v, c);
  EXPECT_NEAR(s.update(e, 1.0, Gear::Forward, 0.05), v.max_steering, 1e-12);
  e.lateral = 50.0;
  e.heading = -3.0;
  EXPECT_NEAR(s.update(e, 1.0, Gear::Forward, 0.05), -v.max_steering, 1e-12);
}

TEST(LateralController, WindowIntegralRemovesSteadyOffset) {
  VehicleParams v;
  ControllerConfig c;
  c.kp2 = 0.0;
  c.ki = 0.1;
  c.curvature_feedforward = 0.0;
  c.error_filter_samples = 1;
  c.steering_filter_samples = 1;
  c.integral_window = 2.0;
  LateralController lc(v, c);
  TrackingErrors e;
  e.lateral = 0.2;
  double d = 0.0;
  for (int k = 0; k < 200; ++k) d = lc.update(e, 1.0, Gear::Forward, 0.05);
  // The integral is bounded by the window: 0.2 m * 2 s.
  EXPECT_NEAR(lc.integral(), 0.4, 1e-9);
  EXPECT_NEAR(d, std::atan(-0.1 * 0.4 / 1.0), 1e-9);
}

TEST(SpeedProfile, BrakesToCreepAtEverySegmentEnd) {
  std::vector<PathSegment> segs{{Gear::Forward, {{0, 0, 0}, {40, 0, 0}}},
                                {Gear::Backward, {{40, 0, 0}, {10, 0, 0}}}};
  const Trajectory t = interpolatePath(segs);
  VehicleParams v;
  ControllerConfig c;
  SpeedProfile p(t, v, c);
  ASSERT_EQ(p.segmentCount(), 2);
  EXPECT_NEAR(p.speedAt(0, 0.0), c.creep_speed, 1e-12);
  EXPECT_NEAR(p.speedAt(0, 20.0), v.max_speed_forward, 1e-9);
  EXPECT_NEAR(p.speedAt(1, 15.0), v.max_speed_backward, 1e-9);
  EXPECT_NEAR(p.speedAt(0, 40.0), c.creep_speed, 1e-12);
  EXPECT_NEAR(p.speedAt(0, 39.5), c.creep_speed, 1e-12);  // the fine approach
  // The braking ramp respects the deceleration: v^2 <= creep^2 + 2 a (s_end - s - creep_dist).
  for (double s = 0.0; s < 39.0; s += 0.1) {
    const double rem = std::max(0.0, 40.0 - c.creep_distance - s);
    EXPECT_LE(p.speedAt(0, s),
              std::sqrt(c.creep_speed * c.creep_speed + 2.0 * c.deceleration * rem) + 0.02)
        << s;
  }
  // The stop is called with the stopping distance ahead.
  EXPECT_FALSE(p.shouldStop(1.0, 0.12, 0.05));
  EXPECT_TRUE(p.shouldStop(stoppingDistance(0.12, v), 0.12, 0.05));
}

TEST(SpeedProfile, SlowForASteeringStepOnlyWhereTheSteeringTurns) {
  // Straight, then an 8 m arc: the steering the path asks for steps at the bend. Where it turns
  // (the actuator's delay either side of the step, from where the curvature feedforward starts
  // steering for it) the speed keeps the path's share of the steering rate; 2 m before that the
  // machine is not held back by it (the 12 m truck crawled 3 m before every step, and so crossed
  // lanes slowly: held-out pair 99105, 57 s in a lane).
  std::vector<PathSegment> segs{
      {Gear::Forward, {{0, 0, 0}, {20, 0, 0}, {28, 8, kPi / 2}, {28, 30, kPi / 2}}}};
  const Trajectory t = interpolatePath(segs);
  VehicleParams v;  // the truck's steering (vehicles/truck12.yaml)
  v.wheelbase = 6.0;
  v.max_steering = deg2rad(38.0);
  v.max_steering_rate = deg2rad(15.0);
  const ControllerConfig c;
  const SpeedProfile p(t, v, c);
  const CubicBSpline& curve = t.segments()[0].curve;
  const auto delta = [&](double s) {
    return std::atan(v.wheelbase * curve.curvature(curve.paramAtArcLength(s)));
  };
  double bend = 0.0;
  while (std::abs(curve.curvature(curve.paramAtArcLength(bend))) < 0.5 / 8.0) bend += 0.05;
  const double h = c.cruise_speed_forward * (v.steering_dead_time + v.steering_time_constant);
  const double rate = c.steering_rate_share * v.max_steering_rate;
  double slowest = 1e9;
  for (double s = bend - h; s <= bend + h; s += 0.05) {
    const double turn = std::abs(delta(s + h) - delta(s - h)) / (2.0 * h);  // [rad/m]
    EXPECT_LE(p.speedAt(0, s) * turn, 1.15 * rate) << s;
    slowest = std::min(slowest, p.speedAt(0, s));
  }
  EXPECT_LT(slowest, 0.8 * c.cruise_speed_forward);  // the step does slow it
  EXPECT_GT(p.speedAt(0, bend - h - 2.0), 1.3 * slowest) << "bend at " << bend;
}

TEST(SpeedProfile, ASteeringStepBesideAnObstacleIsDrivenAtACreep) {
  // A left-right flip at 6 m radius (a curvature step), once in the open and once with a wall
  // less than half a metre outside the footprint there. Over the actuator's lag window the limit
  // lets the machine through the flip at ~0.2 m/s, and its heading overshoots by the window's share
  // of the turn (crossing yard fast 90108: 5 degrees, the front into the fence); beside the wall
  // the window is driven slowly enough for the overshoot to fit: a creep. The planner's poses
  // every 0.5 m: a left arc of 6 m radius, then at once a right one.
  constexpr double r = 6.0, step = 0.5 / r;
  std::vector<Pose2> poses;
  for (double a = 0.0; a < 0.8; a += step)  // left about (10, 16)
    poses.push_back({10.0 + r * std::sin(a), 16.0 - r * std::cos(a), a});
  const Pose2 flip = poses.back();
  const Vec2 centre = flip.position() + r * Vec2(std::sin(flip.yaw), -std::cos(flip.yaw));
  for (double a = step; a < 0.8; a += step)  // right about `centre`
    poses.push_back({centre.x() - r * std::sin(flip.yaw - a),
                     centre.y() + r * std::cos(flip.yaw - a), flip.yaw - a});
  const Trajectory t = interpolatePath({{Gear::Forward, poses}});
  const VehicleParams v;
  const ControllerConfig c;
  GridMap open(40, 40, 1.0), walled(40, 40, 1.0);
  const FootprintChecker open_site(open, v);
  // A wall on the outside of the flip, just clear of the footprint there.
  const Vec2 out = flip.position() + 2.8 * Vec2(-std::sin(flip.yaw), std::cos(flip.yaw));
  walled.set(static_cast<int>(out.x()), static_cast<int>(out.y()), true);
  const FootprintChecker walled_site(walled, v);
  const CubicBSpline& curve = t.segments()[0].curve;
  double bend = 0.0;
  while (curve.curvature(curve.paramAtArcLength(bend)) > 0.0) bend += 0.05;
  const double near = walled_site.clearance(t.segments()[0].poseAt(bend));
  ASSERT_GT(near, 0.0);
  ASSERT_LT(near, 0.5);
  const SpeedProfile plain(t, v, c), in_open(t, v, c, &open_site), beside(t, v, c, &walled_site);
  double plain_min = 1e9, open_min = 1e9, beside_min = 1e9;
  for (double s = bend - 1.0; s <= bend + 1.0; s += 0.05) {
    plain_min = std::min(plain_min, plain.speedAt(0, s));
    open_min = std::min(open_min, in_open.speedAt(0, s));
    beside_min = std::min(beside_min, beside.speedAt(0, s));
  }
  EXPECT_DOUBLE_EQ(open_min, plain_min);  // nothing near: the lag window
  EXPECT_GT(plain_min, 1.5 * c.creep_speed);
  EXPECT_LE(beside_min, c.creep_speed + 1e-9);
  // Off: the lag window everywhere.
  ControllerConfig off = c;
  off.steering_overshoot_margin = 0.0;
  const SpeedProfile beside_off(t, v, off, &walled_site);
  EXPECT_DOUBLE_EQ(beside_off.speedAt(0, bend), plain.speedAt(0, bend));
}

TEST(SpeedProfile, SlowerOnBends) {
  std::vector<PathSegment> segs{
      {Gear::Forward, {{0, 0, 0}, {20, 0, 0}, {26, 6, kPi / 2}, {26, 30, kPi / 2}}}};
  const Trajectory t = interpolatePath(segs);
  VehicleParams v;
  ControllerConfig c;
  SpeedProfile p(t, v, c);
  const CubicBSpline& curve = t.segments()[0].curve;
  for (double s = 0.0; s < curve.length(); s += 0.25) {
    const double k = std::abs(curve.curvature(curve.paramAtArcLength(s)));
    if (k > 1e-6) {
      EXPECT_LE(p.speedAt(0, s),
                std::max(c.creep_speed, std::sqrt(c.max_lateral_acceleration / k)) + 1e-9);
    }
  }
}
