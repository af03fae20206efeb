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
  /// [s] since the last absolute position fix (GNSS) reached the localizer; 0 when exact. Long
  /// in an outage: standing then does not shrink the covariance, and waiting for the fix helps.
  double fix_age_s = 0.0;
};

}  // namespace sitenav
