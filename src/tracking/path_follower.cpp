#include "sitenav/tracking/path_follower.hpp"

#include <algorithm>
#include <cmath>

#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {

const char* toString(FollowerStatus s) {
  switch (s) {
    case FollowerStatus::Driving:
      return "driving";
    case FollowerStatus::ChangingDirection:
      return "changing_direction";
    case FollowerStatus::Settling:
      return "settling";
    case FollowerStatus::WaitingForLocalization:
      return "waiting_for_localization";
    case FollowerStatus::StoppedUncertain:
      return "stopped_uncertain";
    case FollowerStatus::Reached:
      return "reached";
    case FollowerStatus::StoppedShort:
      return "stopped_short";
    case FollowerStatus::Aborted:
      return "aborted";
  }
  return "unknown";
}

const char* toString(AbortReason r) {
  switch (r) {
    case AbortReason::None:
      return "none";
    case AbortReason::LateralErrorLimit:
      return "lateral_error_limit";
    case AbortReason::NoProgress:
      return "no_progress";
    case AbortReason::LocalizationInvalid:
      return "localization_invalid";
    case AbortReason::EmptyTrajectory:
      return "empty_trajectory";
    case AbortReason::Localization:
      return "localization";
  }
  return "unknown";
}

PathFollower::PathFollower(Trajectory trajectory, const VehicleParams& vehicle,
                           const ControllerConfig& config,
                           std::shared_ptr<const FootprintChecker> site)
    : trajectory_(std::move(trajectory)),
      vehicle_(vehicle),
      config_(config),
      profile_(trajectory_, vehicle, config),
      controller_(vehicle, config),
      speed_filter_(std::max(1, config.speed_filter_samples)),
      site_(std::move(site)) {
  footprint_radius_ = vehicle.footprintRadius();
  original_segments_ = trajectory_.segments().size();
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
  speed_filter_.reset();
  settle_ = Settle::None;
  settle_s_ = hold_start_ = check_time_ = check_sigma_ = settle_time_ = 0.0;
  if (trajectory_.segments().size() > original_segments_) {
    // Drop the re-approaches of the previous run.
    std::vector<TrajectorySegment> segs(
        trajectory_.segments().begin(),
        trajectory_.segments().begin() + static_cast<std::ptrdiff_t>(original_segments_));
    trajectory_ = Trajectory(std::move(segs));
    profile_ = SpeedProfile(trajectory_, vehicle_, config_);
  }
  corrections_ = 0;
  wait_since_ = -1.0;
  wait_stalled_ = false;
  off_plan_ = false;
  off_plan_until_ = -1.0;
  have_last_pose_ = false;
  wait_time_ = 0.0;
  fix_age_ = 0.0;
  correction_try_ = -1.0;
  controller_.reset();
}

namespace {
/// Std. dev. of an estimate across a direction of travel `yaw` [m]: sqrt(n^T P n).
double lateralSigma(const Estimate& e, double yaw) {
  const double nx = -std::sin(yaw), ny = std::cos(yaw);
  const double v = nx * nx * e.covariance(0, 0) + 2.0 * nx * ny * e.covariance(0, 1) +
                   ny * ny * e.covariance(1, 1);
  return std::isfinite(v) && v > 0.0 ? std::sqrt(v) : 0.0;
}
/// Std. dev. across the path after driving `distance` more metres with the present heading
/// error [m]: sqrt(J P J^T), J = (-sin yaw, cos yaw, distance).
double arrivalLateralSigma(const Estimate& e, double yaw, double distance) {
  const Eigen::Vector3d J(-std::sin(yaw), std::cos(yaw), distance);
  const double v = J.dot(e.covariance * J);
  return std::isfinite(v) && v > 0.0 ? std::sqrt(v) : 0.0;
}
}  // namespace

