#pragma once
/// \file Safe crossing among moving machines (issue 24, docs/NAVIGATION.md "Moving machines").
/// The MoverGuard decides, at every look, whether the machine may drive on along its plan or must
/// hold: it predicts what each perceived mover CAN do, not only what it does now, and keeps the
/// machine out of every region a mover may reach unless it can leave it before the mover gets
/// there. Geometry and timing only, no I/O; the Navigator owns one.
///
/// Two models of a mover:
/// - **unknown plan** (the default): over the horizon it may stop, turn or reverse at any moment.
///   At tau seconds after it was seen it may be anywhere its footprint reaches grown by
///   max_speed * tau, plus a turning allowance (half its diagonal less half its width: a
///   rectangle turning about any point it drives to stays inside). Where it may WAIT, the
///   machine keeps out of its corridor: its footprint swept along its heading line both ways
///   (it may stop and reverse) max_speed * horizon far, turning on the spot, and the track it was
///   seen to drive; seen on more than two lines (it roams: a circuit, a loader working an area),
///   also the bounding box of that track.
/// - **known plan** (the site publishes it, MoverState::plan): it is predicted exactly, its
///   predicted footprint grown by plan_tolerance_m; its corridor is its path swept by its
///   footprint. A perceived position or heading off the plan by more than the tolerance sends the
///   mover to the unknown model for good.
///
/// The decision (MoverGuard::decide): the machine drives on when, along its plan at the planned
/// speeds (stops and gear changes included), its footprint grown by the margin stays out of every
/// mover's reach until a point from which braking (reaction, lag, deceleration) ends at a pose
/// outside every corridor and apart from where each mover of unknown plan can be near_time_s
/// after the machine stands there, at least one look and the reaction time ahead. Otherwise it
/// holds: it brakes now when that stop lies outside every corridor (a hold pose before the region,
/// its stopping distance included) or stays where it stands. Committed to a crossing (no stop
/// outside a corridor is left before it), it completes it; when even that is no longer safe (the
/// machine slower than planned), it drives on unless driving on meets a mover at its present
/// velocity while stopping does not: an emergency stop only where contact is otherwise certain.
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/tracking/controller_config.hpp"
#include "sitenav/tracking/speed_profile.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// Defaults in this one place; the Navigator fills them from NavigatorConfig.
struct MoverGuardConfig {
  double horizon_s = 20.0;  ///< [s] how far an unknown mover's corridor reaches (max_speed x it)
  double margin_m = 1.0;    ///< [m] the machine's footprint and a mover's keep this apart
  double plan_tolerance_m = 1.0;           ///< [m] a known plan's allowed position deviation
  double plan_heading_tolerance_deg = 20;  ///< [deg] and heading deviation (mod 180 deg)
  /// [m/s] the speed limit of a mover that reports none (MoverState::max_speed <= 0): the larger
  /// of it and the mover's perceived speed.
  double default_max_speed = 5.0;
  double reaction_s = 0.25;     ///< [s] from a look to the brake taking effect (beyond the lag)
  double look_period_s = 0.1;   ///< [s] the guard looks again this often
  double time_step_s = 0.25;    ///< [s] of the predictions
  double max_commit_s = 180.0;  ///< [s] the drive on along the plan is examined this far at most
  /// [s] standing at the target after arrival is examined this long (the target itself may lie
  /// within a mover's corridor; the run or the job ends there).
  double arrival_hold_s = 10.0;
  /// [s] an unknown mover's reach is taken this much later than the machine's predicted time:
  /// what the machine may lose against its planned speeds (lag, steering, the uncertainty rule).
  double time_margin_s = 1.0;
  /// [s] the same for a mover predicted by its published plan
  double known_time_margin_s = 0.5;
  /// [m] holding, the machine drives off only when it may stop again at least this far on.
  double resume_advance_m = 2.0;
  /// [m] holding, the machine drives off only when the drive on is safe with this much more
  /// margin: the estimate's noise must not turn the decision back a moment later, once the machine
  /// has left its hold pose.
  double resume_margin_m = 0.5;
  /// [m] above this k sigma_fp the follower may stand long at a gear change or its settle stop
  /// (it waits for the uncertainty to fit): those stops must lie outside every corridor.
  double long_wait_sigma_m = 0.15;
  /// [s] a mover whose plan is unknown may turn off its line anywhere: where it can be within this
  /// time (beyond the prediction's own), the machine keeps out of its reach, corridor or not.
  double near_time_s = 5.0;
};

