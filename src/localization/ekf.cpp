#include "sitenav/localization/ekf.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sitenav {

namespace {
constexpr int kX = 0, kY = 1, kYaw = 2, kBias = 3, kBx = 4;  // kBx, kBx + 1: the GNSS error
}  // namespace

EkfLocalizer::EkfLocalizer(const EkfNoise& noise, const EkfConfig& config)
    : noise_(noise), config_(config) {
  reset(0.0, Pose2{});
}

void EkfLocalizer::reset(double t, const Pose2& initial) {
  const double sp =
      config_.initial_position_sigma_m >= 0.0 ? config_.initial_position_sigma_m : noise_.gps_sigma;
  const double sy = config_.initial_yaw_sigma >= 0.0 ? config_.initial_yaw_sigma : noise_.yaw_sigma;
  Eigen::Matrix3d P0 = Eigen::Matrix3d::Zero();
  P0(0, 0) = P0(1, 1) = sp * sp;
  P0(2, 2) = sy * sy;
  reset(t, initial, P0, 0.0);
}

void EkfLocalizer::reset(double t, const Pose2& initial, const Eigen::Matrix3d& pose_covariance,
                         double gyro_bias) {
  t_ = t;
  fix_t_ = t;
  x_.setZero();
  x_.head<3>() << initial.x, initial.y, normalizeAngle(initial.yaw);
  P_.setZero();
  bias_quality_ = GnssQuality::None;
  bias_tau_ = bias_var_ = 0.0;
  P_.topLeftCorner<3, 3>() = pose_covariance;
  if (config_.estimate_gyro_bias) {
    x_(kBias) = gyro_bias;
    P_(kBias, kBias) = config_.initial_gyro_bias_sigma * config_.initial_gyro_bias_sigma;
  }
  speed_ = 0.0;
  yaw_rate_ = 0.0;
  consecutive_rejections_ = 0;
  speed_hist_.fill(0.0);
  hist_count_ = hist_head_ = 0;
  hist_sum_ = 0.0;
  standing_ = false;
  last_gps_d2_ = 0.0;
  stats_ = {};
}

// Unicycle about the rear axle (the rear axle of a kinematic bicycle moves along its heading):
// the exact arc for a constant speed and turn rate over dt,
// x' = x + c cos(yaw + w dt / 2), y' = y + c sin(yaw + w dt / 2), yaw' = yaw + w dt,
// with w = gyro - bias and chord c = v dt sinc(w dt / 2). The Jacobians drop the sinc's
// derivative (a relative term of (w dt)^2 / 12, below 1e-6 at the odometry rate).
void EkfLocalizer::propagate(State& x, Covariance& P, double v, double w_meas, double dt,
                             bool standing) const {
  const EkfNoise& noise = noise_;
  const EkfConfig& cfg = config_;
  if (bias_quality_ != GnssQuality::None) {
    // The GNSS error is a first-order Gauss-Markov process: b' = a b + w, a = exp(-dt / tau),
    // var(w) = sigma_b^2 (1 - a^2), so its variance tends to sigma_b^2 whatever the fixes say.
    const double a = std::exp(-dt / bias_tau_);
    x.segment<2>(kBx) *= a;
    P.middleRows<2>(kBx) *= a;
    P.middleCols<2>(kBx) *= a;
    const double q = bias_var_ * (1.0 - a * a);
    P(kBx, kBx) += q;
    P(kBx + 1, kBx + 1) += q;
  }
  if (standing) {
    // Zero-velocity update: the true speed and yaw rate are 0, so the state stays (F = I) and
    // the noisy samples are not integrated; only the time-driven random walks remain.
    const double q_pos = cfg.position_random_walk * cfg.position_random_walk * dt;
    P(kX, kX) += q_pos;
    P(kY, kY) += q_pos;
    P(kYaw, kYaw) += cfg.yaw_random_walk * cfg.yaw_random_walk * dt;
    if (cfg.estimate_gyro_bias)
      P(kBias, kBias) += cfg.gyro_bias_random_walk * cfg.gyro_bias_random_walk * dt;
    return;
  }
  const double w = w_meas - x(kBias);
  const double th = x(kYaw) + 0.5 * w * dt;
  const double c = std::cos(th), s = std::sin(th);
  const double h = 0.5 * w * dt;
  const double sinc = std::abs(h) < 1e-4 ? 1.0 - h * h / 6.0 : std::sin(h) / h;
  const double vdt = v * dt * sinc;

  Covariance F = Covariance::Identity();
  F(kX, kYaw) = -vdt * s;
  F(kY, kYaw) = vdt * c;
  if (cfg.estimate_gyro_bias) {
    // d th / d bias = -dt / 2, d yaw' / d bias = -dt
    F(kX, kBias) = 0.5 * vdt * dt * s;
    F(kY, kBias) = -0.5 * vdt * dt * c;
    F(kYaw, kBias) = -dt;
  }
  // Input noise: speed and gyro samples are held over dt, so their errors integrate linearly.
  Eigen::Matrix<double, 6, 2> G = Eigen::Matrix<double, 6, 2>::Zero();
  G(kX, 0) = dt * c;
  G(kY, 0) = dt * s;
  G(kX, 1) = -0.5 * vdt * dt * s;
  G(kY, 1) = 0.5 * vdt * dt * c;
  G(kYaw, 1) = dt;
  const double sv2 = noise.speed_sigma * noise.speed_sigma +
                     (cfg.speed_scale_sigma * v) * (cfg.speed_scale_sigma * v);
  const double sw2 = noise.gyro_sigma * noise.gyro_sigma;

  x(kX) += vdt * c;
  x(kY) += vdt * s;
  x(kYaw) = normalizeAngle(x(kYaw) + w * dt);

  Covariance Q = G * Eigen::Vector2d(sv2, sw2).asDiagonal() * G.transpose();
  const double q_pos =
      cfg.position_random_walk * cfg.position_random_walk * dt +
      cfg.position_random_walk_per_m * cfg.position_random_walk_per_m * std::abs(v) * dt;
  Q(kX, kX) += q_pos;
  Q(kY, kY) += q_pos;
  Q(kYaw, kYaw) += cfg.yaw_random_walk * cfg.yaw_random_walk * dt +
                   cfg.yaw_random_walk_per_m * cfg.yaw_random_walk_per_m * std::abs(v) * dt;
  if (cfg.estimate_gyro_bias)
    Q(kBias, kBias) += cfg.gyro_bias_random_walk * cfg.gyro_bias_random_walk * dt;
  P = F * P * F.transpose() + Q;
}

