#pragma once
/// \file Localization: turns sensor measurements into the Estimate the follower reads
/// (paper section IV: exact "virtual localization sensor" and "simple" GPS + IMU;
/// docs/LOCALIZATION.md).
#include <memory>
#include <optional>
#include <string>

#include "sitenav/localization/estimate.hpp"
#include "sitenav/localization/sensor_config.hpp"

namespace sitenav {

enum class LocalizationMode {
  Exact,   ///< the true pose (the paper's virtual localization sensor)
  Simple,  ///< the paper's: position = latest GPS fix, yaw = latest IMU yaw
  Ekf,     ///< extended Kalman filter: odometry + gyro prediction, GPS + IMU yaw correction
};
const char* toString(LocalizationMode m);
/// "exact" | "simple" | "ekf"; nullopt otherwise.
std::optional<LocalizationMode> localizationModeFromString(const std::string& s);

/// Tunables of the EKF (process noise etc.); defaults in one place.
struct EkfConfig {
  double gate_chi2 =
      13.8;  ///< Mahalanobis gate for a GPS fix (2 dof, p = 0.999); larger = accepted
  double yaw_gate_chi2 = 10.83;  ///< Mahalanobis gate for an IMU yaw (1 dof, p = 0.999)
  /// After this many GPS fixes rejected in a row the next one is accepted anyway, with the
  /// position covariance inflated by the innovation (so a filter that drifted away cannot lock
  /// itself out forever). 0 disables the recovery.
  int gate_recovery_count = 10;
  bool estimate_gyro_bias = true;  ///< 4-state filter (x, y, yaw, gyro bias) when true
  /// Initial position std. dev. [m]; negative = the GPS sigma (the start pose is as good as a fix).
  double initial_position_sigma_m = -1.0;
  /// Initial yaw std. dev. [rad]; negative = the IMU yaw sigma.
  double initial_yaw_sigma = -1.0;
  double initial_gyro_bias_sigma = 0.001;  ///< [rad/s] prior on the (calibrated) gyro bias
  /// Model error of the unicycle prediction that grows with TIME, a random walk on each position
  /// coordinate [m/sqrt(s)] on top of the odometry noise (a machine that may be pushed while it
  /// stands). 0 = none: a standing machine stays where it is.
  double position_random_walk = 0.0;
  /// Model error that grows with the DISTANCE driven (wheel slip, scale error), a random walk on
  /// each position coordinate [m/sqrt(m)]: variance += rw^2 |v| dt. Slip needs motion, so at
  /// standstill the GPS fixes average down the position covariance (the follower's settle hold
  /// relies on it). 0.0085 m/sqrt(m) equals the former 0.01 m/sqrt(s) at the 1.4 m/s cruise.
  double position_random_walk_per_m = 0.0085;
  double yaw_random_walk = 0.0;  ///< [rad/sqrt(s)] model error of the yaw prediction (time)
  /// [rad/sqrt(m)] model error of the yaw prediction per distance driven (slip in bends, steering
  /// geometry): variance += rw^2 |v| dt. 0.00042 equals the former 0.0005 rad/sqrt(s) at 1.4 m/s;
  /// at standstill the heading does not wander.
  double yaw_random_walk_per_m = 0.00042;
  double gyro_bias_random_walk = 1e-5;  ///< [rad/s/sqrt(s)] drift of the gyro bias
  /// Relative speed error per odometry sample (wheel-radius uncertainty) added to the
  /// odometry speed noise: sigma_v^2 = odometry_speed_sigma^2 + (speed_scale_sigma * v)^2.
  double speed_scale_sigma = 0.01;
  /// Zero-velocity detection (ZUPT / zero angular rate): when the mean of the last
  /// zero_velocity_samples odometry speeds is below zero_velocity_speed in magnitude, the machine
  /// stands, so the prediction neither integrates the speed noise into the position nor the gyro
  /// noise into the heading (a standing machine does not turn). 0 samples = off; at most 64.
  int zero_velocity_samples = 25;
  double zero_velocity_speed = 0.01;  ///< [m/s] see zero_velocity_samples
  /// Longest prediction step [s]: a gap without odometry is bridged in steps of this size.
  double max_predict_step = 0.1;
  /// Correlated GNSS error (issue 13): when the fix quality's correlation time is > 0 the filter
  /// carries the receiver's error as two Gauss-Markov states (bx, by) that the fixes measure
  /// together with the position, z = p + b + v, so standing still does not average a slowly
  /// wandering error away as if the fixes were independent. false = fixes taken as white.
  bool estimate_gnss_bias = true;
  /// Share of a correlated fix's sigma taken as white noise v (the rest is the bias state):
  /// keeps the innovation covariance regular.
  double gnss_white_share = 0.1;
};

/// What a GNSS receiver reports with a position: its fix quality and its own sigma (the error
/// itself is hidden, as on a real receiver).
struct GnssFix {
  Vec2 position = Vec2::Zero();  ///< [m] measured rear-axle position
  GnssQuality quality = GnssQuality::Single;
  double sigma_m = 1.0;  ///< [m] reported std. dev. per coordinate
};

/// A localizer receives the measurements as they arrive (time-ordered) and answers with an
/// estimate at any time. One instance per run; no allocation after reset().
class Localizer {
 public:
  virtual ~Localizer() = default;
  /// Starts at a known initial pose (the machine is parked where the plan starts).
  virtual void reset(double t, const Pose2& initial) = 0;
  /// The simulator's true pose and speed, used only by Exact.
  virtual void onTruth(double t, const Pose2& truth, double speed) {
    (void)t;
    (void)truth;
    (void)speed;
  }
  virtual void onGps(double t, const Vec2& position) {
    (void)t;
    (void)position;
  }
  /// A fix with its quality; the default ignores the quality (onGps).
  virtual void onGnss(double t, const GnssFix& fix) { onGps(t, fix.position); }
  virtual void onImuYaw(double t, double yaw) {
    (void)t;
    (void)yaw;
  }
  /// Wheel odometry speed [m/s, signed] and gyro yaw rate [rad/s].
  virtual void onOdometry(double t, double speed, double yaw_rate) {
    (void)t;
    (void)speed;
    (void)yaw_rate;
  }
  /// The estimate at time t (predicted forward from the last measurement where it applies).
  virtual Estimate estimate(double t) const = 0;
};

/// Creates a localizer of the given mode. `gps_sigma` / `yaw_sigma` are the sensors' configured
/// standard deviations [m], [rad] (the EKF uses them as its measurement noise).
std::unique_ptr<Localizer> makeLocalizer(LocalizationMode mode, double gps_sigma, double yaw_sigma,
                                         const EkfConfig& ekf = {});

/// As above, with every sensor noise (GPS, IMU yaw, odometry speed and gyro sigmas and rates)
/// taken from the sensor configuration the simulator uses.
std::unique_ptr<Localizer> makeLocalizer(LocalizationMode mode, const SensorConfig& sensors,
                                         const EkfConfig& ekf = {});

}  // namespace sitenav
