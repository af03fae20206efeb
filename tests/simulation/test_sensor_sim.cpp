// The simulated sensors: configuration checks, rates, noise statistics, Gauss-Markov
// correlation, scale error and bias, and reproducibility from the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "sitenav/localization/localizer.hpp"
#include "sitenav/localization/sensor_config.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

namespace sitenav {
namespace {

/// Records every measurement it receives.
struct Recorder final : Localizer {
  struct Odo {
    double t, v, w;
  };
  std::vector<GpsFix> gps;
  std::vector<std::pair<double, double>> yaw;
  std::vector<Odo> odo;
  void reset(double, const Pose2&) override {}
  void onGps(double t, const Vec2& p) override { gps.push_back({t, p}); }
  void onImuYaw(double t, double y) override { yaw.emplace_back(t, y); }
  void onOdometry(double t, double v, double w) override { odo.push_back({t, v, w}); }
  Estimate estimate(double t) const override {
    Estimate e;
    e.time = t;
    return e;
  }
};

Recorder drive(const SensorConfig& c, std::uint64_t seed, double seconds, const Pose2& truth,
               double v = 0.0, double w = 0.0, double dt = 0.01) {
  SensorSimulator sim(c, seed);
  Recorder r;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k <= n; ++k) sim.update(k * dt, truth, v, w, r);
  return r;
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}
double stddev(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}
double autocorr(const std::vector<double>& x, std::size_t lag) {
  const double m = mean(x);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    den += (x[i] - m) * (x[i] - m);
    if (i + lag < x.size()) num += (x[i] - m) * (x[i + lag] - m);
  }
  return num / den;
}

TEST(SensorConfig, DefaultsAreValid) {
  std::string err;
  EXPECT_TRUE(validate(SensorConfig{}, &err)) << err;
  EXPECT_TRUE(validate(SensorConfig{}, nullptr));
}

TEST(SensorConfig, RejectsBadNoiseParameters) {
  auto bad = [](auto mutate, const char* key) {
    SensorConfig c;
    mutate(c);
    std::string err;
    EXPECT_FALSE(validate(c, &err)) << key;
    EXPECT_NE(err.find(key), std::string::npos) << err;
    EXPECT_FALSE(validate(c, nullptr));
  };
  bad([](SensorConfig& c) { c.gps_sigma_m = -1.0; }, "gps_sigma_m");
  bad([](SensorConfig& c) { c.gps_sigma_m = std::nan(""); }, "gps_sigma_m");
  bad([](SensorConfig& c) { c.gps_rate_hz = 0.0; }, "gps_rate_hz");
  bad([](SensorConfig& c) { c.gps_rate_hz = -10.0; }, "gps_rate_hz");
  bad([](SensorConfig& c) { c.gps_correlation_time_s = -2.0; }, "gps_correlation_time_s");
  bad([](SensorConfig& c) { c.imu_yaw_sigma_deg = -0.25; }, "imu_yaw_sigma_deg");
  bad([](SensorConfig& c) { c.imu_rate_hz = 0.0; }, "imu_rate_hz");
  bad([](SensorConfig& c) { c.odometry_speed_sigma = -0.1; }, "odometry_speed_sigma");
  bad([](SensorConfig& c) { c.odometry_rate_hz = 0.0; }, "odometry_rate_hz");
  bad([](SensorConfig& c) { c.gyro_sigma = -1e-3; }, "gyro_sigma");
  bad([](SensorConfig& c) { c.gyro_bias = INFINITY; }, "gyro_bias");
  bad([](SensorConfig& c) { c.odometry_scale_error = 0.9; }, "odometry_scale_error");
  SensorConfig c;
  c.gps_sigma_m = -1;
  EXPECT_THROW(SensorSimulator(c, 1), std::invalid_argument);
}