void PathFollower::beginHold(double sigma) {
  settle_ = Settle::Holding;
  hold_start_ = time_;
  check_time_ = time_;
  check_sigma_ = sigma;
  status_ = FollowerStatus::Settling;
}

bool PathFollower::holdFinished(double arrival_sigma, double sigma) {
  const double held = time_ - hold_start_;
  // At least the segment-start hold: the drive has come to rest and the fixes start to average.
  if (held < config_.segment_start_hold) return false;
  if (arrival_sigma <= config_.settle_sigma || held >= config_.settle_max_time) return true;
  if (time_ - check_time_ >= config_.settle_check_time) {
    // Standing no longer shrinks the covariance (a localizer without averaging): stop waiting;
    // not in an outage, which ends (the hold stays bounded by settle_max_time).
    if (sigma > 0.98 * check_sigma_ && !inOutage()) return true;
    check_time_ = time_;
    check_sigma_ = sigma;
  }
  return false;
}

double PathFollower::uncertaintySpeedCap(const Pose2& pose, double sigma_fp, double k, double along,
                                         double v_stop) const {
  const double need = requiredClearance(sigma_fp, k);
  constexpr double kCap = 10.0;
  const double here = site_->clearanceAbove(pose, off_plan_ ? 4.0 : need, kCap);
  if (here < need) return 0.0;
  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  // The drive follows a speed set-point with its lag and the controller period.
  const double lag =
      vehicle_.speed_time_constant + (config_.rate_hz > 0.0 ? 1.0 / config_.rate_hz : 0.05);
  double cap = kCap;
  if (off_plan_ && k * sigma_fp > 0.01) {
    // Off the plan (the estimate jumped back after an outage, the drive ran wide) the planned
    // poses ahead say little of where the machine goes, nor does the commanded steering, which
    // the wheels follow late: never faster than it can stop within the clearance it has. Driving
    // a metre changes the clearance by at most 1 + r kappa_max metres (a translation of one
    // metre and a turn of kappa_max radians, which moves no footprint point more than r).
    const double room = (here - need) / (1.0 + footprint_radius_ * vehicle_.maxCurvature()) -
                        std::abs(v_stop) * lag;
    if (room <= 0.0) return 0.0;
    cap = std::sqrt(2.0 * config_.deceleration * room);
  }
  // Where the machine is going, not only where the plan goes: off the path (a poor estimate
  // steers it away) the planned poses ahead may be clear while its own course is not. The arc
  // of the present steering over the stopping distance must fit, or it brakes now. Only with an
  // uncertain estimate: a known pose follows the plan, whose poses are checked below (the
  // constant-steering arc would clip corners the plan turns away from).
  if (k * sigma_fp > 0.01) {
    const double g = sign(seg.direction);
    const double kappa = std::tan(last_steering_) / vehicle_.wheelbase;
    // Not past the segment end: the machine stops there anyway (a turn that ends before a wall
    // must not be extrapolated into it).
    const double reach =
        std::min(stoppingDistance(std::abs(v_stop), vehicle_) + 0.5, seg.curve.length() - along);
    constexpr double kArcStep = 0.25;
    // Along the arc every footprint point moves at most (1 + r |kappa|) per metre and the
    // clearance is 1-Lipschitz in that motion: a pose clear by D more than needed proves the
    // poses within D / (1 + r |kappa|) clear too, without a look-up.
    const double arc_lipschitz = 1.0 + footprint_radius_ * std::abs(kappa);
    double proven = 0.0;  // [m] of arc proven clear
    Pose2 q = pose;
    for (double d = kArcStep; d <= reach + 1e-9; d += kArcStep) {
      const double mid = q.yaw + 0.5 * g * kappa * kArcStep;
      q.x += g * kArcStep * std::cos(mid);
      q.y += g * kArcStep * std::sin(mid);
      q.yaw = normalizeAngle(q.yaw + g * kappa * kArcStep);
      if (d < proven) continue;
      const double c = site_->clearanceAbove(q, need, kCap);
      if (c < need) return 0.0;
      proven = d + (c - need) / arc_lipschitz;
    }
  }
  const double cruise = std::max(config_.cruise_speed_forward, config_.cruise_speed_backward);
  const double horizon = config_.uncertainty_horizon > 0.0
                             ? config_.uncertainty_horizon
                             : stoppingDistance(cruise, vehicle_) +
                                   cruise * cruise / (2.0 * config_.deceleration) + 2.0;
  const double length = seg.curve.length();
  constexpr double kStep = 0.5;  // [m] the clearance is 1-Lipschitz in the motion: fine enough
  // As above along the planned curve (its curvature is within the machine's limit).
  const double lipschitz = 1.0 + footprint_radius_ * vehicle_.maxCurvature();
  double proven = 0.0;  // [m] beyond `along` proven clear
  for (double d = kStep; d <= horizon && along + d <= length + kStep; d += kStep) {
    if (d < proven) continue;
    const Pose2 q = seg.poseAt(along + d);
    const double c = site_->clearanceAbove(q, need, kCap);
    if (c >= need) {
      proven = d + (c - need) / lipschitz;
      continue;
    }
    // Stop a step before it, allowing for what the present speed rolls on during the lag.
    const double room = d - kStep - std::abs(v_stop) * lag;
    if (room <= 0.0) return 0.0;
    return std::min(cap, std::sqrt(2.0 * config_.deceleration * room));
  }
  return cap;
}

