#pragma once
/// \file The path follower: drives a Trajectory segment by segment with the lateral controller
/// (paper section III) and the speed profile; stops at every direction change, changes gear at
/// standstill and arrives on the target. Call shape after ruckig: construct once, then
/// `step(estimate, measured_speed, dt)` in the control loop; nothing allocates in step().
#include <memory>
#include <optional>
#include <string>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/localization/estimate.hpp"
#include "sitenav/tracking/controller_config.hpp"
#include "sitenav/tracking/lateral_controller.hpp"
#include "sitenav/tracking/speed_profile.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

enum class FollowerStatus {
  Driving,            ///< following a segment
  ChangingDirection,  ///< standing at a segment end / start: braking, gear change, pre-steering
  Settling,           ///< standing before the target until the estimate has settled
  WaitingForLocalization,  ///< standing: the uncertainty-grown footprint does not fit here or ahead
  Reached,                 ///< standing at the target within the goal tolerances (by the estimate)
  StoppedShort,            ///< standing at the end of the last segment but outside the tolerances
  Aborted,                 ///< gave up, see AbortReason
  StoppedUncertain,        ///< stopped for good: the uncertainty did not fit in time
                           ///< (AbortReason::Localization)
};
enum class AbortReason {
  None,
  LateralErrorLimit,    ///< the rear axle left the path by more than max_lateral_error
  NoProgress,           ///< no progress along the segment for no_progress_time
  LocalizationInvalid,  ///< invalid estimates for longer than localization_timeout
  EmptyTrajectory,      ///< nothing to follow
  Localization,         ///< the estimate was too uncertain for the clearance (stopped_uncertain)
};
/// "driving" | "changing_direction" | "settling" | "waiting_for_localization" | "reached" |
/// "stopped_short" | "aborted" | "stopped_uncertain".
const char* toString(FollowerStatus s);
/// "none" | "lateral_error_limit" | "no_progress" | "localization_invalid" | "empty_trajectory" |
/// "localization".
const char* toString(AbortReason r);
/// True for the final states (Reached, StoppedShort, Aborted, StoppedUncertain).
inline bool isFinal(FollowerStatus s) {
  return s == FollowerStatus::Reached || s == FollowerStatus::StoppedShort ||
         s == FollowerStatus::Aborted || s == FollowerStatus::StoppedUncertain;
}

/// The follower's output for one control period.
struct Command {
  double speed = 0.0;         ///< [m/s] signed speed set-point (sign = gear; 0 = stop)
  double steering = 0.0;      ///< [rad] steering set-point, left positive
  Gear gear = Gear::Forward;  ///< the segment's driving direction
  FollowerStatus status = FollowerStatus::ChangingDirection;
  AbortReason abort_reason = AbortReason::None;
  int segment = 0;  ///< index of the segment being driven
  // Diagnostics of this step
  double lateral_error = 0.0;       ///< [m] d_e at the look-ahead point (left positive)
  double heading_error = 0.0;       ///< [rad] theta_e at the look-ahead point
  double rear_lateral_error = 0.0;  ///< [m] signed distance of the rear axle from the segment
  double remaining = 0.0;           ///< [m] rear-axle distance to the segment end along the path
  double position_sigma = 0.0;      ///< [m] the estimate's position std. dev. (largest axis)
  double footprint_sigma = 0.0;     ///< [m] sigma_fp of the uncertainty rule (ControllerConfig)
  double lateral_limit = 0.0;       ///< [m] the lateral-error abort limit used this step
  Vec2 look_ahead = Vec2::Zero();   ///< [m] world position of the look-ahead point
};

class PathFollower {
 public:
  /// Keeps a copy of the trajectory. An empty trajectory makes every step() abort.
  /// \param site clearance of the footprint against the site map (original obstacles): with it
  /// the follower keeps the uncertainty rule and can correct its arrival; without it, neither.
  PathFollower(Trajectory trajectory, const VehicleParams& vehicle = {},
               const ControllerConfig& config = {},
               std::shared_ptr<const FootprintChecker> site = nullptr);

  /// Back to the first segment, all memory cleared (the machine stands at the start).
  void reset();
  /// One control period: \param estimate localization's pose (and validity);
  /// \param measured_speed signed wheel speed [m/s] as the odometry measures it (noisy);
  /// \param dt time since the last call [s].
  Command step(const Estimate& estimate, double measured_speed, double dt);

