#include "sitenav/localization/exact_localizer.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

void ExactLocalizer::reset(double t, const Pose2& initial) {
  t_ = t;
  pose_ = initial;
  speed_ = 0.0;
}

void ExactLocalizer::onTruth(double t, const Pose2& truth, double speed) {
  t_ = t;
  pose_ = truth;
  speed_ = speed;
}

Estimate ExactLocalizer::estimate(double t) const {
  Estimate e;
  e.time = t;
  e.speed = speed_;
  e.pose = pose_;
  // Straight-line extrapolation only bridges the gap to a query between two simulator steps.
  const double dt = std::max(0.0, t - t_);
  e.pose.x += speed_ * dt * std::cos(pose_.yaw);
  e.pose.y += speed_ * dt * std::sin(pose_.yaw);
  return e;
}

}  // namespace sitenav