void PathFollower::applyUncertainty(Command& cmd, const Pose2& pose, double sigma_fp, double along,
                                    double v_stop, bool standing, double dt) {
  if (!site_ || !(config_.uncertainty_k > 0.0)) {
    wait_since_ = -1.0;
    wait_stalled_ = false;
    return;
  }
  // Standing for another reason (a hold, the final stop) neither ends a wait nor starts one:
  // a wait ends when the machine moves on, or with its bound.
  if (cmd.speed == 0.0) return;
  // Hysteresis: a machine that stopped for its uncertainty moves on only when one more sigma
  // fits (so it does not creep along the edge of the bound, stopping and going), unless waiting
  // has stopped helping; then the bound itself is enough.
  const bool waiting = wait_since_ >= 0.0;
  const double k = config_.uncertainty_k + (waiting && !wait_stalled_ ? 1.0 : 0.0);
  const double cap = uncertaintySpeedCap(pose, sigma_fp, k, along, v_stop);
  // Below creep speed the machine follows the cap down only while it still rolls: a cap that
  // stays just above zero must not keep it inching for ever outside the (bounded) wait.
  const bool rolling = !standing && v_stop > 0.5 * config_.creep_speed;
  if (cap >= config_.creep_speed || (cap > 0.0 && rolling)) {
    // The wait is over once the machine has got somewhere: moving off and stopping again within
    // a metre is the same wait (its bound holds; no stop-and-go for ever at the edge).
    if (wait_since_ < 0.0 || (pose.position() - wait_position_).norm() >= 1.0) {
      wait_since_ = -1.0;
      wait_stalled_ = false;
    }
    if (std::abs(cmd.speed) > cap) cmd.speed = std::copysign(cap, cmd.speed);
    return;
  }
  applyUncertaintyWait(cmd, sigma_fp, standing, dt);
}