TEST(SensorSimulator, RatesAndOrder) {
  SensorConfig c;  // GPS 10 Hz, IMU and odometry 50 Hz
  const Recorder r = drive(c, 1, 10.0, Pose2{});
  EXPECT_EQ(r.gps.size(), 101u);  // t = 0, 0.1, ..., 10
  EXPECT_EQ(r.yaw.size(), 501u);
  EXPECT_EQ(r.odo.size(), 501u);
  for (std::size_t i = 1; i < r.gps.size(); ++i)
    EXPECT_NEAR(r.gps[i].t - r.gps[i - 1].t, 0.1, 1e-9);
  // A rate that is not a multiple of the step: 3 Hz on 0.01 s steps, each within one step.
  c.gps_rate_hz = 3.0;
  const Recorder q = drive(c, 1, 10.0, Pose2{});
  EXPECT_EQ(q.gps.size(), 31u);
  for (std::size_t i = 0; i < q.gps.size(); ++i) EXPECT_NEAR(q.gps[i].t, i / 3.0, 0.01 + 1e-9);
}

TEST(SensorSimulator, WhiteGpsNoiseStatistics) {
  SensorConfig c;
  c.gps_sigma_m = 2.0;
  const Pose2 truth{100.0, 50.0, 0.0};
  const Recorder r = drive(c, 11, 2000.0, truth, 0.0, 0.0, 0.1);  // 20001 fixes
  std::vector<double> ex, ey;
  for (const auto& f : r.gps) {
    ex.push_back(f.position.x() - truth.x);
    ey.push_back(f.position.y() - truth.y);
  }
  // Sample sigma of 20001 draws: relative std. error 0.5 %; a 3 % bound is > 5 sigma.
  EXPECT_NEAR(stddev(ex), 2.0, 0.06);
  EXPECT_NEAR(stddev(ey), 2.0, 0.06);
  EXPECT_NEAR(mean(ex), 0.0, 0.06);
  EXPECT_NEAR(mean(ey), 0.0, 0.06);
  EXPECT_LT(std::abs(autocorr(ex, 1)), 0.04);  // white: no correlation between fixes
  // x and y independent
  double sxy = 0;
  for (std::size_t i = 0; i < ex.size(); ++i) sxy += ex[i] * ey[i];
  EXPECT_LT(std::abs(sxy / ex.size() / 4.0), 0.04);
}

TEST(SensorSimulator, GaussMarkovGpsIsCorrelated) {
  SensorConfig c;
  c.gps_sigma_m = 1.0;
  c.gps_rate_hz = 10.0;
  c.gps_correlation_time_s = 2.0;
  std::vector<double> ex;
  // Several independent seeds: a single series of a slow process has a noisy sample sigma.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Recorder r = drive(c, seed, 400.0, Pose2{}, 0.0, 0.0, 0.1);
    for (const auto& f : r.gps) ex.push_back(f.position.x());
  }
  EXPECT_NEAR(stddev(ex), 1.0, 0.05);  // stationary sigma as configured
  // autocorrelation at lag k fixes = exp(-k * 0.1 / 2)
  for (std::size_t lag : {1u, 5u, 20u}) {
    EXPECT_NEAR(autocorr(ex, lag), std::exp(-0.1 * lag / 2.0), 0.05) << "lag " << lag;
  }
}

TEST(SensorSimulator, ImuOdometryAndGyroNoise) {
  SensorConfig c;
  c.imu_yaw_sigma_deg = 20.0;
  c.odometry_speed_sigma = 0.05;
  c.odometry_scale_error = 0.02;
  c.gyro_sigma = 0.01;
  c.gyro_bias = 0.003;
  const Pose2 truth{0.0, 0.0, kPi - 0.1};                   // near the cut: the noise must wrap
  const Recorder r = drive(c, 5, 400.0, truth, 1.0, 0.05);  // 20001 samples each
  std::vector<double> dyaw, v, w;
  for (const auto& [t, y] : r.yaw) {
    EXPECT_LE(y, kPi);
    EXPECT_GT(y, -kPi);
    dyaw.push_back(normalizeAngle(y - truth.yaw));
  }
  for (const auto& o : r.odo) {
    v.push_back(o.v);
    w.push_back(o.w);
  }
  EXPECT_NEAR(stddev(dyaw), deg2rad(20.0), deg2rad(20.0) * 0.03);
  EXPECT_NEAR(mean(v), 1.02, 0.002);  // scale error
  EXPECT_NEAR(stddev(v), 0.05, 0.0015);
  EXPECT_NEAR(mean(w), 0.053, 0.0003);  // bias
  EXPECT_NEAR(stddev(w), 0.01, 0.0003);
}

