#include "sitenav/simulation/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sitenav {

namespace {
/// Below this speed [m/s] a braking drive is considered at rest (it snaps to exactly zero, which
/// is what allows the gear to change).
constexpr double kStandstill = 1e-4;
}  // namespace

VehicleModel::VehicleModel(const VehicleParams& params, double dt) : params_(params), dt_(dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("VehicleModel: dt must be > 0");
  const auto n =
      static_cast<std::size_t>(std::lround(std::max(0.0, params.steering_dead_time) / dt));
  delay_.assign(n, 0.0);
  reset(Pose2{});
}

void VehicleModel::reset(const Pose2& pose, Gear gear) {
  state_ = VehicleState{};
  state_.pose = pose;
  state_.gear = gear;
  std::fill(delay_.begin(), delay_.end(), 0.0);
  delay_head_ = 0;
}

void VehicleModel::step(const VehicleCommand& command) {
  const VehicleParams& p = params_;
  // --- steering: dead time (ring buffer), then saturation, first-order lag, rate limit ---------
  double delayed = command.steering;
  if (!delay_.empty()) {
    delayed = delay_[delay_head_];
    delay_[delay_head_] = command.steering;
    delay_head_ = (delay_head_ + 1) % delay_.size();
  }
  if (!std::isfinite(delayed)) delayed = state_.steering;  // a broken set-point holds the wheels
  delayed = std::clamp(delayed, -p.max_steering, p.max_steering);
  const double steer0 = state_.steering;
  double rate = p.steering_time_constant > 0.0 ? (delayed - steer0) / p.steering_time_constant
                                               : (delayed - steer0) / dt_;
  rate = std::clamp(rate, -p.max_steering_rate, p.max_steering_rate);
  // Exact first-order step would overshoot nothing here since dt << tau; clamp to the target
  // anyway.
  double steer1 = steer0 + rate * dt_;
  if ((delayed - steer0) * (delayed - steer1) < 0.0) steer1 = delayed;
  steer1 = std::clamp(steer1, -p.max_steering, p.max_steering);

  // --- drive: gear only at standstill, first-order lag toward the set-point, acceleration limit
  double target = std::isfinite(command.speed) ? command.speed : 0.0;
  const double v0 = state_.speed;
  if (target != 0.0) {
    const Gear wanted = target > 0.0 ? Gear::Forward : Gear::Backward;
    if (wanted != state_.gear) {
      if (v0 == 0.0) {
        state_.gear = wanted;  // the gearbox shifts only while the machine stands
      } else {
        target = 0.0;  // brake first
      }
    }
  }
  if (state_.gear == Gear::Forward) {
    target = std::clamp(target, 0.0, p.max_speed_forward);
  } else {
    target = std::clamp(target, -p.max_speed_backward, 0.0);
  }
  double accel =
      p.speed_time_constant > 0.0 ? (target - v0) / p.speed_time_constant : (target - v0) / dt_;
  accel = std::clamp(accel, -p.max_acceleration, p.max_acceleration);
  double v1 = v0 + accel * dt_;
  if ((target - v0) * (target - v1) < 0.0) v1 = target;
  if (target == 0.0 && std::abs(v1) < kStandstill) v1 = 0.0;

  // --- kinematics: exact arc with the step means of speed and steering -------------------------
  const double v = 0.5 * (v0 + v1);
  const double delta = 0.5 * (steer0 + steer1);
  const double w = v * std::tan(delta) / p.wheelbase;  // yaw rate [rad/s]
  const double yaw0 = state_.pose.yaw;
  const double dyaw = w * dt_;
  double dx, dy;
  if (std::abs(dyaw) < 1e-9) {
    // Second-order expansion of the arc: avoids 0/0 for straight driving.
    dx = v * dt_ * (std::cos(yaw0) - 0.5 * dyaw * std::sin(yaw0));
    dy = v * dt_ * (std::sin(yaw0) + 0.5 * dyaw * std::cos(yaw0));
  } else {
    const double r = v / w;
    dx = r * (std::sin(yaw0 + dyaw) - std::sin(yaw0));
    dy = -r * (std::cos(yaw0 + dyaw) - std::cos(yaw0));
  }
  state_.pose.x += dx;
  state_.pose.y += dy;
  state_.pose.yaw = normalizeAngle(yaw0 + dyaw);
  state_.speed = v1;
  state_.steering = steer1;
  state_.distance += std::abs(v) * dt_;
}

}  // namespace sitenav
