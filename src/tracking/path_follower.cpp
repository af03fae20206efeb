#include "sitenav/tracking/path_follower.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

const char* toString(FollowerStatus s) {
  switch (s) {
    case FollowerStatus::Driving: return "driving";
    case FollowerStatus::ChangingDirection: return "changing_direction";
    case FollowerStatus::Reached: return "reached";
    case FollowerStatus::StoppedShort: return "stopped_short";
    case FollowerStatus::Aborted: return "aborted";
  }
  return "unknown";
}

const char* toString(AbortReason r) {
  switch (r) {
    case AbortReason::None: return "none";
    case AbortReason::LateralErrorLimit: return "lateral_error_limit";
    case AbortReason::NoProgress: return "no_progress";
    case AbortReason::LocalizationInvalid: return "localization_invalid";
    case AbortReason::EmptyTrajectory: return "empty_trajectory";
  }
  return "unknown";
}

PathFollower::PathFollower(Trajectory trajectory, const VehicleParams& vehicle,
                           const ControllerConfig& config)
    : trajectory_(std::move(trajectory)),
      vehicle_(vehicle),
      config_(config),
      profile_(trajectory_, vehicle, config),
      controller_(vehicle, config) {
  if (!trajectory_.empty()) {
    const TrajectorySegment& last = trajectory_.segments().back();
    if (!last.waypoints.empty()) {
      target_ = last.waypoints.back();
    } else if (!last.curve.empty()) {
      const Vec2 p = last.curve.point(last.curve.uMax());
      const Vec2 t = last.curve.tangent(last.curve.uMax()) * sign(last.direction);
      target_ = Pose2{p.x(), p.y(), std::atan2(t.y(), t.x())};
    }
  }
  reset();
}

void PathFollower::reset() {
  status_ = FollowerStatus::ChangingDirection;
  abort_ = AbortReason::None;
  segment_ = 0;
  segment_started_ = false;
  stopping_ = false;
  time_ = 0.0;
  hold_until_ = 0.0;
  u_rear_ = u_look_ = 0.0;
  best_progress_ = 0.0;
  progress_time_ = 0.0;
  invalid_since_ = -1.0;
  last_steering_ = 0.0;
  controller_.reset();
}

void PathFollower::startSegment(int index, const Pose2& pose) {
  segment_ = index;
  segment_started_ = true;
  stopping_ = false;
  controller_.reset();
  const CubicBSpline& curve = trajectory_.segments()[static_cast<std::size_t>(index)].curve;
  // The segment starts where the machine stands: search near its beginning only, so a segment
  // that returns close to its start cannot capture the rear axle at its far end.
  u_rear_ = curve.closestPointNear(pose.position(), curve.uMin(), config_.closest_point_window).u;
  u_look_ = u_rear_;
  best_progress_ = curve.arcLengthAt(u_rear_);
  progress_time_ = time_;
  hold_until_ = time_ + config_.segment_start_hold;
  status_ = FollowerStatus::ChangingDirection;
}

Command PathFollower::finalCommand(Command c) const {
  c.speed = 0.0;
  c.steering = last_steering_;
  c.status = status_;
  c.abort_reason = abort_;
  c.segment = segment_;
  return c;
}

