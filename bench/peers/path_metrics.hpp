#pragma once
/// \file One judge for every planner: the same dense samples -> the same length, direction
/// changes, curvature and footprint clearance code, whoever produced the path.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav::peers {

/// A dense sample of a finished path. `piece` numbers stretches that are driven in one go
/// (a spline segment for sitenav, one Reeds-Shepp arc or straight for OMPL): curvature is only
/// estimated between samples of the same piece, so a cusp never reads as a sharp bend.
struct PathSample {
  Pose2 pose;                      ///< yaw = machine heading
  Gear direction = Gear::Forward;  ///< gear while driving through this sample
  int piece = 0;
};

struct PathMetrics {
  double length_m = 0.0;       ///< [m] sum of sample-to-sample distances
  int direction_changes = 0;   ///< gear flips along the path
  double max_curvature = 0.0;  ///< [1/m] largest |d yaw / d s| between neighbouring samples
  double min_clearance_m =
      std::numeric_limits<double>::infinity();  ///< [m] footprint vs original map
  double end_position_error_m = 0.0;            ///< [m] last sample to the goal
  double end_yaw_error_rad = 0.0;               ///< [rad] last sample to the goal
};

/// Measures a sampled path. `clearance(pose)` is the project's footprint-vs-original-map
/// clearance [m] (<= 0 = contact); it is evaluated at every sample.
template <class ClearanceFn>
PathMetrics measurePath(const std::vector<PathSample>& s, const Pose2& goal,
                        ClearanceFn&& clearance) {
  PathMetrics m;
  if (s.empty()) return m;
  int last_gear = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    m.min_clearance_m = std::min(m.min_clearance_m, clearance(s[k].pose));
    if (k == 0) continue;
    const double ds = (s[k].pose.position() - s[k - 1].pose.position()).norm();
    m.length_m += ds;
    if (ds < 1e-9) continue;  // repeated pose at a piece boundary or cusp
    const int g = sign(s[k].direction);
    if (last_gear != 0 && g != last_gear) ++m.direction_changes;
    last_gear = g;
    if (s[k].piece == s[k - 1].piece) {
      // Finite difference over the chord; for samples <= 5 cm apart on a radius of 3 m the chord
      // error is < 1e-5 relative, far below any tolerance used on the verdict.
      const double dyaw = std::abs(normalizeAngle(s[k].pose.yaw - s[k - 1].pose.yaw));
      m.max_curvature = std::max(m.max_curvature, dyaw / ds);
    }
  }
  m.end_position_error_m = (s.back().pose.position() - goal.position()).norm();
  m.end_yaw_error_rad = std::abs(normalizeAngle(s.back().pose.yaw - goal.yaw));
  return m;
}

}  // namespace sitenav::peers
