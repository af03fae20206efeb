#pragma once
/// \file The sensors' noise model (paper section IV: GPS receiver, IMU, odometry, gyro): what the
/// simulator draws its errors from and what the localizers assume of their measurements. It
/// lives with localization (below simulation) so that the localizers need nothing above them.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// Fix quality of a GNSS receiver, best first (what an NMEA GGA sentence reports as 4 / 5 / 1 / 0).
enum class GnssQuality { RtkFixed, RtkFloat, Single, None };
/// "rtk_fixed" | "rtk_float" | "single" | "none".
const char* toString(GnssQuality q);
std::optional<GnssQuality> gnssQualityFromString(const std::string& s);

/// The error of one fix quality: a first-order Gauss-Markov process per coordinate.
struct GnssQualityNoise {
  double sigma_m = 1.0;             ///< [m] stationary std. dev. per coordinate
  double correlation_time_s = 0.0;  ///< [s] 0 = white
};

/// A scheduled stretch of another fix quality (a float episode, an outage near a building).
struct GnssEpisode {
  double t = 0.0;           ///< [s] start
  double duration_s = 0.0;  ///< [s]
  GnssQuality quality = GnssQuality::None;
};

/// The receiver model (docs/LOCALIZATION.md "GNSS receiver"): a nominal fix quality, episodes of
/// float and of outage, scheduled and/or drawn at a rate. The receiver reports each fix's quality
/// and sigma to the localizer; its error (the Gauss-Markov state) stays hidden.
struct GnssReceiverConfig {
  /// false: the legacy receiver, always `single` with SensorConfig::gps_sigma_m and
  /// gps_correlation_time_s (the paper's white noise by default).
  bool enabled = false;
  GnssQuality nominal = GnssQuality::RtkFixed;
  GnssQualityNoise rtk_fixed{0.02, 30.0};  ///< RTK fixed: 1-2 cm
  GnssQualityNoise rtk_float{0.5, 60.0};   ///< RTK float: 0.2-1 m
  GnssQualityNoise single{1.5, 300.0};     ///< single point: ~1.5 m CEP, wandering over minutes
  std::vector<GnssEpisode> episodes;       ///< scheduled, time order not required
  double float_rate_per_h = 0.0;           ///< [1/h] random float episodes (Poisson)
  double float_mean_s = 30.0;              ///< [s] mean duration (exponential)
  double outage_rate_per_h = 0.0;          ///< [1/h] random outages (Poisson)
  double outage_mean_s = 10.0;             ///< [s] mean duration (exponential)
  const GnssQualityNoise& noise(GnssQuality q) const {
    return q == GnssQuality::RtkFixed ? rtk_fixed : q == GnssQuality::RtkFloat ? rtk_float : single;
  }
};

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
  GnssReceiverConfig gnss;              ///< fix qualities and episodes (off: the legacy receiver)
  /// The noise of a fix quality: the receiver model's when it is enabled, else gps_sigma_m /
  /// gps_correlation_time_s (the legacy receiver is always `single`).
  GnssQualityNoise gnssNoise(GnssQuality q) const {
    return gnss.enabled ? gnss.noise(q) : GnssQualityNoise{gps_sigma_m, gps_correlation_time_s};
  }
};

/// Fills `error` with a message and returns false when a value is out of range (negative
/// sigma, non-positive rate, ...). Used by the scenario loader to answer with exit code 2.
bool validate(const SensorConfig& config, std::string* error);

}  // namespace sitenav