void PathFollower::applyUncertaintyWait(Command& cmd, double sigma_fp, bool standing, double dt) {
  // It does not fit (here or just ahead): brake, and wait standing for a better fix.
  cmd.speed = 0.0;
  status_ = FollowerStatus::WaitingForLocalization;
  progress_time_ = time_;  // waiting on purpose is not a lack of progress
  if (!standing) return;
  if (wait_since_ < 0.0) {
    wait_since_ = wait_check_time_ = time_;
    wait_check_sigma_ = sigma_fp;
    wait_position_ = last_pose_.position();
  }
  wait_time_ += std::max(0.0, dt);
  bool hopeless = time_ - wait_since_ >= config_.uncertainty_wait_max_s;
  if (time_ - wait_check_time_ >= config_.settle_check_time) {
    // Waiting helps while the fixes still average the uncertainty down (white errors); a
    // correlated error or a localizer that reports its raw sensor noise stays: first drop the
    // hysteresis sigma, then stop waiting.
    // In an outage nothing shrinks sigma until the fix returns: that is no reason to give up
    // (the wait stays bounded by uncertainty_wait_max_s).
    if (sigma_fp >= 0.995 * wait_check_sigma_ && !inOutage()) {
      if (wait_stalled_) hopeless = true;
      wait_stalled_ = true;
    }
    wait_check_time_ = time_;
    wait_check_sigma_ = sigma_fp;
  }
  if (hopeless) {
    status_ = FollowerStatus::StoppedUncertain;
    abort_ = AbortReason::Localization;
  }
}

double PathFollower::segmentClearance() const {
  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  const double length = seg.curve.length();
  constexpr double kStep = 0.5, kExactBelow = 4.0;
  double least = 10.0;
  for (double s = 0.0;; s += kStep) {
    least =
        std::min(least, site_->clearanceAbove(seg.poseAt(std::min(s, length)), kExactBelow, 10.0));
    if (s >= length) break;
  }
  return least;
}

bool PathFollower::holdForSegment(double sigma_fp, double dt) {
  if (start_hold_done_) return false;
  if (!waits_allowed_) {  // not here: the rule stops the machine where it must
    start_hold_done_ = true;
    return false;
  }
  const double k = config_.uncertainty_k;
  if (!site_ || !(k > 0.0) || !(config_.uncertainty_start_hold_s > 0.0) || !(k * sigma_fp > 0.01) ||
      !segment_started_) {
    start_hold_done_ = true;
    return false;
  }
  // Computed once per segment, when it first matters (an uncertain estimate at its start).
  if (start_hold_since_ < 0.0) {
    start_hold_since_ = start_check_time_ = time_;
    start_check_sigma_ = sigma_fp;
    segment_clearance_ = segmentClearance();
  }
  if (requiredClearance(sigma_fp, k + 1.0) <= segment_clearance_ ||
      time_ - start_hold_since_ >= config_.uncertainty_start_hold_s) {
    start_hold_done_ = true;
    return false;
  }
  if (time_ - start_check_time_ >= config_.settle_check_time) {
    // Standing no longer helps (a correlated error, a localizer without averaging): drive, and
    // let the rule stop the machine where it must.
    if (sigma_fp >= 0.995 * start_check_sigma_ && !inOutage()) {
      start_hold_done_ = true;
      return false;
    }
    start_check_time_ = time_;
    start_check_sigma_ = sigma_fp;
  }
  wait_time_ += std::max(0.0, dt);
  return true;
}

bool PathFollower::correctionFits(const TrajectorySegment& seg, double sigma_fp) const {
  const double kmax = 0.9 * vehicle_.maxCurvature();
  const double need = requiredClearance(sigma_fp);
  const double length = seg.curve.length();
  const int n = std::max(2, static_cast<int>(std::ceil(length / 0.1)) + 1);
  for (int i = 0; i < n; ++i) {
    const double s = length * i / (n - 1);
    const double u = seg.curve.paramAtArcLength(s);
    if (!(std::abs(seg.curve.curvature(u)) <= kmax)) return false;
    if (site_->clearanceAbove(seg.poseAt(s), need, 10.0) < need) return false;
  }
  return true;
}

