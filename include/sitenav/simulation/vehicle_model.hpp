#pragma once
/// \file The simulated machine: a kinematic bicycle about the rear axle with the actuators of
/// VehicleParams (steering dead time, first-order lag, rate limit, saturation; speed lag and
/// acceleration limit; gear changes only at standstill). Fixed-step and deterministic.
#include <cstddef>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"

namespace sitenav {

/// What the drive-by-wire accepts: a signed speed set-point and a steering angle set-point.
struct VehicleCommand {
  double speed = 0.0;     ///< [m/s] signed set-point; its sign requests the gear (0 = hold)
  double steering = 0.0;  ///< [rad] steering angle set-point, left positive
};

/// The true state of the simulated machine.
struct VehicleState {
  Pose2 pose;                 ///< rear-axle pose
  double speed = 0.0;         ///< [m/s] signed (negative = reversing)
  double steering = 0.0;      ///< [rad] actual steering angle, left positive
  Gear gear = Gear::Forward;  ///< engaged gear
  double distance = 0.0;      ///< [m] driven distance (odometer, always increasing)
};

/// Kinematic bicycle model: x' = v cos(yaw), y' = v sin(yaw), yaw' = v tan(delta) / L.
/// Each step holds v and delta at their step means and integrates the exact arc, so the result
/// does not depend on the step size for constant inputs. No allocation after construction.
class VehicleModel {
 public:
  /// \param dt fixed integration step [s] (> 0); the steering dead time is rounded to whole steps.
  explicit VehicleModel(const VehicleParams& params = {}, double dt = 0.01);

  /// Puts the machine at rest at `pose` with straight wheels; clears the dead-time buffer.
  void reset(const Pose2& pose, Gear gear = Gear::Forward);
  /// Advances one step of dt with the given set-points.
  void step(const VehicleCommand& command);

  const VehicleState& state() const { return state_; }
  const VehicleParams& params() const { return params_; }
  double dt() const { return dt_; }
  /// Steering dead time actually simulated (whole steps) [s].
  double effectiveDeadTime() const { return static_cast<double>(delay_.size()) * dt_; }

 private:
  VehicleParams params_;
  double dt_;
  VehicleState state_;
  std::vector<double> delay_;  ///< ring buffer of steering set-points (the dead time)
  std::size_t delay_head_ = 0;
};

}  // namespace sitenav