void EkfLocalizer::predict(double dt) {
  if (!(dt > 0.0)) return;
  const double step = config_.max_predict_step > 0.0 ? config_.max_predict_step : dt;
  while (dt > 0.0) {
    const double h = std::min(dt, step);
    propagate(x_, P_, speed_, yaw_rate_, h, standing_);
    dt -= h;
  }
  ++stats_.predictions;
}

void EkfLocalizer::predictTo(double t) {
  if (t > t_) {
    predict(t - t_);
    t_ = t;
  }
  // A measurement stamped before the filter's time is applied as if current (no retrodiction).
}

void EkfLocalizer::onOdometry(double t, double speed, double yaw_rate) {
  predictTo(t);  // zero-order hold: the previous sample drove the filter up to t
  speed_ = speed;
  yaw_rate_ = yaw_rate;
  const int n = std::min(config_.zero_velocity_samples, kMaxZeroVelocitySamples);
  if (n > 0 && std::isfinite(speed)) {
    // Running mean of the last n speeds (ring buffer): a standing machine averages to ~0,
    // a machine creeping at 0.12 m/s never does.
    if (hist_count_ == n)
      hist_sum_ -= speed_hist_[static_cast<std::size_t>(hist_head_)];
    else
      ++hist_count_;
    speed_hist_[static_cast<std::size_t>(hist_head_)] = speed;
    hist_sum_ += speed;
    hist_head_ = (hist_head_ + 1) % n;
    // The latest sample alone ends a standstill as soon as it is implausible for a standing
    // machine (beyond 3 sigma of the odometry noise): the start of a drive is not swallowed by
    // the averaging window.
    const double sample_limit = std::max(config_.zero_velocity_speed, 3.0 * noise_.speed_sigma);
    standing_ = hist_count_ == n && std::abs(hist_sum_ / n) < config_.zero_velocity_speed &&
                std::abs(speed) < sample_limit;
    if (standing_) ++stats_.standstill_samples;
  }
}

void EkfLocalizer::onGps(double t, const Vec2& position) {
  onGnss(t, GnssFix{position, GnssQuality::Single, noise_.gps_sigma});
}

void EkfLocalizer::switchGnssModel(GnssQuality quality, double sigma, double tau) {
  const bool correlated = config_.estimate_gnss_bias && tau > 0.0;
  const GnssQuality wanted = correlated ? quality : GnssQuality::None;
  if (wanted == bias_quality_) return;
  // A new quality's error is a new process: nothing known of it but its stationary spread.
  x_.segment<2>(kBx).setZero();
  P_.middleRows<2>(kBx).setZero();
  P_.middleCols<2>(kBx).setZero();
  bias_quality_ = wanted;
  bias_tau_ = correlated ? tau : 0.0;
  const double w = std::clamp(config_.gnss_white_share, 0.0, 1.0);
  bias_var_ = correlated ? sigma * sigma * (1.0 - w * w) : 0.0;
  P_(kBx, kBx) = P_(kBx + 1, kBx + 1) = bias_var_;
}

