// The EKF: prediction model, corrections, gating with recovery, yaw wrap-around, bias,
// and statistical consistency (NEES) over seeded runs with the simulated sensors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sitenav/localization/ekf.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

namespace sitenav {
namespace {

EkfNoise noiseOf(const SensorConfig& s) {
  EkfNoise n;
  n.gps_sigma = s.gps_sigma_m;
  n.yaw_sigma = deg2rad(s.imu_yaw_sigma_deg);
  n.speed_sigma = s.odometry_speed_sigma;
  n.gyro_sigma = s.gyro_sigma;
  return n;
}

TEST(Ekf, PredictFollowsAConstantTurnExactly) {
  EkfConfig cfg;
  EkfNoise noise;
  EkfLocalizer ekf(noise, cfg);
  ekf.reset(0.0, Pose2{0, 0, 0}, Eigen::Matrix3d::Identity() * 1e-4);
  // A circle of radius 10 m at 1 m/s: after a quarter turn the rear axle is at (10, 10).
  const double w = 0.1, v = 1.0;
  ekf.onOdometry(0.0, v, w);
  const double T = (kPi / 2) / w;
  const int n = 1000;
  for (int k = 1; k <= n; ++k) ekf.onOdometry(T * k / n, v, w);
  const Estimate e = ekf.estimate(T);
  EXPECT_NEAR(e.pose.x, 10.0, 1e-6);
  EXPECT_NEAR(e.pose.y, 10.0, 1e-6);
  EXPECT_NEAR(e.pose.yaw, kPi / 2, 1e-9);
  // Uncertainty grows while only odometry drives it.
  EXPECT_GT(e.covariance(0, 0), 1e-4);
}

TEST(Ekf, EstimateExtrapolatesWithoutChangingTheFilter) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{0, 0, 0});
  ekf.onOdometry(0.0, 2.0, 0.0);
  const Estimate a = ekf.estimate(0.5);
  EXPECT_NEAR(a.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(a.speed, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(ekf.state()(0), 0.0);  // const query
  EXPECT_GT(a.covariance(0, 0), ekf.covariance()(0, 0));
  EXPECT_DOUBLE_EQ(ekf.estimate(0.0).pose.x, 0.0);
}

TEST(Ekf, StandingStillAveragesTheFixes) {
  SensorConfig s;
  s.gps_sigma_m = 5.0;
  SensorSimulator sensors(s, 42);
  EkfLocalizer ekf(noiseOf(s));
  const Pose2 truth{20.0, -7.0, 0.3};
  ekf.reset(0.0, truth);
  sensors.reset(0.0);
  for (int k = 0; k <= 6000; ++k) sensors.update(k * 0.01, truth, 0.0, 0.0, ekf);  // 60 s
  const Estimate e = ekf.estimate(60.0);
  const double err = (e.pose.position() - truth.position()).norm();
  // 600 fixes of 5 m: about 0.2 m per axis; a generous 4-sigma bound for one seed.
  EXPECT_LT(err, 1.2);
  EXPECT_LT(std::sqrt(e.covariance(0, 0)), 0.5);
  EXPECT_EQ(ekf.stats().gps_rejected, 0);
  EXPECT_EQ(ekf.stats().gps_accepted, 601);
}

TEST(Ekf, ZeroVelocityFreezesPoseAndHeading) {
  // A standing machine: odometry reads only noise, the gyro only noise. With the zero-velocity
  // update the pose stays where it is and the heading variance hardly grows; without it the
  // speed and gyro noise (and the bias uncertainty) are integrated into pose and heading.
  SensorConfig s;  // default odometry 0.02 m/s, gyro 0.002 rad/s
  const Pose2 truth{3.0, 4.0, 0.5};
  double growth[2] = {0.0, 0.0};
  for (const bool zupt : {true, false}) {
    EkfConfig cfg;
    cfg.zero_velocity_samples = zupt ? 25 : 0;
    EkfLocalizer ekf(noiseOf(s), cfg);
    ekf.reset(0.0, truth);
    NormalStream n(7);
    const double var0 = ekf.covariance()(2, 2);
    for (int k = 1; k <= 3000; ++k)  // 60 s of odometry at 50 Hz, no GPS or IMU
      ekf.onOdometry(k * 0.02, s.odometry_speed_sigma * n(), s.gyro_sigma * n());
    const Estimate e = ekf.estimate(60.0);
    growth[zupt ? 0 : 1] = ekf.covariance()(2, 2) - var0;
    if (zupt) {
      // Only the window's first samples and the rare noisy ones (mean or sample beyond the
      // limits) count as moving.
      EXPECT_GT(ekf.stats().standstill_samples, 2800);
      EXPECT_LT((e.pose.position() - truth.position()).norm(), 0.01);
      EXPECT_LT(std::abs(e.pose.yaw - truth.yaw), 2e-3);
    } else {
      EXPECT_FALSE(ekf.standing());
      EXPECT_EQ(ekf.stats().standstill_samples, 0);
    }
  }
  EXPECT_GT(growth[1], 1e-3);  // 60 s of bias uncertainty 0.001 rad/s
  EXPECT_LT(growth[0], 0.01 * growth[1]);
}

TEST(Ekf, CreepingIsNotStanding) {
  // 0.12 m/s (the follower's creep) with 0.02 m/s odometry noise never averages to a standstill,
  // and the start of a drive ends a standstill within a few samples.
  SensorConfig s;
  EkfLocalizer ekf(noiseOf(s));
  ekf.reset(0.0, Pose2{});
  NormalStream n(11);
  int k = 1;
  for (; k <= 100; ++k) ekf.onOdometry(k * 0.02, s.odometry_speed_sigma * n(), 0.0);
  EXPECT_TRUE(ekf.standing());
  int moving_after = -1;
  for (int i = 0; i < 1000; ++i, ++k) {
    ekf.onOdometry(k * 0.02, 0.12 + s.odometry_speed_sigma * n(), 0.0);
    if (!ekf.standing() && moving_after < 0) moving_after = i;
    if (i > 30) {
      ASSERT_FALSE(ekf.standing()) << "sample " << i;
    }
  }
  EXPECT_GE(moving_after, 0);
  EXPECT_LE(moving_after, 3);
  // 20 s at 0.12 m/s: 2.4 m driven and estimated.
  EXPECT_NEAR(ekf.estimate(k * 0.02).pose.x, 2.4, 0.1);
}

TEST(Ekf, StandingShrinksThePositionCovarianceBelowTheDrivingLevel) {
  // Slip is a per-distance model error: standing, the fixes average the position down like
  // 1/sqrt(N); a per-time random walk of the same size would hold it at (q R / f)^(1/4).
  SensorConfig s;
  s.gps_sigma_m = 1.0;
  const Pose2 truth{0.0, 0.0, 0.0};
  auto sigmaAfter = [&](const EkfConfig& cfg, double t_end) {
    SensorSimulator sensors(s, 5);
    EkfLocalizer ekf(noiseOf(s), cfg);
    ekf.reset(0.0, truth);
    sensors.reset(0.0);
    const int steps = static_cast<int>(t_end / 0.01);
    for (int k = 0; k <= steps; ++k) sensors.update(k * 0.01, truth, 0.0, 0.0, ekf);
    return std::sqrt(ekf.covariance()(0, 0));
  };
  const double per_distance = sigmaAfter(EkfConfig{}, 60.0);
  EkfConfig per_time;
  per_time.position_random_walk = 0.01;
  per_time.position_random_walk_per_m = 0.0;
  const double with_time_walk = sigmaAfter(per_time, 60.0);
  EXPECT_NEAR(per_distance, 1.0 / std::sqrt(601.0 + 1.0), 0.004);  // 601 fixes + the prior
  EXPECT_GT(with_time_walk, 0.05);
  EXPECT_LT(per_distance, 0.75 * with_time_walk);
}

TEST(Ekf, GateRejectsAnOutlier) {
  EkfLocalizer ekf(EkfNoise{});  // GPS sigma 1 m
  ekf.reset(0.0, Pose2{0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01);
  ekf.onGps(0.1, Vec2(0.3, -0.2));
  ASSERT_EQ(ekf.stats().gps_accepted, 1);
  const EkfLocalizer::State before = ekf.state();
  ekf.onGps(0.2, Vec2(30.0, 0.0));  // 30 sigma away
  EXPECT_EQ(ekf.stats().gps_rejected, 1);
  EXPECT_GT(ekf.lastGpsMahalanobis2(), EkfConfig{}.gate_chi2);
  EXPECT_DOUBLE_EQ(ekf.state()(0), before(0));
  EXPECT_DOUBLE_EQ(ekf.state()(1), before(1));
  ekf.onGps(0.3, Vec2(-0.1, 0.1));  // a good fix afterwards is used again
  EXPECT_EQ(ekf.stats().gps_accepted, 2);
}

TEST(Ekf, RecoversFromARunOfRejectedFixes) {
  // The machine was "kidnapped" 40 m away: every fix is outside the gate. After
  // gate_recovery_count rejections in a row the filter must jump and then track the fixes.
  EkfConfig cfg;
  cfg.gate_recovery_count = 5;
  EkfLocalizer ekf(EkfNoise{}, cfg);
  ekf.reset(0.0, Pose2{0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01);
  const Vec2 real(40.0, 0.0);
  for (int k = 1; k <= 30; ++k) ekf.onGps(0.1 * k, real);
  EXPECT_EQ(ekf.stats().gps_rejected, 5);
  EXPECT_GE(ekf.stats().gps_recovered, 1);
  EXPECT_NEAR(ekf.estimate(3.0).pose.x, 40.0, 0.5);
}

TEST(Ekf, RecoveryCanBeDisabled) {
  EkfConfig cfg;
  cfg.gate_recovery_count = 0;
  EkfLocalizer ekf(EkfNoise{}, cfg);
  ekf.reset(0.0, Pose2{0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01);
  for (int k = 1; k <= 30; ++k) ekf.onGps(0.1 * k, Vec2(40.0, 0.0));
  EXPECT_EQ(ekf.stats().gps_rejected, 30);
  EXPECT_NEAR(ekf.estimate(3.0).pose.x, 0.0, 1e-9);
}

TEST(Ekf, YawCorrectionWrapsAroundPi) {
  EkfNoise noise;
  noise.yaw_sigma = deg2rad(2.0);
  EkfLocalizer ekf(noise);
  ekf.reset(0.0, Pose2{0, 0, kPi - 0.01}, Eigen::Vector3d(1, 1, 0.01).asDiagonal());
  // Measurements just across the cut: -pi + 0.02 is 0.03 rad from the estimate, not 6.25.
  for (int k = 1; k <= 50; ++k) ekf.onImuYaw(0.02 * k, -kPi + 0.02);
  const double yaw = ekf.estimate(1.0).pose.yaw;
  EXPECT_NEAR(std::abs(normalizeAngle(yaw - (-kPi + 0.02))), 0.0, 2e-3);
  EXPECT_GT(std::abs(yaw), 3.1);  // still pointing west
  EXPECT_EQ(ekf.stats().yaw_rejected, 0);
  EXPECT_LE(yaw, kPi);
  EXPECT_GT(yaw, -kPi);
}

TEST(Ekf, EstimatesAConstantGyroBias) {
  SensorConfig s;
  s.gyro_bias = 0.01;  // 0.57 deg/s: 34 deg a minute if uncorrected
  SensorSimulator sensors(s, 7);
  EkfLocalizer ekf(noiseOf(s));
  ekf.reset(0.0, Pose2{});
  Pose2 truth;
  const double v = 1.0;
  for (int k = 0; k <= 12000; ++k) {  // 120 s, straight and then a slow S
    const double t = k * 0.01;
    const double w = 0.05 * std::sin(0.1 * t);
    sensors.update(t, truth, v, w, ekf);
    truth.x += v * 0.01 * std::cos(truth.yaw + 0.5 * w * 0.01);
    truth.y += v * 0.01 * std::sin(truth.yaw + 0.5 * w * 0.01);
    truth.yaw = normalizeAngle(truth.yaw + w * 0.01);
  }
  EXPECT_NEAR(ekf.gyroBias(), 0.01, 0.002);
}

TEST(Ekf, ThreeStateVariantKeepsZeroBias) {
  EkfConfig cfg;
  cfg.estimate_gyro_bias = false;
  EkfLocalizer ekf(EkfNoise{}, cfg);
  ekf.reset(0.0, Pose2{});
  for (int k = 1; k <= 100; ++k) {
    ekf.onOdometry(0.02 * k, 1.0, 0.02);
    ekf.onImuYaw(0.02 * k, 0.0);
  }
  EXPECT_DOUBLE_EQ(ekf.gyroBias(), 0.0);
  EXPECT_DOUBLE_EQ(ekf.covariance()(3, 3), 0.0);
}

/// One seeded run along an S-shaped drive; returns the NEES of (x, y, yaw) at the checkpoints.
void neesRun(std::uint64_t seed, const SensorConfig& s, const EkfConfig& cfg,
             const std::vector<double>& checkpoints, std::vector<double>& nees_sum) {
  SensorSimulator sensors(s, seed);
  EkfLocalizer ekf(noiseOf(s), cfg);
  // Initial estimate drawn from the initial covariance, as the filter assumes.
  NormalStream n(mixSeed(seed, 999));
  const double sp = s.gps_sigma_m, sy = deg2rad(s.imu_yaw_sigma_deg);
  Pose2 truth{0, 0, 0.2};
  ekf.reset(0.0, Pose2{truth.x + sp * n(), truth.y + sp * n(), truth.yaw + sy * n()});
  sensors.reset(0.0);
  const double dt = 0.01;
  std::size_t next = 0;
  for (int k = 0; next < checkpoints.size(); ++k) {
    const double t = k * dt;
    const double v = 1.2;
    const double w = 0.08 * std::sin(0.15 * t);
    sensors.update(t, truth, v, w, ekf);
    if (std::abs(t - checkpoints[next]) < 0.5 * dt) {
      const Estimate e = ekf.estimate(t);
      Eigen::Vector3d err(e.pose.x - truth.x, e.pose.y - truth.y,
                          normalizeAngle(e.pose.yaw - truth.yaw));
      nees_sum[next] += err.dot(e.covariance.inverse() * err);
      ++next;
    }
    // Exact arc of the unicycle for the truth.
    const double th = truth.yaw + 0.5 * w * dt;
    const double chord = std::abs(w) > 1e-12 ? 2.0 * v / w * std::sin(0.5 * w * dt) : v * dt;
    truth.x += chord * std::cos(th);
    truth.y += chord * std::sin(th);
    truth.yaw = normalizeAngle(truth.yaw + w * dt);
  }
}

TEST(Ekf, NeesIsConsistentWhenTheModelMatches) {
  // With the filter's model equal to the truth (no slip, no model-error random walks), the
  // average NEES over M runs times M is chi-square with 3M degrees of freedom.
  SensorConfig s;
  s.gps_sigma_m = 2.0;
  EkfConfig cfg;
  cfg.position_random_walk = 0.0;
  cfg.position_random_walk_per_m = 0.0;
  cfg.yaw_random_walk = 0.0;
  cfg.yaw_random_walk_per_m = 0.0;
  cfg.gyro_bias_random_walk = 0.0;
  cfg.speed_scale_sigma = 0.0;
  cfg.initial_gyro_bias_sigma = 1e-6;
  const std::vector<double> checkpoints{1.0, 5.0, 20.0, 40.0};
  const int M = 60;
  std::vector<double> sum(checkpoints.size(), 0.0);
  for (int r = 0; r < M; ++r) neesRun(mixSeed(2024, r), s, cfg, checkpoints, sum);
  // chi2(180) two-sided 99 %: [136.0, 232.1] -> mean NEES in [2.27, 3.87].
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    const double mean = sum[i] / M;
    EXPECT_GT(mean, 2.27) << "t = " << checkpoints[i];
    EXPECT_LT(mean, 3.87) << "t = " << checkpoints[i];
  }
}

TEST(Ekf, DefaultTuningIsNotOverconfident) {
  // The defaults add model error the simulated truth does not have: the filter may be
  // conservative (NEES below 3) but must not be overconfident, also with a 4-state bias.
  SensorConfig s;
  s.gps_sigma_m = 5.0;
  s.gyro_bias = 0.0;
  const std::vector<double> checkpoints{2.0, 10.0, 30.0, 60.0};
  const int M = 40;
  std::vector<double> sum(checkpoints.size(), 0.0);
  for (int r = 0; r < M; ++r) neesRun(mixSeed(77, r), s, EkfConfig{}, checkpoints, sum);
  // chi2(120) upper 99.5 %: 163.6 -> mean NEES < 4.09.
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    EXPECT_LT(sum[i] / M, 4.09) << "t = " << checkpoints[i];
    EXPECT_GT(sum[i] / M, 0.3) << "t = " << checkpoints[i];  // and not uselessly pessimistic
  }
}

}  // namespace
}  // namespace sitenav
