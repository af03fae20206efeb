#pragma once
/// \file Extended Kalman filter localization (beyond the paper, which used raw fixes):
/// predicts with wheel odometry speed and gyro yaw rate (unicycle about the rear axle),
/// corrects with GPS position and absolute IMU yaw, gates outliers by Mahalanobis distance.
#include <Eigen/Core>
#include <array>

#include "sitenav/localization/localizer.hpp"

namespace sitenav {

/// Measurement / input noise the filter assumes (normally the sensors' configured values).
struct EkfNoise {
  double gps_sigma = 1.0;     ///< [m] per coordinate
  double yaw_sigma = 0.0044;  ///< [rad] absolute IMU yaw
  double speed_sigma = 0.02;  ///< [m/s] per odometry sample
  double gyro_sigma = 0.002;  ///< [rad/s] per gyro sample
  /// Correlation time [s] of each fix quality's error (rtk_fixed, rtk_float, single), as the
  /// receiver's datasheet gives it; the sigma comes with every fix.
  std::array<double, 3> gnss_correlation_time_s{0.0, 0.0, 0.0};
};

/// Counters of the measurement updates (for tests and diagnostics).
struct EkfStats {
  int gps_accepted = 0;
  int gps_rejected = 0;   ///< fixes outside the gate (not used)
  int gps_recovered = 0;  ///< fixes accepted by the recovery rule after a run of rejections
  int yaw_accepted = 0;
  int yaw_rejected = 0;
  int predictions = 0;
  int standstill_samples = 0;  ///< odometry samples taken as standstill (zero-velocity update)
};

/// State (x [m], y [m], yaw [rad], gyro bias [rad/s], GNSS error bx, by [m]); with
/// EkfConfig::estimate_gyro_bias = false the gyro bias stays 0 with zero variance; the GNSS error
/// states are used only while the fixes' quality has a correlation time > 0 (else they are 0 with
/// zero variance, which makes it the 3- or 4-state filter). Fixed-size Eigen matrices only:
/// nothing allocates after construction.
class EkfLocalizer final : public Localizer {
 public:
  using State = Eigen::Matrix<double, 6, 1>;
  using Covariance = Eigen::Matrix<double, 6, 6>;

  explicit EkfLocalizer(const EkfNoise& noise, const EkfConfig& config = {});

  void reset(double t, const Pose2& initial) override;
  /// Like reset(), with an explicit initial covariance of (x, y, yaw) and bias estimate.
  void reset(double t, const Pose2& initial, const Eigen::Matrix3d& pose_covariance,
             double gyro_bias = 0.0);
  /// A fix of the legacy receiver: quality single, sigma EkfNoise::gps_sigma.
  void onGps(double t, const Vec2& position) override;
  void onGnss(double t, const GnssFix& fix) override;
  void onImuYaw(double t, double yaw) override;
  void onOdometry(double t, double speed, double yaw_rate) override;
  Estimate estimate(double t) const override;

  /// Propagates the filter by dt [s] with the held odometry input (the predict step).
  void predict(double dt);

  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  double time() const { return t_; }
  double gyroBias() const { return x_(3); }
  const EkfStats& stats() const { return stats_; }
  /// Squared Mahalanobis distance of the last GPS innovation (before gating).
  double lastGpsMahalanobis2() const { return last_gps_d2_; }
  /// True while the odometry says the machine stands (EkfConfig::zero_velocity_samples).
  bool standing() const { return standing_; }

 private:
  void predictTo(double t);
  /// \param standing zero-velocity update: the pose stays, only the time random walks grow P.
  void propagate(State& x, Covariance& P, double v, double w_meas, double dt, bool standing) const;
  /// Starts (or drops, tau <= 0) the GNSS error states for a new fix quality.
  void switchGnssModel(GnssQuality quality, double sigma, double tau);

  EkfNoise noise_;
  EkfConfig config_;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Zero();
  double t_ = 0.0;
  double fix_t_ = 0.0;     ///< [s] time of the latest GNSS fix (the initial pose counts as one)
  double speed_ = 0.0;     ///< [m/s] held odometry speed
  double yaw_rate_ = 0.0;  ///< [rad/s] held raw gyro reading (bias not removed)
  int consecutive_rejections_ = 0;
  static constexpr int kMaxZeroVelocitySamples = 64;
  std::array<double, kMaxZeroVelocitySamples> speed_hist_{};  ///< last odometry speeds (ring)
  int hist_count_ = 0;
  int hist_head_ = 0;
  double hist_sum_ = 0.0;
  bool standing_ = false;
  double last_gps_d2_ = 0.0;
  /// The quality whose correlated error the GNSS states carry (None: the states are off).
  GnssQuality bias_quality_ = GnssQuality::None;
  double bias_tau_ = 0.0;  ///< [s] its correlation time
  double bias_var_ = 0.0;  ///< [m^2] its stationary variance per coordinate
  EkfStats stats_;
};

}  // namespace sitenav
