#pragma once
/// \file What localization hands to the path follower.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// A pose estimate of the rear-axle reference point.
struct Estimate {
  double time = 0.0;   ///< [s] time of the estimate
  Pose2 pose;          ///< estimated pose
  double speed = 0.0;  ///< [m/s] signed (negative = reversing)
  Eigen::Matrix3d covariance =
      Eigen::Matrix3d::Zero();  ///< [m^2, rad^2] of (x, y, yaw); zero when exact
  bool valid = true;            ///< false when localization lost
  /// [s] since the last absolute position fix (GNSS) reached the localizer; 0 when exact. Long
  /// in an outage: standing then does not shrink the covariance, and waiting for the fix helps.
  double fix_age_s = 0.0;

  /// [m] position std. dev.: sqrt of the largest eigenvalue of the 2x2 position block (0 when
  /// not finite or exact).
  double positionSigma() const {
    const double a = covariance(0, 0), b = covariance(0, 1), c = covariance(1, 1);
    const double lmax = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    return std::isfinite(lmax) && lmax > 0.0 ? std::sqrt(lmax) : 0.0;
  }
  /// [m] sigma_fp of the uncertainty rule: positionSigma() + r sigma_yaw, r the footprint corner
  /// farthest from the rear axle (VehicleParams::footprintRadius()).
  double footprintSigma(double radius) const {
    const double sigma_yaw = std::sqrt(std::max(0.0, covariance(2, 2)));
    return positionSigma() + radius * (std::isfinite(sigma_yaw) ? sigma_yaw : 0.0);
  }
};

}  // namespace sitenav