void EkfLocalizer::onGnss(double t, const GnssFix& fix) {
  predictTo(t);
  if (fix.quality == GnssQuality::None || !(fix.sigma_m > 0.0)) return;
  fix_t_ = t;
  const double tau = noise_.gnss_correlation_time_s[static_cast<std::size_t>(fix.quality)];
  switchGnssModel(fix.quality, fix.sigma_m, tau);
  // z = p + b + v: H = [I2 0 0 I2] with the GNSS error states, [I2 0 0 0] without.
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<2>().setIdentity();
  double r = fix.sigma_m * fix.sigma_m;
  if (bias_quality_ != GnssQuality::None) {
    H.middleCols<2>(kBx).setIdentity();
    const double w = std::clamp(config_.gnss_white_share, 1e-3, 1.0);
    r = w * w * fix.sigma_m * fix.sigma_m;
  }
  const Eigen::Vector2d nu = fix.position - H * x_;
  Eigen::Matrix2d S = H * P_ * H.transpose() + r * Eigen::Matrix2d::Identity();
  const double d2 = nu.dot(S.inverse() * nu);
  last_gps_d2_ = d2;
  if (!(d2 <= config_.gate_chi2)) {
    ++consecutive_rejections_;
    if (config_.gate_recovery_count <= 0 ||
        consecutive_rejections_ <= config_.gate_recovery_count) {
      ++stats_.gps_rejected;
      return;
    }
    // Recovery: a long run of fixes all far away means the filter, not the receiver, is wrong.
    // Inflate the position covariance by the innovation's outer product, which makes this
    // fix's Mahalanobis distance d2 / (1 + d2) < 1 and lets the filter jump towards it.
    P_.topLeftCorner<2, 2>() += nu * nu.transpose();
    S = H * P_ * H.transpose() + r * Eigen::Matrix2d::Identity();
    ++stats_.gps_recovered;
  } else {
    ++stats_.gps_accepted;
  }
  consecutive_rejections_ = 0;
  const Eigen::Matrix<double, 6, 2> K = P_ * H.transpose() * S.inverse();
  x_ += K * nu;
  x_(kYaw) = normalizeAngle(x_(kYaw));
  // Joseph form keeps P symmetric positive semi-definite in finite precision.
  const Covariance IKH = Covariance::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * (r * K.transpose());
}

void EkfLocalizer::onImuYaw(double t, double yaw) {
  predictTo(t);
  const double nu = normalizeAngle(yaw - x_(kYaw));  // wrap: 179 deg vs -179 deg is 2 deg apart
  const double r = noise_.yaw_sigma * noise_.yaw_sigma;
  const double S = P_(kYaw, kYaw) + r;
  if (!(S > 0.0)) return;
  if (!(nu * nu / S <= config_.yaw_gate_chi2)) {
    ++stats_.yaw_rejected;
    // The absolute yaw has no recovery counter: a rejected yaw is rare and the filter's yaw
    // variance grows with the gyro, which widens the gate by itself.
    return;
  }
  ++stats_.yaw_accepted;
  const State K = P_.col(kYaw) / S;
  x_ += K * nu;
  x_(kYaw) = normalizeAngle(x_(kYaw));
  Covariance IKH = Covariance::Identity();
  IKH.col(kYaw) -= K;
  P_ = IKH * P_ * IKH.transpose() + (r * K) * K.transpose();
}

Estimate EkfLocalizer::estimate(double t) const {
  State x = x_;
  Covariance P = P_;
  double dt = t - t_;
  const double step = config_.max_predict_step > 0.0 ? config_.max_predict_step : dt;
  while (dt > 0.0) {
    const double h = std::min(dt, step);
    propagate(x, P, speed_, yaw_rate_, h, standing_);
    dt -= h;
  }
  Estimate e;
  e.time = t;
  e.pose = Pose2{x(kX), x(kY), normalizeAngle(x(kYaw))};
  e.speed = speed_;
  e.covariance = P.topLeftCorner<3, 3>();
  e.valid = std::isfinite(x(kX)) && std::isfinite(x(kY)) && std::isfinite(x(kYaw));
  e.fix_age_s = std::max(0.0, t - fix_t_);
  return e;
}

}  // namespace sitenav
