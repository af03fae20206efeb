#include "sitenav/tracking/path_follower.hpp"

#include <algorithm>
#include <cmath>

#include "sitenav/planning/reapproach.hpp"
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
      config_(forMachine(config, vehicle)),
      profile_(trajectory_, vehicle, config_, site.get()),
      controller_(vehicle, config_),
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
  phase_ = Phase::GearChange;
  time_ = 0.0;
  hold_until_ = 0.0;
  u_rear_ = u_look_ = 0.0;
  best_progress_ = 0.0;
  progress_time_ = 0.0;
  invalid_since_.reset();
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
    profile_ = SpeedProfile(trajectory_, vehicle_, config_, site_.get());
  }
  corrections_ = 0;
  wait_.reset();
  off_plan_ = false;
  off_plan_until_.reset();
  last_pose_.reset();
  wait_time_ = 0.0;
  fix_age_ = 0.0;
  correction_try_.reset();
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

/// The input of one control period.
struct PathFollower::Tick {
  Pose2 pose;
  double dt = 0.0;             ///< [s] since the last call (>= 0)
  double v = 0.0;              ///< [m/s] measured speed (0 when not finite)
  double v_avg = 0.0;          ///< [m/s] its moving average (standstill)
  double v_stop = 0.0;         ///< [m/s] for the stop prediction: min(|sample|, |average|)
  double sigma = 0.0;          ///< [m] position sigma
  double sigma_fp = 0.0;       ///< [m] footprint sigma
  double arrival_sigma = 0.0;  ///< [m] sigma across the path on arrival
  Gear gear = Gear::Forward;   ///< the segment's gear
  double travel_yaw = 0.0;     ///< [rad] direction of travel
  double path_yaw = 0.0;       ///< [rad] the path's direction of travel at the rear axle
  TrackingErrors rear;         ///< the rear axle against the segment
  double length = 0.0;         ///< [m] of the segment
  double along = 0.0;          ///< [m] rear-axle progress along it
  double remaining = 0.0;      ///< [m] to its end
  bool standing = false;
  bool settle_worth = false;  ///< a settle hold would help (sigma within the settle bounds)
  bool last = false;          ///< the segment is the last one
};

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

bool PathFollower::arcFits(const Pose2& pose, double need, double along, double v_stop) const {
  constexpr double kCap = 10.0;
  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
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
    if (c < need) return false;
    proven = d + (c - need) / arc_lipschitz;
  }
  return true;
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
  if (k * sigma_fp > 0.01 && !arcFits(pose, need, along, v_stop)) return 0.0;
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

void PathFollower::applyUncertainty(Command& cmd, const Tick& in) {
  if (!site_ || !(config_.uncertainty_k > 0.0)) {
    wait_.reset();
    return;
  }
  // Standing for another reason (a hold, the final stop) neither ends a wait nor starts one:
  // a wait ends when the machine moves on, or with its bound.
  if (cmd.speed == 0.0) return;
  // Hysteresis: a machine that stopped for its uncertainty moves on only when one more sigma
  // fits (so it does not creep along the edge of the bound, stopping and going), unless waiting
  // has stopped helping; then the bound itself is enough.
  // In a mover's lane the rule keeps fewer sigma: standing there is the risk.
  const double k =
      must_leave_ ? 0.0
      : in_mover_lane_
          ? std::min(config_.uncertainty_k, std::max(0.0, config_.uncertainty_k_in_corridor))
          : config_.uncertainty_k + (wait_ && !wait_->stalled ? 1.0 : 0.0);
  const double cap = uncertaintySpeedCap(in.pose, in.sigma_fp, k, in.along, in.v_stop);
  // Below creep speed the machine follows the cap down only while it still rolls: a cap that
  // stays just above zero must not keep it inching for ever outside the (bounded) wait.
  const bool rolling = !in.standing && in.v_stop > 0.5 * config_.creep_speed;
  if (cap >= config_.creep_speed || (cap > 0.0 && rolling)) {
    // The wait is over once the machine has got somewhere: moving off and stopping again within
    // a metre is the same wait (its bound holds; no stop-and-go for ever at the edge).
    if (wait_ && (in.pose.position() - wait_->position).norm() >= 1.0) wait_.reset();
    if (std::abs(cmd.speed) > cap) cmd.speed = std::copysign(cap, cmd.speed);
    return;
  }
  applyUncertaintyWait(cmd, in.sigma_fp, in.standing, in.dt);
}