  FollowerStatus status() const { return status_; }
  AbortReason abortReason() const { return abort_; }
  int segment() const { return segment_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const ControllerConfig& config() const { return config_; }
  const SpeedProfile& speedProfile() const { return profile_; }
  /// The target pose (the last segment's last waypoint).
  const Pose2& target() const { return target_; }
  /// [s] time spent in settle holds so far.
  double settleTime() const { return settle_time_; }
  /// Re-approaches driven so far (their segments are appended to trajectory()).
  int corrections() const { return corrections_; }
  /// Whether the follower may stand for its own reasons where it is now: its settle hold and the
  /// hold at a segment's start for the uncertainty to fit (the navigator forbids them where the
  /// machine must not stand, in a mover's lane). The uncertainty rule itself (never drive where the
  /// uncertainty-grown footprint does not fit the site) stays.
  void allowWaits(bool allowed) { waits_allowed_ = allowed; }
  /// The machine's footprint (by the estimate) lies in a mover's lane proper (the navigator
  /// tells): standing there is the larger risk, so the uncertainty rule keeps
  /// ControllerConfig::uncertainty_k_in_corridor sigma there instead of uncertainty_k.
  /// `must_leave`: a mover is coming and standing is the certain contact (the navigator's guard
  /// says drive on): the rule keeps no sigma there, only that the estimate's footprint fits.
  void setInMoverLane(bool in_lane, bool must_leave = false) {
    in_mover_lane_ = in_lane;
    must_leave_ = in_lane && must_leave;
  }
  /// [s] time stood waiting for the uncertainty to fit.
  double uncertainWaitTime() const { return wait_time_; }

 private:
  /// What the follower does this control period; each phase is one function from the tick's
  /// input to the command and the next phase (docs/TRACKING.md, "Phases"):
  /// GearChange -> StartHold -> Drive, which turns into SettleApproach -> SettleHold -> Drive on
  /// the last segment when the estimate should settle, and into SegmentStop near a segment's end,
  /// which starts the next segment (GearChange) or decides the arrival: Final, or a re-approach
  /// (its two segments, GearChange again), or a wait for the uncertainty to allow one.
  enum class Phase { GearChange, StartHold, Drive, SettleApproach, SettleHold, SegmentStop };
  /// The input of one control period, read off the estimate and the current segment.
  struct Tick;
  /// The phase's verdict on a tick: continue with another phase in the same tick, end the tick
  /// with the command built so far (the uncertainty rule still applies), or return a command
  /// as it is.
  enum class Next { Continue, Done, Return };

  void startSegment(int index, const Pose2& pose);
  /// The tick's input (progress, errors, sigmas), with the off-plan and standstill state.
  Tick observe(const Estimate& estimate, double measured_speed, double dt, Command& cmd);
  /// The aborts that end a run wherever it is (lateral error, no progress); true when one did.
  bool checkAborts(const Tick& in, Command& cmd);
  /// Equations 10-11 at the look-ahead point (with the compensation and feed-forward).
  void steer(const Tick& in, Command& cmd);
  /// The settle stop of the last segment: whether it is ahead, reached or not worth it.
  void updateSettlePlan(const Tick& in);
  Next gearChange(Command& cmd);
  Next startHold(const Tick& in, Command& cmd);
  Next drive(const Tick& in, Command& cmd);
  Next settleApproach(const Tick& in, Command& cmd);
  Next settleHold(const Tick& in, Command& cmd);
  Next segmentStop(const Tick& in, Command& cmd);
  /// Standing at the end of the last segment: reached, a re-approach, a wait, or a final stop.
  Next arrive(const Tick& in, Command& cmd);
  /// Standing without a usable estimate; aborts after localization_timeout.
  Command standInvalid(Command cmd);
  /// True while the machine should stand at the segment start for its uncertainty to fit the
  /// segment's narrowest place (ControllerConfig::uncertainty_start_hold_s).
  bool holdForSegment(double sigma_fp, double dt);
  /// [m] the planned footprint clearance of the current segment's narrowest pose (exact up to 4 m).
  double segmentClearance() const;
  Command finalCommand(Command c) const;
  /// Settle stop of the last segment: none, not yet decided, braking toward it, standing in it,
  /// passed without a hold, passed after a hold (speed capped to the target).
  enum class Settle { None, Pending, Approaching, Holding, Done, DoneAfterHold };
  void beginHold(double sigma);
  /// True when the hold may end: the predicted sigma on arrival is small enough, the time is
  /// up, or the position sigma has stopped shrinking.
  bool holdFinished(double arrival_sigma, double sigma);
  /// No absolute fix for over a second: the receiver is out (not a localizer that averages).
  bool inOutage() const { return fix_age_ > 1.0; }
  /// Largest speed magnitude that lets the machine stop before the first pose (where it stands,
  /// then the segment ahead) whose footprint grown by k sigma_fp does not fit; 0 = stand.
  double uncertaintySpeedCap(const Pose2& pose, double sigma_fp, double k, double along,
                             double v_stop) const;
  /// Whether the arc of the present steering over the stopping distance keeps `need` [m].
  bool arcFits(const Pose2& pose, double need, double along, double v_stop) const;
  /// The uncertainty rule on a commanded speed; waits, or ends the run when waiting is over.
  void applyUncertainty(Command& cmd, const Tick& in);
  /// Stands and counts the wait; the run ends stopped_uncertain after uncertainty_wait_max_s,
  /// or as soon as sigma_fp stops shrinking (by 0.5 % per settle_check_time).
  void applyUncertaintyWait(Command& cmd, double sigma_fp, bool standing, double dt);
  /// A standing command that keeps the current (non-final) status.
  Command finalCommandKeep(Command c) const;
  /// Asks the planning stage for a re-approach to the target from `pose` (planReapproach) and
  /// starts it; false when none fits.
  bool startCorrection(const Pose2& pose, double sigma_fp);
  /// [m] what the footprint must keep with footprint sigma `sigma_fp` and `k` sigmas (default:
  /// uncertainty_k): k sigma_fp + uncertainty_clearance_m.
  double requiredClearance(double sigma_fp, double k) const {
    return k * sigma_fp + config_.uncertainty_clearance_m;
  }
  double requiredClearance(double sigma_fp) const {
    return requiredClearance(sigma_fp, config_.uncertainty_k);
  }

  /// A standing wait for the uncertainty to fit (the rule's wait, or at the segment start).
  struct Wait {
    double since = 0.0;            ///< [s] start
    double check_time = 0.0;       ///< [s] last "does waiting still help" check
    double check_sigma = 0.0;      ///< [m] sigma_fp at that check
    Vec2 position = Vec2::Zero();  ///< [m] the estimate where it began
    bool stalled = false;          ///< waiting stopped shrinking sigma_fp once (no hysteresis then)
  };

  bool waits_allowed_ = true;   ///< allowWaits()
  bool in_mover_lane_ = false;  ///< setInMoverLane()
  bool must_leave_ = false;     ///< setInMoverLane()
  Trajectory trajectory_;
  VehicleParams vehicle_;
  ControllerConfig config_;
  SpeedProfile profile_;
  LateralController controller_;
  Pose2 target_;
  Phase phase_ = Phase::GearChange;
  FollowerStatus status_ = FollowerStatus::ChangingDirection;
  AbortReason abort_ = AbortReason::None;
  int segment_ = 0;
  bool segment_started_ = false;
  double time_ = 0.0;        ///< [s] follower clock
  double hold_until_ = 0.0;  ///< [s] standstill hold (gear change, pre-steering) ends
  double u_rear_ = 0.0;
  double u_look_ = 0.0;
  double best_progress_ = 0.0;           ///< [m] along the current segment
  double progress_time_ = 0.0;           ///< [s] when best_progress_ last grew by 0.1 m
  std::optional<double> invalid_since_;  ///< [s] start of the current run of invalid estimates
  double last_steering_ = 0.0;
  MovingAverage speed_filter_;  ///< measured speed
  Settle settle_ = Settle::None;
  double settle_s_ = 0.0;     ///< [m] arc length of the settle stop on the last segment
  double hold_start_ = 0.0;   ///< [s] start of the current settle hold
  double check_time_ = 0.0;   ///< [s] last "is it still improving" check
  double check_sigma_ = 0.0;  ///< [m] sigma at that check
  double settle_time_ = 0.0;  ///< [s] accumulated settle hold
  std::shared_ptr<const FootprintChecker> site_;
  double footprint_radius_ = 0.0;      ///< [m] farthest footprint corner from the rear axle
  std::size_t original_segments_ = 0;  ///< the planned segments (corrections come after them)
  int corrections_ = 0;
  std::optional<Wait> wait_;  ///< the uncertainty rule's current wait
  double wait_time_ = 0.0;    ///< [s] accumulated uncertainty waits
  double fix_age_ = 0.0;      ///< [s] the estimate's fix age (an outage: waiting for the fix helps)
  std::optional<double>
      correction_try_;  ///< [s] last re-approach attempt while standing off the mark
  /// Off its segment (kOffPlanLateral / kOffPlanHeading), or was within kOffPlanHold.
  bool off_plan_ = false;
  std::optional<double> off_plan_until_;          ///< [s]
  std::optional<Pose2> last_pose_;                ///< the previous tick's estimate (jump detection)
  static constexpr double kOffPlanHold = 3.0;     ///< [s]
  static constexpr double kOffPlanLateral = 0.3;  ///< [m] (exact runs stay within ~0.15 m RMS)
  static constexpr double kOffPlanHeading = 0.1745;  ///< [rad] 10 deg
  double segment_clearance_ = 0.0;  ///< [m] segmentClearance() of the current segment
  bool start_hold_done_ = false;    ///< the segment-start hold of this segment is over
  std::optional<Wait> start_hold_;  ///< the segment-start hold (its clock and sigma check)
};

}  // namespace sitenav
