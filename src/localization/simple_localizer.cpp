#include "sitenav/localization/simple_localizer.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

SimpleLocalizer::SimpleLocalizer(double gps_sigma, double yaw_sigma)
    : gps_var_(gps_sigma * gps_sigma), yaw_var_(yaw_sigma * yaw_sigma) {}

void SimpleLocalizer::reset(double t, const Pose2& initial) {
  t_ = t;
  pose_ = initial;
  pose_.yaw = normalizeAngle(pose_.yaw);
  speed_ = 0.0;
  fix_t_ = odo_t_ = t;
  moved_ = 0.0;
}

void SimpleLocalizer::onGps(double t, const Vec2& position) {
  t_ = t;
  fix_t_ = t;
  moved_ = 0.0;
  pose_.x = position.x();
  pose_.y = position.y();
}

void SimpleLocalizer::onGnss(double t, const GnssFix& fix) {
  onGps(t, fix.position);
  gps_var_ = fix.sigma_m * fix.sigma_m;
}

void SimpleLocalizer::onImuYaw(double t, double yaw) {
  t_ = t;
  pose_.yaw = normalizeAngle(yaw);
}

void SimpleLocalizer::onOdometry(double t, double speed, double /*yaw_rate*/) {
  t_ = t;
  moved_ += std::abs(speed_) * std::max(0.0, t - std::max(odo_t_, fix_t_));  // zero-order hold
  odo_t_ = t;
  speed_ = speed;
}

Estimate SimpleLocalizer::estimate(double t) const {
  Estimate e;
  e.time = t;
  e.pose = pose_;
  e.speed = speed_;
  e.covariance.setZero();
  // The pose is the latest fix as it is, and the machine has driven on since (up to a fix interval
  // between fixes, longer in an outage): the reported sigma grows by that distance instead of
  // pretending the old fix is current.
  const double since = std::abs(speed_) * std::max(0.0, t - std::max(odo_t_, fix_t_));
  const double sigma = std::sqrt(gps_var_) + moved_ + since;
  e.covariance(0, 0) = sigma * sigma;
  e.covariance(1, 1) = sigma * sigma;
  e.covariance(2, 2) = yaw_var_;
  e.fix_age_s = std::max(0.0, t - fix_t_);
  return e;
}

}  // namespace sitenav