void PathFollower::applyUncertaintyWait(Command& cmd, double sigma_fp, bool standing, double dt) {
  // It does not fit (here or just ahead): brake, and wait standing for a better fix.
  cmd.speed = 0.0;
  status_ = FollowerStatus::WaitingForLocalization;
  progress_time_ = time_;  // waiting on purpose is not a lack of progress
  if (!standing) return;
  if (!wait_) wait_ = Wait{time_, time_, sigma_fp, last_pose_->position(), false};
  Wait& w = *wait_;
  wait_time_ += std::max(0.0, dt);
  bool hopeless = time_ - w.since >= config_.uncertainty_wait_max_s;
  if (time_ - w.check_time >= config_.settle_check_time) {
    // Waiting helps while the fixes still average the uncertainty down (white errors); a
    // correlated error or a localizer that reports its raw sensor noise stays: first drop the
    // hysteresis sigma, then stop waiting.
    // In an outage nothing shrinks sigma until the fix returns: that is no reason to give up
    // (the wait stays bounded by uncertainty_wait_max_s).
    if (sigma_fp >= 0.995 * w.check_sigma && !inOutage()) {
      if (w.stalled) hopeless = true;
      w.stalled = true;
    }
    w.check_time = time_;
    w.check_sigma = sigma_fp;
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
  if (!start_hold_) {
    start_hold_ = Wait{time_, time_, sigma_fp, Vec2::Zero(), false};
    segment_clearance_ = segmentClearance();
  }
  Wait& w = *start_hold_;
  if (requiredClearance(sigma_fp, k + 1.0) <= segment_clearance_ ||
      time_ - w.since >= config_.uncertainty_start_hold_s) {
    start_hold_done_ = true;
    return false;
  }
  if (time_ - w.check_time >= config_.settle_check_time) {
    // Standing no longer helps (a correlated error, a localizer without averaging): drive, and
    // let the rule stop the machine where it must.
    if (sigma_fp >= 0.995 * w.check_sigma && !inOutage()) {
      start_hold_done_ = true;
      return false;
    }
    w.check_time = time_;
    w.check_sigma = sigma_fp;
  }
  wait_time_ += std::max(0.0, dt);
  return true;
}

bool PathFollower::startCorrection(const Pose2& pose, double sigma_fp) {
  if (!site_ || corrections_ >= config_.max_corrections) return false;
  ReapproachRequest request;
  request.from = pose;
  request.target = target_;
  request.arrival = trajectory_.segments().back().direction;
  request.distance_m = config_.correction_distance > 0.0
                           ? config_.correction_distance
                           : 2.0 * vehicle_.wheelbase + config_.look_ahead_base;
  request.required_clearance_m = requiredClearance(sigma_fp);
  request.max_curvature = vehicle_.maxCurvature();
  std::optional<Reapproach> found = planReapproach(request, *site_);
  if (!found) return false;
  std::vector<TrajectorySegment> segs = trajectory_.segments();
  for (TrajectorySegment& s : *found) segs.push_back(std::move(s));
  trajectory_ = Trajectory(std::move(segs));
  profile_ =
      SpeedProfile(trajectory_, vehicle_, config_, site_.get());  // allocates: once per correction
  ++corrections_;
  startSegment(segment_ + 1, pose);
  return true;
}

void PathFollower::startSegment(int index, const Pose2& pose) {
  segment_ = index;
  segment_started_ = true;
  phase_ = Phase::GearChange;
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
  start_hold_.reset();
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

Command PathFollower::standInvalid(Command cmd) {
  if (!invalid_since_) invalid_since_ = time_;
  if (time_ - *invalid_since_ >= config_.localization_timeout) {
    status_ = FollowerStatus::Aborted;
    abort_ = AbortReason::LocalizationInvalid;
  }
  cmd = finalCommand(cmd);
  cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
  return cmd;
}

PathFollower::Tick PathFollower::observe(const Estimate& estimate, double measured_speed, double dt,
                                         Command& cmd) {
  Tick in;
  in.dt = dt;
  in.v = std::isfinite(measured_speed) ? measured_speed : 0.0;
  // Stop prediction and standstill read the averaged speed: one noisy odometry sample near zero
  // must not count as standing while the machine still rolls.
  in.v_avg = speed_filter_.push(in.v);
  // For the stop prediction the smaller of sample and average: the average lags a braking
  // machine (it would predict too long a stop and stop early), a single sample is noisy.
  in.v_stop = std::min(std::abs(in.v), std::abs(in.v_avg));
  in.pose = estimate.pose;
  const Pose2& pose = in.pose;
  fix_age_ = std::isfinite(estimate.fix_age_s) ? estimate.fix_age_s : 0.0;
  in.sigma = estimate.positionSigma();
  cmd.position_sigma = in.sigma;
  in.sigma_fp = estimate.footprintSigma(footprint_radius_);
  cmd.footprint_sigma = in.sigma_fp;
  if (!segment_started_) startSegment(0, pose);

  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  in.gear = seg.direction;
  in.travel_yaw = normalizeAngle(pose.yaw + (in.gear == Gear::Backward ? kPi : 0.0));
  // Progress is the projection of the REAR AXLE, not of the look-ahead point: the look-ahead
  // runs past the segment end long before the machine gets there.
  in.rear = trackingErrors(seg.curve, pose.position(), in.travel_yaw, u_rear_,
                           config_.closest_point_window);
  u_rear_ = in.rear.u;
  in.length = seg.curve.length();
  in.along = seg.curve.arcLengthAt(in.rear.u) + in.rear.beyond;
  in.remaining = in.length - in.along;
  cmd.rear_lateral_error = in.rear.lateral;
  // Off the plan: the uncertainty rule then also bounds the speed by the clearance at hand, until
  // the machine has been back on it for kOffPlanHold (the controller's transient: the heading
  // error of the way back swings the footprint for a while). An estimate that jumps (a fix
  // returning after an outage, a change of fix quality) starts that transient too.
  const bool jumped = last_pose_ && (pose.position() - last_pose_->position()).norm() >
                                        std::abs(in.v) * std::max(0.0, dt) + kOffPlanLateral;
  if (jumped || std::abs(in.rear.lateral) > kOffPlanLateral ||
      std::abs(in.rear.heading) > kOffPlanHeading)
    off_plan_until_ = time_ + kOffPlanHold;
  off_plan_ = off_plan_until_ && time_ < *off_plan_until_;
  last_pose_ = pose;
  cmd.remaining = in.remaining;
  cmd.gear = in.gear;
  cmd.segment = segment_;
  in.path_yaw = normalizeAngle(in.travel_yaw + in.rear.heading);
  in.standing = std::abs(in.v_avg) < config_.standstill_speed;
  in.settle_worth =
      waits_allowed_ && in.sigma > config_.settle_sigma && in.sigma <= config_.settle_max_sigma;
  // What counts for the hold is the uncertainty on ARRIVAL: a heading error carries the position
  // sideways over the distance still to drive, lateral' = lateral + D psi_err (D = remaining),
  // and standing does not shrink it, so a poorer heading needs a tighter position before the
  // machine moves on. Linear propagation with J = (n_x, n_y, D), n the path normal:
  // sigma_lat'^2 = J P J^T, which keeps the correlation of lateral and heading error.
  in.arrival_sigma =
      std::max(in.sigma, arrivalLateralSigma(estimate, in.path_yaw, std::max(0.0, in.remaining)));
  // The abort limit widens with the estimate's uncertainty across the path: 4 sigma of a 5 m fix
  // is no evidence that the machine left the path.
  cmd.lateral_limit = std::max(config_.max_lateral_error,
                               config_.lateral_abort_sigmas * lateralSigma(estimate, in.path_yaw));
  return in;
}

bool PathFollower::checkAborts(const Tick& in, Command& cmd) {
  if (std::abs(in.rear.lateral) > cmd.lateral_limit) {
    // A machine that stands does not leave its path: an estimate that walks off it then is the
    // localization failing (a correlated error wandering during a wait), not the drive.
    // So is one that inches in and out of an uncertainty wait.
    const bool still = (std::abs(in.v_avg) < config_.standstill_speed || wait_) && site_ &&
                       config_.uncertainty_k > 0.0;
    status_ = still ? FollowerStatus::StoppedUncertain : FollowerStatus::Aborted;
    abort_ = still ? AbortReason::Localization : AbortReason::LateralErrorLimit;
    return true;
  }
  if (in.along > best_progress_ + 0.1) {
    best_progress_ = in.along;
    progress_time_ = time_;
  } else if (settle_ == Settle::Holding || time_ < hold_until_) {
    progress_time_ = time_;  // standing on purpose is not a lack of progress
  } else if (time_ - progress_time_ > config_.no_progress_time && phase_ != Phase::SegmentStop) {
    status_ = FollowerStatus::Aborted;
    abort_ = AbortReason::NoProgress;
    return true;
  }
  return false;
}

void PathFollower::steer(const Tick& in, Command& cmd) {
  // Steering: look-ahead point (equation 10), errors at its closest point, equation 11.
  const auto& seg = trajectory_.segments()[static_cast<std::size_t>(segment_)];
  const double window = config_.closest_point_window;
  const Vec2 la = lookAheadPoint(in.pose, in.v, in.gear, config_);
  TrackingErrors e = trackingErrors(seg.curve, la, in.travel_yaw, u_look_, window);
  u_look_ = e.u;
  if (config_.curvature_compensation) {
    // The errors of a perfectly placed machine: rear axle at its projection, heading along the
    // path there. Subtracting them leaves only the real deviation (see ControllerConfig).
    const double ref_yaw = in.path_yaw;
    const Vec2 ref_la = in.rear.point + (la - in.pose.position()).norm() *
                                            Vec2(std::cos(ref_yaw), std::sin(ref_yaw));
    const TrackingErrors ref = trackingErrors(seg.curve, ref_la, ref_yaw, u_look_, window);
    e.lateral -= ref.lateral;
    e.heading = normalizeAngle(e.heading - ref.heading);
  }
  if (config_.curvature_feedforward != 0.0) {
    // Feed-forward curvature a little ahead of the rear axle: the steering needs that long.
    const double s_ff = in.along + std::abs(in.v) * config_.feedforward_preview_time;
    e.curvature = s_ff >= in.length ? 0.0 : seg.curve.curvature(seg.curve.paramAtArcLength(s_ff));
  }
  cmd.look_ahead = la;
  cmd.lateral_error = e.lateral;
  cmd.heading_error = e.heading;
  cmd.steering = controller_.update(e, in.v, in.gear, in.dt);
  last_steering_ = cmd.steering;
}

void PathFollower::updateSettlePlan(const Tick& in) {
  if (settle_ == Settle::Pending && in.along >= settle_s_ - 1e-9 && time_ >= hold_until_) {
    // At the settle point (a short last segment: its start) or past it: hold if it helps.
    if (in.settle_worth && in.standing)
      beginHold(in.sigma);
    else if (!in.settle_worth || in.along > settle_s_ + 0.5)
      settle_ = Settle::Done;
  }
  if (settle_ == Settle::Pending && in.along < settle_s_ && in.settle_worth)
    settle_ = Settle::Approaching;
  // Where waits are not allowed (allowWaits), an approach to the settle stop is given up for now:
  // the drive goes on, and the approach may start again where waits are allowed.
  if (!waits_allowed_ && settle_ == Settle::Approaching) {
    settle_ = Settle::Pending;
    if (phase_ == Phase::SettleApproach) phase_ = Phase::Drive;
  }
}

// --- the phases --------------------------------------------------------------------------

PathFollower::Next PathFollower::gearChange(Command& cmd) {
  if (time_ >= hold_until_) {
    phase_ = Phase::StartHold;
    return Next::Continue;
  }
  // Standing at the segment start: braking, the gear change, pre-steering.
  status_ = FollowerStatus::ChangingDirection;
  cmd.speed = 0.0;
  return Next::Done;
}

PathFollower::Next PathFollower::startHold(const Tick& in, Command& cmd) {
  if (!holdForSegment(in.sigma_fp, in.dt)) {
    phase_ = Phase::Drive;
    return Next::Continue;
  }
  status_ = FollowerStatus::WaitingForLocalization;
  cmd.speed = 0.0;
  progress_time_ = time_;
  return Next::Done;
}

PathFollower::Next PathFollower::drive(const Tick& in, Command& cmd) {
  if (settle_ == Settle::Holding || settle_ == Settle::Approaching) {
    phase_ = settle_ == Settle::Holding ? Phase::SettleHold : Phase::SettleApproach;
    return Next::Continue;
  }
  if (profile_.shouldStop(in.remaining, in.v_stop, in.dt)) {
    phase_ = Phase::SegmentStop;
    return Next::Continue;
  }
  status_ = FollowerStatus::Driving;
  double speed = profile_.speedAt(segment_, in.along);
  if (settle_ == Settle::DoneAfterHold) speed = std::min(speed, config_.settle_approach_speed);
  cmd.speed = sign(in.gear) * speed;
  return Next::Done;
}

PathFollower::Next PathFollower::settleApproach(const Tick& in, Command& cmd) {
  // Brake toward the settle stop like toward a segment end; hold once standing there.
  const double to_stop = settle_s_ - in.along;
  status_ = FollowerStatus::Driving;
  if (profile_.shouldStop(to_stop, in.v_stop, in.dt) || to_stop <= 0.0) {
    cmd.speed = 0.0;
    if (in.standing) {
      beginHold(in.sigma);
      if (phase_ != Phase::SegmentStop) phase_ = Phase::SettleHold;
    }
  } else {
    const double creep = config_.creep_speed;
    const double cap = std::sqrt(creep * creep + 2.0 * config_.deceleration * to_stop);
    cmd.speed = sign(in.gear) * std::min(profile_.speedAt(segment_, in.along), cap);
  }
  return Next::Done;
}

PathFollower::Next PathFollower::settleHold(const Tick& in, Command& cmd) {
  cmd.speed = 0.0;
  status_ = FollowerStatus::Settling;
  settle_time_ += std::max(0.0, in.dt);
  if (!waits_allowed_ || holdFinished(in.arrival_sigma, in.sigma)) {
    settle_ = Settle::DoneAfterHold;
    // Restart: the drive accelerates from rest and the profile resumes.
    progress_time_ = time_;
    if (phase_ != Phase::SegmentStop) phase_ = Phase::Drive;
  }
  return Next::Done;
}

PathFollower::Next PathFollower::segmentStop(const Tick& in, Command& cmd) {
  // A settle stop decided while braking for the end (a short last segment) comes first; the
  // stop at the end stays committed.
  if (settle_ == Settle::Holding) return settleHold(in, cmd);
  if (settle_ == Settle::Approaching) return settleApproach(in, cmd);
  cmd.speed = 0.0;
  status_ = in.last ? FollowerStatus::Driving : FollowerStatus::ChangingDirection;
  if (!in.standing) return Next::Done;
  if (in.last) return arrive(in, cmd);
  startSegment(segment_ + 1, in.pose);
  cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
  cmd.segment = segment_;
  return Next::Done;
}

PathFollower::Next PathFollower::arrive(const Tick& in, Command& cmd) {
  const double pos_err = (in.pose.position() - target_.position()).norm();
  const double yaw_err = std::abs(normalizeAngle(in.pose.yaw - target_.yaw));
  const bool on_mark =
      pos_err <= vehicle_.arrival_tolerance_m && yaw_err <= deg2rad(vehicle_.arrival_tolerance_deg);
  const bool knows = in.sigma <= config_.correction_max_sigma_share * vehicle_.arrival_tolerance_m;
  const bool accepted = pos_err <= config_.goal_position_tolerance &&
                        yaw_err <= deg2rad(config_.goal_heading_tolerance_deg);
  // Correct towards the arrival tolerance while the estimate knows enough to, and in any case
  // when the stop is outside the acceptance bound.
  const bool correct = !on_mark && (knows || !accepted);
  // While waiting for a re-approach to fit, it is tried again once per settle check.
  if (correct && (!correction_try_ || time_ - *correction_try_ >= config_.settle_check_time)) {
    correction_try_ = time_;
    if (startCorrection(in.pose, in.sigma_fp)) {
      correction_try_.reset();
      cmd.gear = trajectory_.segments()[static_cast<std::size_t>(segment_)].direction;
      cmd.segment = segment_;
      cmd.status = status_;
      return Next::Return;
    }
  }
  const bool uncertain_rule = site_ && config_.uncertainty_k > 0.0;
  if (accepted) {
    status_ = FollowerStatus::Reached;
  } else if (correct && corrections_ < config_.max_corrections && uncertain_rule &&
             config_.uncertainty_k * in.sigma_fp > 0.01) {
    // A re-approach would be needed but does not fit with this uncertainty: wait for a better
    // fix like anywhere else, then stop uncertain.
    applyUncertaintyWait(cmd, in.sigma_fp, in.standing, in.dt);
    if (!isFinal(status_)) {
      cmd = finalCommandKeep(cmd);
      return Next::Return;
    }
  } else if (uncertain_rule && 2.0 * in.sigma > config_.goal_position_tolerance) {
    // Off the mark by an estimate that cannot resolve the acceptance bound: the localization,
    // not the drive, is what failed.
    status_ = FollowerStatus::StoppedUncertain;
    abort_ = AbortReason::Localization;
  } else {
    status_ = FollowerStatus::StoppedShort;
  }
  cmd = finalCommand(cmd);
  return Next::Return;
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
  if (!estimate.valid || !finite) return standInvalid(cmd);
  invalid_since_.reset();
  Tick in = observe(estimate, measured_speed, dt, cmd);
  if (checkAborts(in, cmd)) return finalCommand(cmd);
  steer(in, cmd);
  updateSettlePlan(in);
  in.last = segment_ + 1 >= static_cast<int>(trajectory_.segments().size());
  Next next = Next::Continue;
  while (next == Next::Continue) {
    switch (phase_) {
      case Phase::GearChange:
        next = gearChange(cmd);
        break;
      case Phase::StartHold:
        next = startHold(in, cmd);
        break;
      case Phase::Drive:
        next = drive(in, cmd);
        break;
      case Phase::SettleApproach:
        next = settleApproach(in, cmd);
        break;
      case Phase::SettleHold:
        next = settleHold(in, cmd);
        break;
      case Phase::SegmentStop:
        next = segmentStop(in, cmd);
        break;
    }
  }
  if (next == Next::Return) return cmd;
  applyUncertainty(cmd, in);
  if (isFinal(status_)) return finalCommand(cmd);
  cmd.status = status_;
  cmd.abort_reason = abort_;
  return cmd;
}

}  // namespace sitenav
