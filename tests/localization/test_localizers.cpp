// Exact and Simple (the paper's) localizers, and the mode names.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/localization/exact_localizer.hpp"
#include "sitenav/localization/localizer.hpp"
#include "sitenav/localization/sensor_config.hpp"
#include "sitenav/localization/simple_localizer.hpp"

namespace sitenav {
namespace {

TEST(LocalizationMode, NamesRoundTrip) {
  for (auto m : {LocalizationMode::Exact, LocalizationMode::Simple, LocalizationMode::Ekf}) {
    auto back = localizationModeFromString(toString(m));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, m);
  }
  EXPECT_FALSE(localizationModeFromString("EKF").has_value());
  EXPECT_FALSE(localizationModeFromString("").has_value());
}

TEST(LocalizationMode, FactoryMakesEachMode) {
  for (auto m : {LocalizationMode::Exact, LocalizationMode::Simple, LocalizationMode::Ekf}) {
    auto loc = makeLocalizer(m, 1.0, deg2rad(0.25));
    ASSERT_NE(loc, nullptr);
    loc->reset(0.0, Pose2{3.0, 4.0, 1.0});
    const Estimate e = loc->estimate(0.0);
    EXPECT_DOUBLE_EQ(e.pose.x, 3.0);
    EXPECT_DOUBLE_EQ(e.pose.y, 4.0);
    EXPECT_DOUBLE_EQ(e.pose.yaw, 1.0);
    EXPECT_TRUE(e.valid);
  }
}

TEST(ExactLocalizer, ReturnsTruthAndExtrapolatesBetweenSteps) {
  ExactLocalizer loc;
  loc.reset(0.0, Pose2{});
  loc.onTruth(1.0, Pose2{10.0, 5.0, kPi / 2}, 2.0);
  Estimate e = loc.estimate(1.0);
  EXPECT_DOUBLE_EQ(e.pose.x, 10.0);
  EXPECT_DOUBLE_EQ(e.pose.y, 5.0);
  EXPECT_DOUBLE_EQ(e.speed, 2.0);
  EXPECT_TRUE(e.covariance.isZero());
  e = loc.estimate(1.5);  // 0.5 s at 2 m/s heading north
  EXPECT_NEAR(e.pose.x, 10.0, 1e-12);
  EXPECT_NEAR(e.pose.y, 6.0, 1e-12);
  // GPS and IMU are ignored.
  loc.onGps(1.6, Vec2(100, 100));
  loc.onImuYaw(1.6, 0.0);
  EXPECT_NEAR(loc.estimate(1.0).pose.x, 10.0, 1e-12);
}

TEST(SimpleLocalizer, InitialPoseUntilTheFirstFix) {
  SimpleLocalizer loc(2.0, deg2rad(1.0));
  loc.reset(0.0, Pose2{1.0, 2.0, 0.5});
  loc.onOdometry(0.02, 0.7, 0.1);
  Estimate e = loc.estimate(0.5);
  EXPECT_DOUBLE_EQ(e.pose.x, 1.0);
  EXPECT_DOUBLE_EQ(e.pose.y, 2.0);
  EXPECT_DOUBLE_EQ(e.pose.yaw, 0.5);
  EXPECT_DOUBLE_EQ(e.speed, 0.7);
  // No fix since the start while the odometry says 0.7 m/s from 0.02 s on: the sigma grows by
  // the distance driven since, 0.7 x 0.48 m.
  const double grown = 2.0 + 0.7 * 0.48;
  EXPECT_NEAR(e.covariance(0, 0), grown * grown, 1e-12);
  EXPECT_NEAR(e.covariance(1, 1), grown * grown, 1e-12);
  EXPECT_NEAR(e.covariance(2, 2), deg2rad(1.0) * deg2rad(1.0), 1e-15);
  EXPECT_NEAR(e.fix_age_s, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(loc.estimate(0.02).covariance(0, 0), 4.0);  // a fresh "fix" (the start pose)
}

TEST(SimpleLocalizer, AnOutageKeepsTheDistanceDrivenAfterTheMachineStops) {
  SimpleLocalizer loc(0.02, deg2rad(0.25));
  loc.reset(0.0, Pose2{});
  loc.onGps(0.1, Vec2(0.0, 0.0));
  loc.onOdometry(0.1, 2.0, 0.0);
  loc.onOdometry(1.1, 0.0, 0.0);  // drove 2 m without a fix, then stopped
  const Estimate e = loc.estimate(5.0);
  EXPECT_NEAR(std::sqrt(e.covariance(0, 0)), 2.02, 1e-12);  // standing does not make it current
  EXPECT_NEAR(e.fix_age_s, 4.9, 1e-12);
  loc.onGps(5.1, Vec2(2.0, 0.0));
  EXPECT_NEAR(std::sqrt(loc.estimate(5.1).covariance(0, 0)), 0.02, 1e-12);
  EXPECT_NEAR(loc.estimate(5.1).fix_age_s, 0.0, 1e-12);
}

TEST(SimpleLocalizer, EqualsTheLatestFixAndYaw) {
  SimpleLocalizer loc(1.0, deg2rad(0.25));
  loc.reset(0.0, Pose2{});
  loc.onGps(0.1, Vec2(5.0, 6.0));
  loc.onImuYaw(0.12, 3.0);
  loc.onGps(0.2, Vec2(7.0, -1.0));
  loc.onOdometry(0.21, -0.4, 0.0);
  const Estimate e = loc.estimate(0.3);
  EXPECT_DOUBLE_EQ(e.pose.x, 7.0);  // no extrapolation: the paper's follower read the raw fix
  EXPECT_DOUBLE_EQ(e.pose.y, -1.0);
  EXPECT_DOUBLE_EQ(e.pose.yaw, 3.0);
  EXPECT_DOUBLE_EQ(e.speed, -0.4);
  loc.onImuYaw(0.3, 3.5);  // wrapped to (-pi, pi]
  EXPECT_NEAR(loc.estimate(0.3).pose.yaw, 3.5 - 2 * kPi, 1e-12);
}

TEST(SimpleLocalizer, FactoryUsesTheSensorSigmas) {
  SensorConfig s;
  s.gps_sigma_m = 5.0;
  s.imu_yaw_sigma_deg = 20.0;
  auto loc = makeLocalizer(LocalizationMode::Simple, s);
  loc->reset(0.0, Pose2{});
  const Estimate e = loc->estimate(0.0);
  EXPECT_DOUBLE_EQ(e.covariance(0, 0), 25.0);
  EXPECT_NEAR(e.covariance(2, 2), deg2rad(20.0) * deg2rad(20.0), 1e-12);
}

}  // namespace
}  // namespace sitenav