bool PathFollower::startCorrection(const Pose2& pose, double sigma_fp) {
  if (!site_ || corrections_ >= config_.max_corrections) return false;
  const Gear g = trajectory_.segments().back().direction;
  const Gear away = g == Gear::Forward ? Gear::Backward : Gear::Forward;
  const Vec2 d = target_.heading() * sign(g);  // direction of travel on arrival
  const double d0 = config_.correction_distance > 0.0
                        ? config_.correction_distance
                        : 2.0 * vehicle_.wheelbase + config_.look_ahead_base;
  for (const double f : {1.0, 0.7, 0.5, 1.4}) {
    const Vec2 q = target_.position() - f * d0 * d;
    const Pose2 pre{q.x(), q.y(), target_.yaw};
    if ((pre.position() - pose.position()).norm() < 0.5) continue;
    TrajectorySegment a{away, interpolateWaypoints({pose, pre}, away), {pose, pre}};
    TrajectorySegment b{g, interpolateWaypoints({pre, target_}, g), {pre, target_}};
    if (!correctionFits(a, sigma_fp) || !correctionFits(b, sigma_fp)) continue;
    std::vector<TrajectorySegment> segs = trajectory_.segments();
    segs.push_back(std::move(a));
    segs.push_back(std::move(b));
    trajectory_ = Trajectory(std::move(segs));
    profile_ = SpeedProfile(trajectory_, vehicle_, config_);  // allocates: once per correction
    ++corrections_;
    startSegment(segment_ + 1, pose);
    return true;
  }
  return false;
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
  settle_ = Settle::None;
  start_hold_done_ = false;
  start_hold_since_ = -1.0;
  if (config_.settle && index + 1 == static_cast<int>(trajectory_.segments().size())) {
    settle_ = Settle::Pending;
    // A last segment shorter than settle_distance settles at its start (after the gear change).
    settle_s_ = std::max(best_progress_, curve.length() - config_.settle_distance);
  }
}