/// What the guard asks of the machine.
enum class GuardAction {
  Go,             ///< drive on along the plan
  Hold,           ///< brake (or keep standing): a stop outside every corridor
  EmergencyGo,    ///< no safe choice left: driving on stays safe longer than stopping
  EmergencyStop,  ///< no safe choice left: stopping stays safe clearly longer than driving on
};
const char* toString(GuardAction a);  ///< "go" | "hold" | "emergency_go" | "emergency_stop"

/// Why the machine holds (result.json yield_records[].reason).
enum class YieldReason {
  Gap,        ///< waiting for a gap: a mover may reach the way ahead before the machine leaves it
  InWay,      ///< a mover stands or drives on the plan ahead now
  Clearance,  ///< the gap would do with an exact estimate: the estimate's uncertainty is too wide
};
const char* toString(YieldReason r);  ///< "gap" | "in_way" | "clearance"

struct GuardDecision {
  GuardAction action = GuardAction::Go;
  int mover = -1;  ///< the mover (MoverState::id) that denies driving on (-1: none)
  YieldReason reason = YieldReason::Gap;
  /// A stop on the plan outside every corridor is still possible (false: committed).
  bool can_hold = true;
  bool drives() const { return action == GuardAction::Go || action == GuardAction::EmergencyGo; }
};

/// Where the machine is on its plan when the guard looks.
struct MachineOnPlan {
  int segment = 0;       ///< the segment it drives (or stands at the end of)
  double s = 0.0;        ///< [m] its arc length along that segment
  double speed = 0.0;    ///< [m/s] measured, signed
  double sigma_m = 0.0;  ///< [m] k sigma_fp: the estimate's footprint uncertainty, k included
  Vec2 position = Vec2::Zero();  ///< [m] the estimated rear axle
  double yaw = 0.0;              ///< [rad] the estimated heading
  /// The plan is the way back out of a corridor that came to reach the machine (the Navigator's
  /// "Backing off").
  bool backing_off = false;
};

class MoverGuard {
 public:
  MoverGuard(const VehicleParams& vehicle, const ControllerConfig& controller,
             const MoverGuardConfig& config = {});

  /// The plan the machine follows, with its speed profile; the guard samples it once (again when
  /// the trajectory grows, e.g. by an arrival correction). Both must outlive the next decide().
  /// `site`: the clearance of the site (the follower's), to tell where the follower will wait for
  /// its uncertainty to fit (null: nowhere).
  void setPlan(const Trajectory& trajectory, const SpeedProfile& profile,
               const FootprintChecker* site = nullptr);
  /// Takes the movers perceived at time t (tracks by MoverState::id; a mover not perceived
  /// now is still predicted from where it was last seen, for the horizon).
  void observe(double t, const std::vector<MoverState>& movers);
  /// The decision at time t (after observe()). Its `reason` is left at Gap: classify() tells.
  /// `holding`: the machine holds now; it drives off again only for a stop at least
  /// resume_advance_m further on (or the target), not to creep.
  GuardDecision decide(double t, const MachineOnPlan& machine, bool holding = false) const;
  /// When every mover is predicted by its published plan: the first time in [t, until] at which
  /// the machine, standing where it is now, may drive off (steps of look_period x 5); none when
  /// no gap comes by then or a mover's plan is unknown (its future is not predicted).
  std::optional<double> firstGo(double t, const MachineOnPlan& machine, double until) const;
  /// Where the machine's plan, from where it is on, first comes within `margin` of the mover's
  /// corridor: the arc length along the mover's published polyline (none: it does not, or the
  /// plan is not known).
  std::optional<double> crossingOnLane(const MachineOnPlan& machine, int mover_id,
                                       double margin) const;
  /// [s] how long the machine, from `machine` along its plan at the planned speeds, is within
  /// `margin` of the mover's corridor the first time it enters it (entry to leaving, a start
  /// from standing at the entry included); 0 when it does not enter it, nullopt for a mover
  /// without a track.
  std::optional<double> exposure(const MachineOnPlan& machine, int mover_id, double margin) const;
  /// Why driving on is denied by `d` (a decision of decide() that does not drive).
  YieldReason classify(double t, const MachineOnPlan& machine, const GuardDecision& d) const;
  /// True when the guard samples this trajectory (as it is now: corrections append segments).
  bool samples(const Trajectory& trajectory) const {
    return trajectory_ == &trajectory && fp_.size() == trajectory.segments().size();
  }

