#pragma once
/// \file The sensors' noise model (paper section IV: GPS receiver, IMU, odometry, gyro): what the
/// simulator draws its errors from and what the localizers assume of their measurements. It
/// lives with localization (below simulation) so that the localizers need nothing above them.
#include <cstdint>
#include <random>
#include <string>

#include "sitenav/core/pose.hpp"

namespace sitenav {

struct SensorConfig {
  double gps_sigma_m = 1.0;             ///< [m] std. dev. of each GPS coordinate
  double gps_rate_hz = 10.0;            ///< [Hz]
  double gps_correlation_time_s = 0.0;  ///< [s] 0 = white noise; > 0 = first-order Gauss-Markov
  double imu_yaw_sigma_deg = 0.25;      ///< [deg] std. dev. of the absolute IMU yaw
  double imu_rate_hz = 50.0;            ///< [Hz]
  double odometry_speed_sigma = 0.02;   ///< [m/s] wheel-speed noise
  double odometry_scale_error = 0.0;    ///< relative wheel-radius error (e.g. 0.01 = 1 %)
  double gyro_sigma = 0.002;            ///< [rad/s] yaw-rate noise
  double gyro_bias = 0.0;               ///< [rad/s] constant gyro bias
  double odometry_rate_hz = 50.0;       ///< [Hz] odometry and gyro
};

/// Fills `error` with a message and returns false when a value is out of range (negative
/// sigma, non-positive rate, ...). Used by the scenario loader to answer with exit code 2.
bool validate(const SensorConfig& config, std::string* error);

}  // namespace sitenav
