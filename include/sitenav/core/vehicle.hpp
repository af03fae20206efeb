#pragma once
/// \file The machine's parameters (vehicle file keys in docs/FORMATS.md). These in-class defaults
/// are the only place the built-in Thor figures are written; vehicles/thor.yaml spells them out and
/// a test keeps both equal.
#include <algorithm>
#include <array>
#include <cmath>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// Geometry and actuator limits of an Ackermann-steered machine, reference point = rear axle.
struct VehicleParams {
  double wheelbase = 2.8;               ///< [m] rear to front axle
  double max_steering = deg2rad(30.0);  ///< [rad] steering angle limit (symmetric)
  double length_front = 6.0;            ///< [m] footprint extends this far ahead of the rear axle
  double length_rear = 3.0;             ///< [m] footprint extends this far behind the rear axle
  double width = 2.55;                  ///< [m] footprint width
  double max_speed_forward = 1.4;       ///< [m/s]
  double max_speed_backward = 0.8;      ///< [m/s] (magnitude)
  double max_acceleration = 0.5;        ///< [m/s^2] (magnitude, also braking)
  double max_steering_rate = deg2rad(20.0);  ///< [rad/s]
  double steering_dead_time = 0.2;           ///< [s] pure delay of the steering actuator
  double steering_time_constant = 0.3;       ///< [s] first-order lag of the steering actuator
  double speed_time_constant = 0.5;          ///< [s] first-order lag of the drive
  /// On the mark (issue 13): the follower corrects (re-approaches the target) until its estimate
  /// is within these of the target pose. A vehicle file without them scales Thor's figures to
  /// its length (defaultArrivalTolerance).
  double arrival_tolerance_m = 0.05;   ///< [m] rear-axle position
  double arrival_tolerance_deg = 0.5;  ///< [deg] heading
  /// [m] the machine's safety margin: what the planner adds to half its width when growing the
  /// obstacles and the clearance a planned trajectory keeps (applyVehicleMargins; a planner
  /// config may still override both). A vehicle file without it gets Thor's.
  double safety_margin_m = 0.25;

  /// Minimum turning radius of the rear axle [m].
  double minTurningRadius() const { return wheelbase / std::tan(max_steering); }
  /// Largest drivable path curvature [1/m].
  double maxCurvature() const { return std::tan(max_steering) / wheelbase; }
  double length() const { return length_front + length_rear; }
  /// [m] distance from the rear axle to the farthest footprint corner (6.13 m for Thor): turning
  /// by dpsi moves no footprint point further than footprintRadius() * dpsi.
  double footprintRadius() const {
    return std::hypot(std::max(std::abs(length_front), std::abs(length_rear)), 0.5 * width);
  }
  /// Thor's 0.05 m arrival tolerance scaled by the footprint length (9 m for Thor), at least
  /// 0.01 m: what a vehicle file that does not give `arrival_tolerance_m` gets.
  double defaultArrivalTolerance() const { return std::max(0.01, 0.05 * length() / 9.0); }
  /// Footprint corners in the world for a pose: rear-right, front-right, front-left, rear-left.
  std::array<Vec2, 4> footprint(const Pose2& p) const {
    return footprint(p.position(), p.heading());
  }
  /// The same for the rear axle at `o` with unit heading `f` (cos yaw, sin yaw).
  std::array<Vec2, 4> footprint(const Vec2& o, const Vec2& f) const {
    const Vec2 l(-f.y(), f.x());
    const double hw = width / 2.0;
    return {o - length_rear * f - hw * l, o + length_front * f - hw * l,
            o + length_front * f + hw * l, o - length_rear * f + hw * l};
  }
};

}  // namespace sitenav