  /// [m] the smallest distance from the machine's footprint at `pose` to the mover's corridor
  /// (where it may wait), less nothing: > margin means the machine may stand there.
  double corridorDistance(const Pose2& pose, int mover_id, double t) const;
  /// True when the machine may stand at `pose` now (outside every mover's corridor, `margin` on
  /// top of the guard's own).
  bool mayStandAt(const Pose2& pose, double t, double margin) const {
    return standable(BoxAxes(footprintBox(pose, vehicle_)), t, config_.margin_m + margin, nullptr);
  }
  /// [m] how much more than nothing the machine at `pose` keeps from every mover's corridor (a
  /// published plan's less its tolerance): mayStandAt(pose, t, m) is room > margin_m + m.
  double standingRoom(const Pose2& pose, double t) const;
  /// True when the mover of this id is predicted by its published plan (not deviated).
  bool planFollowed(int mover_id) const;
  int tracks() const { return static_cast<int>(tracks_.size()); }
  const MoverGuardConfig& config() const { return config_; }

  /// One predicted pose of the machine: time after the look, where on the plan, speed.
  struct Sample {
    double tau = 0.0;
    int segment = 0;
    double s = 0.0;
    double v = 0.0;  ///< [m/s] magnitude
    BoxAxes box;
    bool end = false;  ///< standing at a segment's end (a stop the plan makes anyway)
  };

