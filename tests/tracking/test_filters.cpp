// Moving averages, the sliding-window integral, stopping distance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sitenav/tracking/lateral_controller.hpp"
#include "sitenav/tracking/speed_profile.hpp"

using namespace sitenav;

TEST(MovingAverage, MeanOfLastSamples) {
  MovingAverage f(3);
  EXPECT_DOUBLE_EQ(f.push(3.0), 3.0);
  EXPECT_DOUBLE_EQ(f.push(6.0), 4.5);
  EXPECT_DOUBLE_EQ(f.push(9.0), 6.0);
  EXPECT_DOUBLE_EQ(f.push(0.0), 5.0);
  f.reset();
  EXPECT_DOUBLE_EQ(f.push(1.0), 1.0);
  MovingAverage one(0);  // at least one sample
  EXPECT_DOUBLE_EQ(one.push(7.0), 7.0);
  EXPECT_DOUBLE_EQ(one.push(-2.0), -2.0);
}

TEST(MovingAverage, MatchesBruteForceOnRandomSignal) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 10.0);
  for (int len : {1, 2, 5, 17}) {
    MovingAverage f(len);
    std::vector<double> xs;
    for (int k = 0; k < 5000; ++k) {
      xs.push_back(n(rng) + 1e6);
      const double got = f.push(xs.back());
      double sum = 0.0;
      const int m = std::min<int>(len, static_cast<int>(xs.size()));
      for (int j = 0; j < m; ++j) sum += xs[xs.size() - 1 - static_cast<std::size_t>(j)];
      ASSERT_NEAR(got, sum / m, 1e-6) << len << " " << k;
    }
  }
}

TEST(WindowIntegral, IntegratesOnlyTheLastWindow) {
  WindowIntegral w(1.0, 0.1);
  double v = 0.0;
  for (int k = 0; k < 10; ++k) v = w.push(2.0, 0.1);
  EXPECT_NEAR(v, 2.0, 1e-12);  // 1 s of 2.0
  for (int k = 0; k < 5; ++k) v = w.push(0.0, 0.1);
  EXPECT_NEAR(v, 1.0, 1e-12);  // half the window has left
  for (int k = 0; k < 100; ++k) v = w.push(-1.0, 0.1);
  EXPECT_NEAR(v, -1.0, 1e-9);  // bounded: never more than T of signal
  w.reset();
  EXPECT_DOUBLE_EQ(w.value(), 0.0);
}

TEST(WindowIntegral, MatchesBruteForceSlidingSum) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dt = 0.05, T = 2.0;
  WindowIntegral w(T, dt);
  std::vector<double> xs;
  for (int k = 0; k < 3000; ++k) {
    xs.push_back(u(rng));
    const double got = w.push(xs.back(), dt);
    double ref = 0.0;
    const int m = std::min<int>(40, static_cast<int>(xs.size()));
    for (int j = 0; j < m; ++j) ref += xs[xs.size() - 1 - static_cast<std::size_t>(j)] * dt;
    ASSERT_NEAR(got, ref, 1e-9) << k;
  }
}

TEST(StoppingDistance, LagAndAccelerationLimit) {
  VehicleParams p;  // tau 0.5 s, a 0.5 m/s^2 -> saturated above 0.25 m/s
  EXPECT_DOUBLE_EQ(stoppingDistance(0.0, p), 0.0);
  EXPECT_NEAR(stoppingDistance(0.2, p), 0.1, 1e-12);
  EXPECT_NEAR(stoppingDistance(-0.2, p), 0.1, 1e-12);
  EXPECT_NEAR(stoppingDistance(1.25, p), (1.25 * 1.25 - 0.0625) / 1.0 + 0.125, 1e-12);
}
