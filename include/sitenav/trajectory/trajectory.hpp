#pragma once
/// \file The trajectory the tracker follows: one B-spline per gear segment (paper section II).
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/trajectory/bspline.hpp"

namespace sitenav {

/// One segment: a spline traced in the direction of travel (for a backward segment the curve
/// runs backwards relative to the machine's heading, heading = tangent angle + pi).
struct TrajectorySegment {
  Gear direction = Gear::Forward;
  CubicBSpline curve;
  std::vector<Pose2> waypoints;  ///< the poses it interpolates (after duplicate removal)
  /// The machine pose at arc length s (clamped to the curve): yaw = the machine's heading (the
  /// tangent's, turned round when reversing).
  Pose2 poseAt(double s) const;
  /// The segment from arc length s on (0 < s < length; else the whole segment): the same curve
  /// from there (CubicBSpline::tailFrom), its waypoints the pose at s and those beyond it.
  TrajectorySegment tailFrom(double s) const;
};

/// A sample along the trajectory.
struct TrajectorySample {
  double s = 0.0;  ///< [m] arc length from the trajectory start (over all segments)
  Pose2 pose;      ///< yaw = machine heading
  double curvature =
      0.0;  ///< [1/m] signed curvature of the travelled curve (left turn of the
            ///< direction of travel positive); steering: tan(delta) = L * k * sgn(gear)
  Gear direction = Gear::Forward;
  int segment = 0;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<TrajectorySegment> segments) : segments_(std::move(segments)) {}

  const std::vector<TrajectorySegment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }
  double length() const;  ///< [m] sum of the segments' arc lengths
  /// Samples every segment at a spacing of at most `spacing` metres, both ends included.
  std::vector<TrajectorySample> sample(double spacing) const;
  /// Largest |curvature| over all segments (sampled at `spacing`).
  double maxAbsCurvature(double spacing = 0.05) const;

 private:
  std::vector<TrajectorySegment> segments_;
};

}  // namespace sitenav