 private:
  /// A known plan's corridor: its pieces swept by its footprint, and discs where it turns.
  struct PlanCorridor {
    std::vector<BoxAxes> pieces;
    std::vector<Vec2> turns;
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  ///< [m] its bounding box (the mover turning in it)
  };
  struct Track {
    MoverState last;
    BoxAxes box;   ///< of last
    BoxAxes line;  ///< unknown plan: its heading line, as wide as it is long (the corridor)
    BoxAxes
        lane;  ///< unknown plan: its line as far as it gets within near_time_s, as wide as it is
    std::vector<BoxAxes> lane_runs;  ///< unknown plan: the track seen, as wide as it is
    std::vector<BoxAxes> run_boxes;  ///< unknown plan: the track seen, swept as wide
    double t_seen = 0.0;
    double v_max = 0.0;
    double rot = 0.0;  ///< [m] turning allowance
    std::optional<MoverPath> plan;
    PlanCorridor corridor;
    /// The plan's rectangle at the times one decide() asks for (steps of kPlanStep from cache_t).
    mutable double cache_t = -1e300;
    mutable std::vector<BoxAxes> cache;
    mutable std::vector<char> cached;
    mutable BoxAxes off_grid;
    bool deviated = false;
    /// The track seen (history): straight runs, each an origin, a direction and an interval along
    /// it, swept by the footprint; discs where it turned.
    struct Run {
      Vec2 origin = Vec2::Zero(), dir = Vec2::UnitX();
      double lo = 0.0, hi = 0.0;
    };
    std::vector<Run> runs;
    Vec2 anchor = Vec2::Zero();  ///< the history's last recorded centre
    bool anchored = false;
    /// Unknown plan, seen on more than two lines (a circuit, a loader working an area): it may
    /// turn anywhere in the area it was seen to drive. Its corridor then also holds that area's
    /// bounding box [area_lo, area_hi], grown by its half diagonal.
    bool roams = false;
    Vec2 runs_lo = Vec2::Zero(), runs_hi = Vec2::Zero();  ///< roams: the runs' bounding box
    Vec2 area_lo = Vec2::Zero(), area_hi = Vec2::Zero();
  };
  /// Records the centre of `m` in the track's history; true when the history changed.
  bool recordHistory(Track& tr, const MoverState& m) const;
  /// Track::roams and the runs' bounding box, from the track seen (when it changes).
  static void countLines(Track& tr);
  /// [m] the site clearance of the footprint at arc length s of segment i (capped at 5 m).
  double clearanceAt(int segment, double s) const;
  /// The machine's footprint at arc length s of segment i, from the sampled plan.
  const BoxAxes& footprintAt(int segment, double s) const;
  /// Fills `out` with the plan driven on from `machine` (at most max_commit_s).
  void driveOn(const MachineOnPlan& machine, std::vector<Sample>& out,
               double until = std::numeric_limits<double>::infinity()) const;
  /// Braking from sample `from`: the samples until standing (the last one standing).
  void brakeFrom(const Sample& from, double tau_extra, std::vector<Sample>& out) const;
  /// True when sample x at time t + x.tau keeps out of the mover's reach. `sweep`: the machine's
  /// travel since the last sample (its footprint grows by half).
  bool reachClear(const Sample& x, const Track& tr, double t, double margin, double sweep) const;
  /// [m] how far the footprint of an unknown mover may reach at time `at` (`extra_s` later):
  /// `margin`, max_speed for the time since it was seen and the turning allowance.
  double unknownReach(const Track& tr, double at, double extra_s, double margin) const;
  /// The published plan's rectangle at time t + tau (cached per decide time t).
  const BoxAxes& planBox(const Track& tr, double t, double tau) const;
  /// Per mover, out of its reach or outside its corridor (the mover that denies it: `who`).
  bool safe(const Sample& x, double t, double margin, double sweep, int* who) const;
  /// The braking in brake_ ends standable and is safe on the way.
  bool brakeIsSafe(double t, double margin) const;
  GuardDecision chooseWhenDenied(double t, const MachineOnPlan& machine, double margin,
                                 GuardDecision d) const;
  /// True when the machine standing as sample x keeps out of where every mover of unknown plan
  /// can be near_time_s after it arrives.
  bool apartToStand(const Sample& x, double t, double margin) const;
  /// True when the machine may stand at this footprint (outside every corridor).
  bool standable(const BoxAxes& fp, double t, double margin, int* who) const;
  double corridorDistance(const BoxAxes& fp, const Track& tr, double t) const;
  /// [s] the first time the machine along `path` (then standing at its end) is unsafe;
  /// infinity when not within the horizon.
  double firstUnsafe(const std::vector<Sample>& path, double t, double margin) const;
  /// What a mover is likely to do, for the emergency choice.
  enum class Likely {
    PublishedPlans,  ///< only the movers on their published plans, on them
    Velocity,        ///< those, and the others on at their present velocities
    /// those, and the others also anywhere on the track they were seen to drive that they reach
    /// at their speed (a truck that shuttles drives its track back, round its corners)
    VelocityOrTrack,
  };
  /// [s] the first time the machine along `path` (then standing at its end) overlaps a mover as
  /// it is likely to move (`model`); infinity when not within the horizon: what makes a contact
  /// certain for the emergency choice.
  double firstLikelyContact(const std::vector<Sample>& path, double t, Likely model) const;
  /// The footprint meets the part of the unknown mover's seen track within `reach` of where it
  /// was seen (straight-line distance, a lower bound of the distance along the track).
  bool meetsSeenTrack(const BoxAxes& fp, const Track& tr, double reach) const;
  /// Driving on as a machine does that holds again as soon as it may: `drive` up to the first
  /// sample from which braking ends standable (with `margin`), then that braking; all of `drive`
  /// when there is none.
  void escapeOn(const std::vector<Sample>& drive, double t, double margin,
                std::vector<Sample>& out) const;
  /// Driving on must be safe with `margin` + `extra`; a hold, with `margin`.
  GuardDecision decideWith(double t, const MachineOnPlan& machine, double margin, double extra,
                           double min_advance) const;
  bool inWay(int mover_id, const std::vector<Sample>& ahead, double margin) const;
  /// The footprint is within `margin` of a mover's lane proper (its own width along its line or
  /// its published path).
  bool inLane(const BoxAxes& fp, double margin) const;

  VehicleParams vehicle_;
  ControllerConfig controller_;
  MoverGuardConfig config_;
  const Trajectory* trajectory_ = nullptr;
  const SpeedProfile* profile_ = nullptr;
  double spacing_ = 0.25;                  ///< [m] of the sampled plan
  std::vector<std::vector<BoxAxes>> fp_;   ///< per segment, footprints every spacing_
  std::vector<std::vector<float>> clear_;  ///< [m] their clearance to the site (capped)
  std::vector<double> lengths_;            ///< per segment
  std::map<int, Track> tracks_;
  int next_anonymous_ = -1000000;                       ///< ids for movers perceived without one
  mutable std::vector<Sample> drive_, brake_, escape_;  ///< working memory of decide()
};

}  // namespace sitenav
