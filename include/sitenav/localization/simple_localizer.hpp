#pragma once
/// \file The paper's noisy localization (section IV): position = the latest GPS fix,
/// orientation = the latest IMU yaw, nothing filtered.
#include "sitenav/localization/localizer.hpp"

namespace sitenav {

/// Position = latest GPS fix, yaw = latest IMU yaw, speed = latest wheel odometry; before the
/// first fix (or yaw) the initial pose. No extrapolation: the paper's follower acted on the raw
/// fix, so this mode keeps its lag and its jumps. Covariance = the latest fix's sigma grown by the
/// distance driven since it (wheel odometry): the lag between fixes and an outage, where the old
/// fix is all it has.
class SimpleLocalizer final : public Localizer {
 public:
  /// \param gps_sigma [m], \param yaw_sigma [rad] the sensors' configured std. deviations.
  SimpleLocalizer(double gps_sigma, double yaw_sigma);
  void reset(double t, const Pose2& initial) override;
  void onGps(double t, const Vec2& position) override;
  /// As onGps; the covariance becomes the fix's reported sigma.
  void onGnss(double t, const GnssFix& fix) override;
  void onImuYaw(double t, double yaw) override;
  void onOdometry(double t, double speed, double yaw_rate) override;
  Estimate estimate(double t) const override;

 private:
  double gps_var_;
  double yaw_var_;
  double t_ = 0.0;
  Pose2 pose_;
  double speed_ = 0.0;
  double fix_t_ = 0.0;  ///< [s] time of the latest fix (the start pose counts as one)
  double odo_t_ = 0.0;  ///< [s] time of the latest odometry sample
  double moved_ = 0.0;  ///< [m] driven since the latest fix, up to odo_t_
};

}  // namespace sitenav
