#pragma once
/// \file Localization: turns sensor measurements into the Estimate the follower reads
/// (paper section IV: exact "virtual localization sensor" and "simple" GPS + IMU; SPEC §3).
#include <memory>
#include <optional>
#include <string>

#include "sitenav/localization/estimate.hpp"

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
  double gate_chi2 = 13.8;  ///< Mahalanobis gate for a GPS fix (2 dof, p = 0.999); larger = accepted
  // (the localization owner adds further fields here, each with a default and a unit)
};

/// A localizer receives the measurements as they arrive (time-ordered) and answers with an
/// estimate at any time. One instance per run; no allocation after reset().
class Localizer {
 public:
  virtual ~Localizer() = default;
  /// Starts at a known initial pose (the machine is parked where the plan starts).
  virtual void reset(double t, const Pose2& initial) = 0;
  /// The simulator's true pose and speed, used only by Exact.
  virtual void onTruth(double t, const Pose2& truth, double speed) { (void)t; (void)truth; (void)speed; }
  virtual void onGps(double t, const Vec2& position) { (void)t; (void)position; }
  virtual void onImuYaw(double t, double yaw) { (void)t; (void)yaw; }
  /// Wheel odometry speed [m/s, signed] and gyro yaw rate [rad/s].
  virtual void onOdometry(double t, double speed, double yaw_rate) { (void)t; (void)speed; (void)yaw_rate; }
  /// The estimate at time t (predicted forward from the last measurement where it applies).
  virtual Estimate estimate(double t) const = 0;
};

/// Creates a localizer of the given mode. `gps_sigma` / `yaw_sigma` are the sensors' configured
/// standard deviations [m], [rad] (the EKF uses them as its measurement noise).
std::unique_ptr<Localizer> makeLocalizer(LocalizationMode mode, double gps_sigma, double yaw_sigma,
                                         const EkfConfig& ekf = {});

}  // namespace sitenav