TEST(SensorSimulator, SameSeedSameMeasurements) {
  SensorConfig c;
  c.gps_sigma_m = 5.0;
  c.gps_correlation_time_s = 3.0;
  const Recorder a = drive(c, 123, 20.0, Pose2{1, 2, 3}, 0.5, 0.01);
  const Recorder b = drive(c, 123, 20.0, Pose2{1, 2, 3}, 0.5, 0.01);
  const Recorder d = drive(c, 124, 20.0, Pose2{1, 2, 3}, 0.5, 0.01);
  ASSERT_EQ(a.gps.size(), b.gps.size());
  for (std::size_t i = 0; i < a.gps.size(); ++i) {
    EXPECT_EQ(a.gps[i].position, b.gps[i].position);
    EXPECT_NE(a.gps[i].position, d.gps[i].position);
  }
  for (std::size_t i = 0; i < a.odo.size(); ++i) EXPECT_EQ(a.odo[i].v, b.odo[i].v);
  // reset() replays the same streams
  SensorSimulator sim(c, 123);
  Recorder r1, r2;
  for (int k = 0; k < 100; ++k) sim.update(k * 0.01, Pose2{1, 2, 3}, 0.5, 0.01, r1);
  sim.reset(0.0);
  for (int k = 0; k < 100; ++k) sim.update(k * 0.01, Pose2{1, 2, 3}, 0.5, 0.01, r2);
  ASSERT_EQ(r1.gps.size(), r2.gps.size());
  for (std::size_t i = 0; i < r1.gps.size(); ++i) EXPECT_EQ(r1.gps[i].position, r2.gps[i].position);
}

TEST(SensorSimulator, StreamsAreIndependentPerSensor) {
  // Changing the GPS noise must not change the IMU or odometry noise of the same seed.
  SensorConfig c1, c2;
  c2.gps_sigma_m = 7.0;
  c2.gps_rate_hz = 1.0;
  const Recorder a = drive(c1, 9, 5.0, Pose2{}, 1.0, 0.0);
  const Recorder b = drive(c2, 9, 5.0, Pose2{}, 1.0, 0.0);
  ASSERT_EQ(a.yaw.size(), b.yaw.size());
  for (std::size_t i = 0; i < a.yaw.size(); ++i) EXPECT_EQ(a.yaw[i].second, b.yaw[i].second);
  for (std::size_t i = 0; i < a.odo.size(); ++i) EXPECT_EQ(a.odo[i].w, b.odo[i].w);
}

TEST(SensorSimulator, RecordsFixesAndEstimatesWhenAsked) {
  SensorSimulator sim(SensorConfig{}, 3);
  Recorder r;
  sim.update(0.0, Pose2{}, 0, 0, r);
  EXPECT_TRUE(sim.gpsFixes().empty());
  sim.setRecording(true);
  for (int k = 1; k <= 100; ++k) sim.update(k * 0.01, Pose2{}, 0, 0, r);
  EXPECT_EQ(sim.gpsFixes().size(), 10u);
  EXPECT_EQ(sim.estimatesAtFixes().size(), 10u);
}

TEST(MixSeed, DistinctAndDeterministic) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t base : {0ull, 1ull, 42ull})
    for (std::uint64_t i = 0; i < 1000; ++i) seen.insert(mixSeed(base, i));
  EXPECT_EQ(seen.size(), 3000u);
  EXPECT_EQ(mixSeed(42, 7), mixSeed(42, 7));
}

TEST(NormalStream, MomentsOfTheDeviates) {
  NormalStream n(99);
  std::vector<double> x(200000);
  for (double& v : x) v = n();
  EXPECT_NEAR(mean(x), 0.0, 0.01);
  EXPECT_NEAR(stddev(x), 1.0, 0.01);
  int beyond3 = 0;
  for (double v : x) beyond3 += std::abs(v) > 3.0;
  EXPECT_NEAR(beyond3 / 200000.0, 0.0027, 0.0006);  // Gaussian tails
}

}  // namespace
}  // namespace sitenav
