// The simulated machine: bicycle geometry and the docs/FORMATS.md, "Vehicle" actuators.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/simulation/vehicle_model.hpp"

using namespace sitenav;

namespace {
VehicleParams idealSteering() {
  VehicleParams p;
  p.steering_dead_time = 0.0;
  p.steering_time_constant = 0.0;
  p.max_steering_rate = 100.0;
  return p;
}
}  // namespace

TEST(VehicleModel, StraightLineAtConstantSpeed) {
  VehicleParams p;
  p.speed_time_constant = 0.0;
  p.max_acceleration = 1e6;
  VehicleModel m(p, 0.01);
  m.reset(Pose2{1.0, 2.0, deg2rad(30.0)});
  for (int i = 0; i < 1000; ++i) m.step({1.0, 0.0});
  const Pose2 q = m.state().pose;
  // 10 s at 1 m/s (the first step averages 0 and 1 m/s: 0.005 m short).
  EXPECT_NEAR(q.x, 1.0 + 9.995 * std::cos(deg2rad(30.0)), 1e-9);
  EXPECT_NEAR(q.y, 2.0 + 9.995 * std::sin(deg2rad(30.0)), 1e-9);
  EXPECT_NEAR(m.state().distance, 9.995, 1e-9);
}

TEST(VehicleModel, SteadyStateCircleRadiusIsWheelbaseOverTanDelta) {
  const VehicleParams p = idealSteering();
  for (double delta_deg : {10.0, -20.0, 30.0}) {
    for (double v : {1.0, -0.8}) {
      VehicleModel m(p, 0.01);
      m.reset(Pose2{0, 0, 0}, v > 0 ? Gear::Forward : Gear::Backward);
      const double delta = deg2rad(delta_deg);
      // Let speed and steering settle, then record the circle.
      for (int i = 0; i < 1500; ++i) m.step({v, delta});
      double minx = 1e9, maxx = -1e9, miny = 1e9, maxy = -1e9;
      for (int i = 0; i < 12000; ++i) {
        m.step({v, delta});
        const Pose2& q = m.state().pose;
        minx = std::min(minx, q.x);
        maxx = std::max(maxx, q.x);
        miny = std::min(miny, q.y);
        maxy = std::max(maxy, q.y);
      }
      const double r = p.wheelbase / std::tan(std::abs(delta));
      EXPECT_NEAR((maxx - minx) / 2.0, r, 1e-3) << delta_deg << " " << v;
      EXPECT_NEAR((maxy - miny) / 2.0, r, 1e-3) << delta_deg << " " << v;
    }
  }
}

TEST(VehicleModel, ArcIntegrationIndependentOfStep) {
  VehicleParams q = idealSteering();
  q.speed_time_constant = 0.0;
  q.max_acceleration = 1e9;
  q.max_steering_rate = 1e9;
  const double w = 1.0 * std::tan(0.3) / q.wheelbase;  // yaw rate at 1 m/s [rad/s]
  const double r = 1.0 / w;
  for (double dt : {0.001, 0.01, 0.05, 0.2}) {
    VehicleModel m(q, dt);
    m.reset({});
    m.step({1.0, 0.3});  // the transient is one step
    const Pose2 p0 = m.state().pose;
    const int n = static_cast<int>(std::lround(2.0 / dt));
    for (int i = 0; i < n; ++i) m.step({1.0, 0.3});
    const Pose2 p1 = m.state().pose;
    // Exact arc: the same yaw change and chord for any step size.
    EXPECT_NEAR(normalizeAngle(p1.yaw - p0.yaw), w * 2.0, 1e-9) << dt;
    EXPECT_NEAR((p1.position() - p0.position()).norm(), 2.0 * r * std::sin(w), 1e-9) << dt;
  }
}

