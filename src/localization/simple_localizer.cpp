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
  fix_t_ = t;
}

void SimpleLocalizer::onGps(double t, const Vec2& position) {
  t_ = t;
  fix_t_ = t;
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
  speed_ = speed;
}

Estimate SimpleLocalizer::estimate(double t) const {
  Estimate e;
  e.time = t;
  e.pose = pose_;
  e.speed = speed_;
  e.covariance.setZero();
  // The fix ages without a new one (an outage): the machine may have moved |v| age since, so the
  // reported sigma grows by it instead of pretending the old fix is current.
  const double age = std::max(0.0, t - fix_t_ - 0.2);
  const double sigma = std::sqrt(gps_var_) + std::abs(speed_) * age;
  e.covariance(0, 0) = sigma * sigma;
  e.covariance(1, 1) = sigma * sigma;
  e.covariance(2, 2) = yaw_var_;
  return e;
}

}  // namespace sitenav
