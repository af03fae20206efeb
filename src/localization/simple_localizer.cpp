#include "sitenav/localization/simple_localizer.hpp"

namespace sitenav {

SimpleLocalizer::SimpleLocalizer(double gps_sigma, double yaw_sigma)
    : gps_var_(gps_sigma * gps_sigma), yaw_var_(yaw_sigma * yaw_sigma) {}

void SimpleLocalizer::reset(double t, const Pose2& initial) {
  t_ = t;
  pose_ = initial;
  pose_.yaw = normalizeAngle(pose_.yaw);
  speed_ = 0.0;
}

void SimpleLocalizer::onGps(double t, const Vec2& position) {
  t_ = t;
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
  e.covariance(0, 0) = gps_var_;
  e.covariance(1, 1) = gps_var_;
  e.covariance(2, 2) = yaw_var_;
  return e;
}

}  // namespace sitenav