Command PathFollower::finalCommandKeep(Command c) const {
  c = finalCommand(c);
  c.status = status_;
  return c;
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
  // Stop prediction and standstill read the averaged speed: one noisy odometry sample near zero
  // must not count as standing while the machine still rolls.
  const double v_avg = speed_filter_.push(v);
  // For the stop prediction the smaller of sample and average: the average lags a braking
  // machine (it would predict too long a stop and stop early), a single sample is noisy.
  const double v_stop = std::min(std::abs(v), std::abs(v_avg));
  const Pose2& pose = estimate.pose;
  fix_age_ = std::isfinite(estimate.fix_age_s) ? estimate.fix_age_s : 0.0;
  const double sigma = estimate.positionSigma();
  cmd.position_sigma = sigma;
  const double sigma_fp = estimate.footprintSigma(footprint_radius_);
  cmd.footprint_sigma = sigma_fp;
  if (!segment_started_) startSegment(0, pose);

  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  const Gear gear = seg.direction;
  const double travel_yaw = normalizeAngle(pose.yaw + (gear == Gear::Backward ? kPi : 0.0));
  const double window = config_.closest_point_window;

  // Progress is the projection of the REAR AXLE, not of the look-ahead point: the look-ahead
  // runs past the segment end long before the machine gets there.
  const TrackingErrors rear =
      trackingErrors(seg.curve, pose.position(), travel_yaw, u_rear_, window);
  u_rear_ = rear.u;
  const double length = seg.curve.length();
  const double along = seg.curve.arcLengthAt(rear.u) + rear.beyond;
  const double remaining = length - along;
  cmd.rear_lateral_error = rear.lateral;
  // Off the plan: the uncertainty rule then also bounds the speed by the clearance at hand, until
  // the machine has been back on it for kOffPlanHold (the controller's transient: the heading
  // error of the way back swings the footprint for a while). An estimate that jumps (a fix
  // returning after an outage, a change of fix quality) starts that transient too.
  const bool jumped = have_last_pose_ && (pose.position() - last_pose_.position()).norm() >
                                             std::abs(v) * std::max(0.0, dt) + kOffPlanLateral;
  if (jumped || std::abs(rear.lateral) > kOffPlanLateral ||
      std::abs(rear.heading) > kOffPlanHeading)
    off_plan_until_ = time_ + kOffPlanHold;
  off_plan_ = time_ < off_plan_until_;
  last_pose_ = pose;
  have_last_pose_ = true;
  cmd.remaining = remaining;
  cmd.gear = gear;
  cmd.segment = segment_;

  // The abort limit widens with the estimate's uncertainty across the path: 4 sigma of a 5 m fix
  // is no evidence that the machine left the path.
  const double path_yaw = normalizeAngle(travel_yaw + rear.heading);
  cmd.lateral_limit = std::max(config_.max_lateral_error,
                               config_.lateral_abort_sigmas * lateralSigma(estimate, path_yaw));
  if (std::abs(rear.lateral) > cmd.lateral_limit) {
    // A machine that stands does not leave its path: an estimate that walks off it then is the
    // localization failing (a correlated error wandering during a wait), not the drive.
    // So is one that inches in and out of an uncertainty wait.
    const bool still = (std::abs(v_avg) < config_.standstill_speed || wait_since_ >= 0.0) &&
                       site_ && config_.uncertainty_k > 0.0;
    status_ = still ? FollowerStatus::StoppedUncertain : FollowerStatus::Aborted;
    abort_ = still ? AbortReason::Localization : AbortReason::LateralErrorLimit;
    return finalCommand(cmd);
  }
  if (along > best_progress_ + 0.1) {
    best_progress_ = along;
    progress_time_ = time_;
  } else if (settle_ == Settle::Holding || time_ < hold_until_) {
    progress_time_ = time_;  // standing on purpose is not a lack of progress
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
    const Vec2 ref_la =
        rear.point + (la - pose.position()).norm() * Vec2(std::cos(ref_yaw), std::sin(ref_yaw));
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
  const bool standing = std::abs(v_avg) < config_.standstill_speed;
  const bool settle_worth =
      waits_allowed_ && sigma > config_.settle_sigma && sigma <= config_.settle_max_sigma;
  // What counts for the hold is the uncertainty on ARRIVAL: a heading error carries the position
  // sideways over the distance still to drive, lateral' = lateral + D psi_err (D = remaining),
  // and standing does not shrink it, so a poorer heading needs a tighter position before the
  // machine moves on. Linear propagation with J = (n_x, n_y, D), n the path normal:
  // sigma_lat'^2 = J P J^T, which keeps the correlation of lateral and heading error.
  const double arrival_sigma =
      std::max(sigma, arrivalLateralSigma(estimate, path_yaw, std::max(0.0, remaining)));
  if (settle_ == Settle::Pending && along >= settle_s_ - 1e-9 && time_ >= hold_until_) {
    // At the settle point (a short last segment: its start) or past it: hold if it helps.
    if (settle_worth && standing)
      beginHold(sigma);
    else if (!settle_worth || along > settle_s_ + 0.5)
      settle_ = Settle::Done;
  }
  if (settle_ == Settle::Pending && along < settle_s_ && settle_worth)
    settle_ = Settle::Approaching;
  if (!waits_allowed_ && settle_ == Settle::Approaching) settle_ = Settle::Pending;
  if (time_ < hold_until_) {
    status_ = FollowerStatus::ChangingDirection;
    cmd.speed = 0.0;
  } else if (holdForSegment(sigma_fp, dt)) {
    status_ = FollowerStatus::WaitingForLocalization;
    cmd.speed = 0.0;
    progress_time_ = time_;
  } else if (settle_ == Settle::Holding) {
    cmd.speed = 0.0;
    status_ = FollowerStatus::Settling;
    settle_time_ += std::max(0.0, dt);
    if (!waits_allowed_ || holdFinished(arrival_sigma, sigma)) {
      settle_ = Settle::DoneAfterHold;
      // Restart: the drive accelerates from rest and the profile resumes.
      progress_time_ = time_;
    }
  } else if (settle_ == Settle::Approaching) {
    // Brake toward the settle stop like toward a segment end; hold once standing there.
    const double to_stop = settle_s_ - along;
    status_ = FollowerStatus::Driving;
    if (profile_.shouldStop(to_stop, v_stop, dt) || to_stop <= 0.0) {
      cmd.speed = 0.0;
      if (standing) beginHold(sigma);
    } else {
      const double creep = config_.creep_speed;
      const double cap = std::sqrt(creep * creep + 2.0 * config_.deceleration * to_stop);
      cmd.speed = sign(gear) * std::min(profile_.speedAt(segment_, along), cap);
    }
  } else {
    if (!stopping_ && profile_.shouldStop(remaining, v_stop, dt)) stopping_ = true;
    if (stopping_) {
      cmd.speed = 0.0;
      const bool last = segment_ + 1 >= static_cast<int>(trajectory_.segments().size());
      status_ = last ? FollowerStatus::Driving : FollowerStatus::ChangingDirection;
      if (standing) {
        if (last) {
          const double pos_err = (pose.position() - target_.position()).norm();
          const double yaw_err = std::abs(normalizeAngle(pose.yaw - target_.yaw));
          const bool on_mark = pos_err <= vehicle_.arrival_tolerance_m &&
                               yaw_err <= deg2rad(vehicle_.arrival_tolerance_deg);
          const bool knows =
              sigma <= config_.correction_max_sigma_share * vehicle_.arrival_tolerance_m;
          const bool accepted = pos_err <= config_.goal_position_tolerance &&
                                yaw_err <= deg2rad(config_.goal_heading_tolerance_deg);
          // Correct towards the arrival tolerance while the estimate knows enough to, and in any
          // case when the stop is outside the acceptance bound.
          const bool correct = !on_mark && (knows || !accepted);
          // While waiting for a re-approach to fit, it is tried again once per settle check.
          bool started = false;
          if (correct &&
              (correction_try_ < 0.0 || time_ - correction_try_ >= config_.settle_check_time)) {
            correction_try_ = time_;
            started = startCorrection(pose, sigma_fp);
            if (started) correction_try_ = -1.0;
          }
          if (!started) {
            const bool uncertain_rule = site_ && config_.uncertainty_k > 0.0;
            if (accepted) {
              status_ = FollowerStatus::Reached;
            } else if (correct && corrections_ < config_.max_corrections && uncertain_rule &&
                       config_.uncertainty_k * sigma_fp > 0.01) {
              // A re-approach would be needed but does not fit with this uncertainty: wait for
              // a better fix like anywhere else, then stop uncertain.
              applyUncertaintyWait(cmd, sigma_fp, standing, dt);
              if (!isFinal(status_)) return finalCommandKeep(cmd);
            } else if (uncertain_rule && 2.0 * sigma > config_.goal_position_tolerance) {
              // Off the mark by an estimate that cannot resolve the acceptance bound: the
              // localization, not the drive, is what failed.
              status_ = FollowerStatus::StoppedUncertain;
              abort_ = AbortReason::Localization;
            } else {
              status_ = FollowerStatus::StoppedShort;
            }
            return finalCommand(cmd);
          }
          cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
          cmd.segment = segment_;
          cmd.status = status_;
          return cmd;
        }
        startSegment(segment_ + 1, pose);
        cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
        cmd.segment = segment_;
      }
    } else {
      status_ = FollowerStatus::Driving;
      double speed = profile_.speedAt(segment_, along);
      if (settle_ == Settle::DoneAfterHold) speed = std::min(speed, config_.settle_approach_speed);
      cmd.speed = sign(gear) * speed;
    }
  }
  applyUncertainty(cmd, pose, sigma_fp, along, v_stop, standing, dt);
  if (isFinal(status_)) return finalCommand(cmd);
  cmd.status = status_;
  cmd.abort_reason = abort_;
  return cmd;
}

}  // namespace sitenav