Command PathFollower::step(const Estimate& estimate, double measured_speed, double dt) {
  Command cmd;
  time_ += std::max(0.0, dt);
  if (isFinal(status_)) return finalCommand(cmd);
  if (trajectory_.empty() || trajectory_.segments().front().curve.empty()) {
    status_ = FollowerStatus::Aborted;
    abort_ = AbortReason::EmptyTrajectory;
    return finalCommand(cmd);
  }
  // Localization lost: stand still and wait; abort when it stays lost.
  const bool finite = std::isfinite(estimate.pose.x) && std::isfinite(estimate.pose.y) &&
                      std::isfinite(estimate.pose.yaw);
  if (!estimate.valid || !finite) {
    if (invalid_since_ < 0.0) invalid_since_ = time_;
    if (time_ - invalid_since_ >= config_.localization_timeout) {
      status_ = FollowerStatus::Aborted;
      abort_ = AbortReason::LocalizationInvalid;
    }
    cmd = finalCommand(cmd);
    cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
    return cmd;
  }
  invalid_since_ = -1.0;
  const double v = std::isfinite(measured_speed) ? measured_speed : 0.0;
  const Pose2& pose = estimate.pose;
  if (!segment_started_) startSegment(0, pose);

  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  const Gear gear = seg.direction;
  const double travel_yaw = normalizeAngle(pose.yaw + (gear == Gear::Backward ? kPi : 0.0));
  const double window = config_.closest_point_window;

  // Progress is the projection of the REAR AXLE, not of the look-ahead point: the look-ahead
  // runs past the segment end long before the machine gets there.
  const TrackingErrors rear = trackingErrors(seg.curve, pose.position(), travel_yaw, u_rear_, window);
  u_rear_ = rear.u;
  const double length = seg.curve.length();
  const double along = seg.curve.arcLengthAt(rear.u) + rear.beyond;
  const double remaining = length - along;
  cmd.rear_lateral_error = rear.lateral;
  cmd.remaining = remaining;
  cmd.gear = gear;
  cmd.segment = segment_;

  if (std::abs(rear.lateral) > config_.max_lateral_error) {
    status_ = FollowerStatus::Aborted;
    abort_ = AbortReason::LateralErrorLimit;
    return finalCommand(cmd);
  }
  if (along > best_progress_ + 0.1) {
    best_progress_ = along;
    progress_time_ = time_;
  } else if (time_ - progress_time_ > config_.no_progress_time && !stopping_) {
    status_ = FollowerStatus::Aborted;
    abort_ = AbortReason::NoProgress;
    return finalCommand(cmd);
  }

  // Steering: look-ahead point (equation 10), errors at its closest point, equation 11.
  const Vec2 la = lookAheadPoint(pose, v, gear, config_);
  TrackingErrors e = trackingErrors(seg.curve, la, travel_yaw, u_look_, window);
  u_look_ = e.u;
  if (config_.curvature_compensation) {
    // The errors of a perfectly placed machine: rear axle at its projection, heading along the
    // path there. Subtracting them leaves only the real deviation (see ControllerConfig).
    const double ref_yaw = normalizeAngle(travel_yaw + rear.heading);
    const Vec2 ref_la = rear.point + (la - pose.position()).norm() * Vec2(std::cos(ref_yaw), std::sin(ref_yaw));
    const TrackingErrors ref = trackingErrors(seg.curve, ref_la, ref_yaw, u_look_, window);
    e.lateral -= ref.lateral;
    e.heading = normalizeAngle(e.heading - ref.heading);
  }
  if (config_.curvature_feedforward != 0.0) {
    // Feed-forward curvature a little ahead of the rear axle: the steering needs that long.
    const double s_ff = along + std::abs(v) * config_.feedforward_preview_time;
    e.curvature = s_ff >= length ? 0.0 : seg.curve.curvature(seg.curve.paramAtArcLength(s_ff));
  }
  cmd.look_ahead = la;
  cmd.lateral_error = e.lateral;
  cmd.heading_error = e.heading;
  cmd.steering = controller_.update(e, v, gear, dt);
  last_steering_ = cmd.steering;

  // Speed: hold at the segment start, follow the profile, stop on the projected remaining distance.
  const bool standing = std::abs(v) < config_.standstill_speed;
  if (time_ < hold_until_) {
    status_ = FollowerStatus::ChangingDirection;
    cmd.speed = 0.0;
  } else {
    if (!stopping_ && profile_.shouldStop(remaining, v, dt)) stopping_ = true;
    if (stopping_) {
      cmd.speed = 0.0;
      const bool last = segment_ + 1 >= static_cast<int>(trajectory_.segments().size());
      status_ = last ? FollowerStatus::Driving : FollowerStatus::ChangingDirection;
      if (standing) {
        if (last) {
          const double pos_err = (pose.position() - target_.position()).norm();
          const double yaw_err = std::abs(normalizeAngle(pose.yaw - target_.yaw));
          status_ = (pos_err <= config_.goal_position_tolerance &&
                     yaw_err <= deg2rad(config_.goal_heading_tolerance_deg))
                        ? FollowerStatus::Reached
                        : FollowerStatus::StoppedShort;
          return finalCommand(cmd);
        }
        startSegment(segment_ + 1, pose);
        cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
        cmd.segment = segment_;
      }
    } else {
      status_ = FollowerStatus::Driving;
      cmd.speed = sign(gear) * profile_.speedAt(segment_, along);
    }
  }
  cmd.status = status_;
  cmd.abort_reason = abort_;
  return cmd;
}

}  // namespace sitenav
