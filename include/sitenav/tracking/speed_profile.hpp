#pragma once
/// \file The speed the follower asks for along each trajectory segment: accelerate from rest,
/// respect the machine's limits and the path's curvature, brake to a creep before every segment
/// end (direction change) and the target, and stop exactly there.
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/tracking/controller_config.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// Predicted distance [m] the drive still rolls after a zero set-point at speed |v| [m/s]: the
/// first-order lag tau brakes at |v| / tau, capped at the acceleration limit a, which gives
/// (v^2 - (a tau)^2) / (2a) + a tau^2 while saturated and v tau otherwise.
double stoppingDistance(double speed, const VehicleParams& vehicle);

/// Precomputed per-segment speed limits (magnitudes) on a fixed arc-length grid. Built once per
/// trajectory (allocates); lookups never allocate.
class SpeedProfile {
 public:
  SpeedProfile() = default;
  /// With `site`, a curvature step is driven slowly enough for the heading overshoot of the
  /// steering's lag to fit the room the site leaves
  /// (ControllerConfig::steering_overshoot_margin).
  SpeedProfile(const Trajectory& trajectory, const VehicleParams& vehicle,
               const ControllerConfig& config = {}, const FootprintChecker* site = nullptr);

  /// Planned speed magnitude [m/s] at arc length s [m] of segment `segment` (linear interpolation,
  /// s clamped to the segment). Positive everywhere so the machine always reaches the end; the
  /// stop itself is decided by shouldStop().
  double speedAt(int segment, double s) const;
  /// True when a zero set-point now makes the machine stand still `remaining` metres ahead
  /// (stopping distance of the measured speed, half a controller period, a margin).
  bool shouldStop(double remaining, double measured_speed, double controller_dt) const;
  int segmentCount() const { return static_cast<int>(limits_.size()); }
  double spacing() const { return spacing_; }
  /// The raw grid of one segment (for tests and plots) [m/s].
  const std::vector<double>& grid(int segment) const {
    return limits_[static_cast<std::size_t>(segment)];
  }

 private:
  VehicleParams vehicle_;
  ControllerConfig config_;
  double spacing_ = 0.25;
  std::vector<double> lengths_;
  std::vector<std::vector<double>> limits_;
};

}  // namespace sitenav