TEST(VehicleModel, SteeringDeadTimeDelaysResponse) {
  VehicleParams p;  // dead time 0.2 s
  VehicleModel m(p, 0.01);
  EXPECT_NEAR(m.effectiveDeadTime(), 0.2, 1e-12);
  m.reset({});
  for (int i = 0; i < 20; ++i) {
    m.step({0.0, 0.3});
    EXPECT_EQ(m.state().steering, 0.0) << "step " << i;
  }
  m.step({0.0, 0.3});
  EXPECT_GT(m.state().steering, 0.0);
}

TEST(VehicleModel, SteeringRateLimitAndSaturation) {
  VehicleParams p;
  p.steering_dead_time = 0.0;
  p.steering_time_constant = 0.01;  // fast lag: the rate limit dominates
  VehicleModel m(p, 0.01);
  m.reset({});
  double prev = 0.0;
  for (int i = 0; i < 300; ++i) {
    m.step({0.0, 1.0});  // far beyond the 30 deg limit
    const double s = m.state().steering;
    EXPECT_LE(s - prev, p.max_steering_rate * 0.01 + 1e-12);
    EXPECT_LE(s, p.max_steering + 1e-12);
    prev = s;
  }
  EXPECT_NEAR(m.state().steering, p.max_steering, 1e-12);
  // 30 deg at 20 deg/s takes 1.5 s: after 1.0 s it must be at 20 deg.
  m.reset({});
  for (int i = 0; i < 100; ++i) m.step({0.0, 1.0});
  EXPECT_NEAR(m.state().steering, deg2rad(20.0), 1e-9);
}

TEST(VehicleModel, SteeringFirstOrderLag) {
  VehicleParams p;
  p.steering_dead_time = 0.0;
  p.max_steering_rate = 100.0;
  VehicleModel m(p, 0.001);
  m.reset({});
  for (int i = 0; i < 300; ++i) m.step({0.0, 0.2});  // one time constant
  EXPECT_NEAR(m.state().steering, 0.2 * (1.0 - std::exp(-1.0)), 2e-4);
}

TEST(VehicleModel, SpeedLagAndAccelerationLimit) {
  VehicleParams p;
  VehicleModel m(p, 0.01);
  m.reset({});
  double prev = 0.0;
  for (int i = 0; i < 1000; ++i) {
    m.step({1.4, 0.0});
    EXPECT_LE(m.state().speed - prev, p.max_acceleration * 0.01 + 1e-12);
    prev = m.state().speed;
  }
  EXPECT_NEAR(m.state().speed, 1.4, 1e-3);
  for (int i = 0; i < 1000; ++i) m.step({5.0, 0.0});
  EXPECT_NEAR(m.state().speed, p.max_speed_forward, 1e-9);  // capped
}

TEST(VehicleModel, GearChangesOnlyAtStandstill) {
  VehicleParams p;
  VehicleModel m(p, 0.01);
  m.reset({});
  for (int i = 0; i < 500; ++i) m.step({1.0, 0.0});
  ASSERT_GT(m.state().speed, 0.9);
  bool was_zero = false;
  for (int i = 0; i < 2000; ++i) {
    m.step({-0.8, 0.0});
    const auto& s = m.state();
    if (s.gear == Gear::Backward) {
      EXPECT_TRUE(was_zero || s.speed == 0.0);
    } else {
      EXPECT_GE(s.speed, 0.0);
    }
    if (s.speed == 0.0) was_zero = true;
  }
  EXPECT_TRUE(was_zero);
  EXPECT_EQ(m.state().gear, Gear::Backward);
  EXPECT_NEAR(m.state().speed, -0.8, 1e-3);
}

TEST(VehicleModel, NonFiniteCommandsAreHarmless) {
  VehicleModel m({}, 0.01);
  m.reset({});
  for (int i = 0; i < 100; ++i) m.step({std::nan(""), std::nan("")});
  EXPECT_TRUE(std::isfinite(m.state().pose.x));
  EXPECT_EQ(m.state().speed, 0.0);
  EXPECT_THROW(VehicleModel({}, 0.0), std::invalid_argument);
}
