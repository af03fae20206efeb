#pragma once
/// \file What localization hands to the path follower.
#include <Eigen/Core>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// A pose estimate of the rear-axle reference point.
struct Estimate {
  double time = 0.0;                                   ///< [s] time of the estimate
  Pose2 pose;                                          ///< estimated pose
  double speed = 0.0;                                  ///< [m/s] signed (negative = reversing)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();///< [m^2, rad^2] of (x, y, yaw); zero when exact
  bool valid = true;                                   ///< false when localization lost
};

}  // namespace sitenav
