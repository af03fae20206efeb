#pragma once
/// \file The navigator (issue 16, docs/NAVIGATION.md): the loop the machine runs on a changing
/// site — plan, follow, monitor, replan. It owns the goal, the site map as it is known now, the
/// plan and the follower. Struct in (the time, the pose estimate, map changes since the last
/// cycle, the perceived movers), struct out (the command and the navigator's state); no I/O.
/// The simulator drives it, and so could a real machine.
#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/localization/estimate.hpp"
#include "sitenav/navigation/crossing_choice.hpp"
#include "sitenav/navigation/mover_guard.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/route_planner.hpp"
#include "sitenav/tracking/path_follower.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {

/// The navigator's state (result.json `status` is derived from it).
enum class NavState {
  Planning,  ///< braking to a stop to plan from where the machine stands
  Driving,   ///< following the plan
  Yielding,  ///< stopped or stopping for a mover whose predicted footprint meets the route
  Waiting,   ///< no path now: standing, retrying every replan_retry_s
  Reached,   ///< on the target
  Blocked,   ///< no path for blocked_after_s: gave up (final)
  Stopped,   ///< the follower ended otherwise (its status tells why; final)
};
/// "planning" | "driving" | "yielding" | "waiting" | "reached" | "blocked" | "stopped".
const char* toString(NavState s);
inline bool isFinal(NavState s) {
  return s == NavState::Reached || s == NavState::Blocked || s == NavState::Stopped;
}

/// Why the Navigator plans (result.json replan_records[].reason, as toString gives it).
enum class ReplanCause {
  Initial,      ///< the first plan, to the goal just set
  Blocked,      ///< a change blocked the route
  ParkedMover,  ///< movers standing in the way were taken into the map
  Crossing,     ///< a lane's crossing was chosen or given up
  Retry,        ///< no path before: tried again after replan_retry_s
  Reopened,     ///< a box went while there was no path
  Retreat,      ///< standing where a mover's corridor came to reach: back off the way it came
  Resume,       ///< after a retreat: the plan to the goal again
};
/// "initial" | "blocked" | "parked_mover" | "crossing" | "retry" | "reopened" | "retreat" |
/// "resume".
const char* toString(ReplanCause c);

/// Defaults in this one place (docs/NAVIGATION.md, "Parameters").
struct NavigatorConfig {
  double replan_retry_s = 5.0;     ///< [s] without a path: plan again this often
  double blocked_after_s = 120.0;  ///< [s] without a path this long: blocked
  int max_replans_per_min = 10;    ///< replans in any 60 s window; more wait (no replan storms)
  /// [s] an unknown mover's corridor (where the machine may not wait) reaches as far as it may
  /// drive in this time (docs/NAVIGATION.md, "Moving machines")
  double mover_horizon_s = 20.0;
  double mover_margin_m =
      1.0;  ///< [m] the machine's and a mover's footprints keep this apart (+ k sigma_fp)
  /// [m] a mover with a published plan perceived farther than this off it (or 20 deg off its
  /// heading) is predicted as an unknown one from then on; its predictions grow by it
  double mover_plan_tolerance_m = 0.5;
  /// [m/s] the speed limit assumed of a mover that reports none (MoverState::max_speed <= 0)
  double mover_default_max_speed = 5.0;
  /// Where a mover's published plan leaves no gap long enough for the machine to cross its lane,
  /// the lane is taken into the map there (not the ends), so that the route crosses where a gap
  /// comes (docs/NAVIGATION.md, "Choosing the crossing"). false: cross where the route does.
  bool choose_crossings = true;
  /// [m] a crossing is chosen where the machine, square to the lane just outside the mover's
  /// corridor on either side, keeps at least this from the site's obstacles: beside a pile or
  /// the fence the follower's uncertainty rule may stop it half out of the lane when the fix
  /// degrades while it crosses. Where no point of the lane has that room, the gaps alone decide.
  double crossing_room_m = 1.5;
  /// [s] holding this long for a mover with a published plan ends blocked (its plan leaves gaps
  /// that come; blocked_after_s is for movers whose plan is unknown)
  double known_plan_wait_s = 600.0;
  double blocked_clearance_m =
      0.05;                        ///< [m] a planned pose closer than this to a new obstacle blocks
  double monitor_spacing_m = 0.5;  ///< [m] poses of the remaining trajectory checked
  /// [m] > the trajectory's required clearance: every plan is first made with this clearance
  /// (safety margin and required clearance), the ordinary route when there is none — what the
  /// follower's uncertainty rule will need (routeClearance). 0: ordinary routes only.
  double route_clearance_m = 0.0;
  /// [s] a replan's wide route (route_clearance_m) gets at most this of the planner's
  /// time_budget_s; the ordinary route follows when it finds none in time (the first plan gets
  /// the whole budget). <= 0: the whole budget.
  double wide_replan_budget_s = 0.1;
  /// [m] the checkers' distance fields hold distances up to this (FootprintChecker field_cap_m):
  /// a change is absorbed by redoing the field only within this of it (docs/NAVIGATION.md,
  /// "Incremental re-preparation"). Larger: fewer look-ups on open ground, costlier changes.
  double field_cap_m = 30.0;
  /// [m] a replan for a blocked route first plans only to the old plan this far past its last
  /// blocked pose (or to the end of that segment) and keeps the rest of the old plan, verified
  /// on the map as known now; when that fails, it plans to the goal. 0: always to the goal.
  double rejoin_after_m = 15.0;
  /// A localizer that holds its last position fix until the next one (the paper's `simple`: the
  /// latest GNSS fix as it is) reports a position that stands still while the machine drives;
  /// in an outage the machine would plan, follow and decide about movers from where it was.
  /// true: while the estimate's position stays exactly where it was with a fix older than 0
  /// (a localizer that predicts never does that while the machine moves), the navigator carries
  /// it on by the measured speed along the estimate's heading (dead reckoning), its position
  /// sigma the one at the fix plus dead_reckon_drift per metre driven (when that is smaller than
  /// the localizer's own); the next fix that moves the position ends it (docs/NAVIGATION.md,
  /// "Held fixes").
  bool dead_reckon_held_fix = true;
  /// [m per m] the position sigma dead reckoning adds per metre driven: wheel-radius and
  /// heading errors of a few percent (the odometry's scale error, the yaw's sigma) with room.
  double dead_reckon_drift = 0.05;
  /// [s] yielding this long to movers that stand still (below 0.1 m/s, with an id): they are
  /// taken into the map as obstacles (their rectangle grown by up to mover_margin_m) and planned
  /// around until they move again. 0: never (a parked mover blocks after blocked_after_s).
  double parked_mover_after_s = 10.0;
  /// [m] holding where a mover's corridor came to reach the machine (an unknown mover turned:
  /// its line now runs through the hold), the machine backs off along the way it drove, at most
  /// this far, to the first pose where it may stand (docs/NAVIGATION.md, "Backing off"). 0: never.
  double retreat_max_m = 30.0;
};

/// A change of the site since the last cycle: a box that appeared (`add`) or went.
struct MapChange {
  int id = 0;  ///< the box's identity (the scenario's add_box index)
  SiteBox box;
  bool add = true;
};

struct NavigatorInput {
  double t = 0.0;   ///< [s]
  double dt = 0.0;  ///< [s] since the last cycle (0 on the first)
  Estimate estimate;
  double measured_speed = 0.0;     ///< [m/s] signed
  std::vector<MapChange> changes;  ///< since the last cycle (perceived ones only)
  std::vector<MoverState> movers;  ///< perceived now
};

/// One hold for movers (result.json yield_records[]): when, for whom, where, why.
struct YieldRecord {
  double t_start = 0.0;            ///< [s]
  double t_end = 0.0;              ///< [s] (the run's end when it never drove on)
  int mover = -1;                  ///< MoverState::id of the mover that denied driving on
  std::optional<Pose2> hold_pose;  ///< where the machine stood (none: it drove on before)
  YieldReason reason = YieldReason::Gap;
};

struct NavigatorOutput {
  Command command;  ///< speed and steering set-points (the follower's, or a brake)
  NavState state = NavState::Planning;
};

/// One replan: when, why, and what it cost.
struct ReplanRecord {
  double t = 0.0;                            ///< [s]
  ReplanCause cause = ReplanCause::Initial;  ///< why (result.json `reason`: toString(cause))
  double planning_time_ms = 0.0;  ///< [ms] map update (since the change) + planning, wall clock
  bool ok = false;                ///< a verified plan came out
  bool rejoined = false;          ///< a detour back onto the old plan, whose rest it keeps
};

class Navigator {
 public:
  /// `site`: the map as known at the start (the original). \throws std::invalid_argument as
  /// PlanningMap does for an unusable map or config.
  Navigator(const GridMap& site, const VehicleParams& vehicle, const PlannerConfig& planner,
            const TrajectoryConfig& trajectory, const ControllerConfig& controller,
            const NavigatorConfig& config = {});

  /// Sets the goal and plans from `pose` at time t (the initial plan; a failure starts waiting).
  /// Returns the plan's result.
  const PlanResult& setGoal(const Pose2& goal, const Pose2& pose, double t);
  NavigatorOutput step(const NavigatorInput& in);

  NavState state() const { return state_; }
  /// The follower's status and abort reason when the state is Stopped.
  FollowerStatus followerStatus() const {
    return follower_ ? follower_->status() : FollowerStatus::Aborted;
  }
  AbortReason abortReason() const {
    return follower_ ? follower_->abortReason() : AbortReason::None;
  }
  const std::vector<ReplanRecord>& replans() const { return replans_; }
  /// Every hold for movers so far (the last one still open while the state is Yielding).
  const std::vector<YieldRecord>& yields() const { return yields_; }
  /// Every lane stretch taken into the map so that the route crosses elsewhere (chooseCrossings).
  const std::vector<SiteBox>& avoidedStretches() const { return avoided_; }
  /// The mover whose gap never came when the state is Blocked by a mover (-1: no path).
  int blockedBy() const { return blocked_mover_; }
  /// [s] how long the machine held for that mover before it gave up.
  double blockedWait() const { return blocked_wait_s_; }
  const std::vector<Trajectory>& plans() const { return plans_; }  ///< every plan driven, in order
  double waitTime() const { return wait_s_; }  ///< [s] yielding or without a path
  int eventsSeen() const { return events_seen_; }
  const GridMap& map() const { return map_; }
  /// The clearance checker of the site as known now (without the navigator's crossing boxes).
  const std::shared_ptr<const FootprintChecker>& checker() const { return site_checker_; }
  /// [ms] spent absorbing map changes (map, region growing, blocks, checker), over the run.
  double mapUpdateTime() const { return map_update_total_ms_; }
  const PathFollower* follower() const { return follower_.get(); }
  const PlanResult& lastPlan() const { return last_plan_; }
  int corrections() const { return corrections_; }
  double uncertainWaitTime() const {
    return uncertain_wait_s_ + (follower_ ? follower_->uncertainWaitTime() : 0.0);
  }

 private:
  /// `site`: changes of the site (counted in events_seen), else the navigator's own (parked
  /// movers).
  void applyChanges(const std::vector<MapChange>& changes, bool site = true);
  /// The perceived movers less the parked ones (which the map holds); parked movers that move
  /// again leave the map.
  std::vector<MoverState> unparkMovers(const std::vector<MoverState>& movers);
  /// Takes the standing movers the machine yields to into the map; true when it took any.
  bool parkMovers(const std::vector<MoverState>& movers, const Estimate& estimate, int mover_id,
                  double t);
  /// True when an added box blocks the remaining trajectory; records the last blocked pose.
  bool routeBlocked(const std::vector<SiteBox>& added);
  /// The old plan past the blocked part, from each candidate rejoin pose on, in order (empty:
  /// none; not yet verified on the map as known now).
  std::vector<Trajectory> rejoinTails() const;
  /// A detour with `planner` from `pose` onto one of the tails, the tail appended.
  std::optional<PlanResult> rejoin(const Planner& planner, const Pose2& pose,
                                   const std::vector<Trajectory>& tails) const;
  /// The lane of a mover with a published plan: its gaps, the crossing kept open (the rest of the
  /// lane is in the map) and the crossings given up.
  struct LaneChoice {
    int mover = -1;
    /// Every mover on this lane (mover among them): two trucks shuttling on one lane share its
    /// crossing (an opening per truck would leave the route none, held-out pair 90019).
    std::vector<int> movers;
    Mover plan;
    LaneGaps gaps;
    std::vector<double> tried;  ///< [m] along the lane
    std::optional<double> at;   ///< [m] along the lane; none: the whole lane is open
    std::vector<int> box_ids;
    double need_s = 0.0;  ///< [s] the crossing time the gaps were chosen for
    int rechecks = 0;     ///< choices made again for a slower crossing
    bool drives(int id) const {
      return std::find(movers.begin(), movers.end(), id) != movers.end();
    }
  };
  LaneGaps gapsOf(const LaneChoice& lane, double t, const Vec2& machine,
                  const std::vector<MoverPath>& known) const;
  /// The movers on their published plans whose paths come near `lane`'s.
  std::vector<MoverPath> occupantsOf(const Mover& lane) const;
  /// After a plan: a lane crossed slower than its gaps were chosen for is chosen again for the
  /// plan's own crossing time (and planned again) when that moves the crossing.
  void checkExposure(double t);
  /// Chooses the crossing of every lane of a newly seen mover with a published plan (and drops
  /// the choice of a mover that left its plan).
  void chooseCrossings(double t);
  /// A lane's choice for `mover` on its published `plan`: the crossing time it needs and the gaps
  /// from where the machine is now.
  LaneChoice newLane(int mover, const Mover& plan, double t) const;
  /// Takes mover `m` into the choice of a lane its path runs along (either path within the other's
  /// corridor); false when it drives a lane of its own.
  bool joinLane(const MoverState& m, double t, std::vector<MapChange>& changes);
  /// [m] what the machine keeps from a mover with a published plan (margin and tolerance).
  double crossingKeep() const;
  /// [m] the same with the estimate's uncertainty, k sigma_fp, as the guard keeps it: what a gap
  /// must leave for the machine to use it.
  double gapKeep() const;
  /// [m] half the width of a lane's opening.
  double openingHalfWidth() const;
  /// [m] an opening lies at least this far from a lane's ends.
  double crossingEndMargin() const;
  void dropLaneBoxes(LaneChoice& lane, std::vector<MapChange>& changes);
  /// The next best crossing of the lane (the present one given up), the rest of the lane into
  /// the map; after a few, none (the whole lane open).
  void openCrossing(LaneChoice& lane, std::vector<MapChange>& changes,
                    std::optional<double> choice = std::nullopt);
  /// The next crossing of the mover's lane (mover < 0: of every lane with an opening).
  void nextCrossings(int mover);
  /// The next crossing of every lane `which` selects; true when the map changed (then applied).
  bool moveCrossings(const std::function<bool(const LaneChoice&)>& which);
  /// A crossing plan that lost the wide route the plan before it kept: the next opening of every
  /// lane that has one left instead (true: planning again); the last ones are kept.
  bool narrowCrossing(const RoutePlan& route, ReplanCause cause);
  /// Standing at a hold for a mover whose plan leaves no gap for this crossing within two of its
  /// lane periods: the next crossing, and a plan through it.
  void avoidCrossing(const NavigatorInput& in, const MachineOnPlan& machine);
  /// [s] holding for this mover this long ends blocked (known_plan_wait_s or blocked_after_s).
  double yieldLimit(int mover) const;
  /// Where the machine stands on its plan, as the mover guard needs it.
  MachineOnPlan machineOnPlan(const NavigatorInput& in) const;
  /// The guard's look: drive on or hold; opens and closes yield records.
  void lookAtMovers(const NavigatorInput& in);
  bool tryPlan(const Pose2& pose, double t, ReplanCause cause);
  /// The machine follows `plan` from now on (the guard looks at it).
  void follow(const Trajectory& trajectory);
  /// Standing where a mover's corridor reaches: a plan back along the way driven to the first
  /// pose where it may stand (retreat_max_m); true when the machine follows one now.
  bool retreat(double t);
  /// The way driven (driven_): the plan's pose where the follower is, every 0.5 m.
  void recordDriven(const Command& c);
  /// The way back from the machine to driven_[to], verified; none when it does not fit.
  std::optional<Trajectory> wayBack(std::size_t to) const;
  /// Where the machine may stand for the guard now: its margins with the estimate's uncertainty.
  double standingNeed() const;
  /// The machine stands (its measured speed below the follower's standstill speed).
  bool standsStill(const NavigatorInput& in) const;
  Command brake() const;
  /// Yielding (the follower not stepped): the progress along the segment from the estimate.
  void trackWhileYielding(const Estimate& estimate);
  /// Driving or yielding: the guard's look when due, then the hold (which may end blocked or park
  /// the mover in the way); true when the machine holds this cycle.
  bool yieldToMovers(const NavigatorInput& in, double dt);
  /// Planning or waiting for a plan: plans (or retries) once the machine stands.
  void standStep(const NavigatorInput& in, bool standing, double dt);
  /// Driving: the follower's cycle (its own waits only where the machine may stand).
  Command driveStep(const NavigatorInput& in);

  GridMap original_, map_;
  /// The site as known (original map, boxes, parked movers) without the navigator's crossing
  /// boxes, and its checker: the follower's clearance.
  GridMap site_map_;
  std::shared_ptr<const FootprintChecker> site_checker_;
  VehicleParams vehicle_;
  PlannerConfig planner_config_;
  TrajectoryConfig trajectory_config_;
  ControllerConfig controller_;
  NavigatorConfig config_;
  // The site prepared as known now: the ordinary planner and the wide-route one (grown by
  // route_clearance_m; none when not wanted or refused), sharing one checker; updated in place of
  // a rebuild on every change (RoutePlanner::withChanges).
  std::optional<RoutePlanner> route_;
  std::vector<std::pair<int, SiteBox>> boxes_;  ///< active added boxes
  std::unique_ptr<PathFollower> follower_;
  Pose2 goal_;
  /// The held fix carried on by dead reckoning (NavigatorConfig::dead_reckon_held_fix): the
  /// position the localizer reports and what the machine drove since it has held it.
  struct HeldFix {
    Vec2 reported = Vec2::Zero();
    double sigma = 0.0;          ///< [m] the position sigma of the fix
    Vec2 driven = Vec2::Zero();  ///< [m] displacement since
    double path = 0.0;           ///< [m] distance driven since
  };
  std::optional<HeldFix> held_fix_;
  /// The estimate with a held fix carried on (HeldFix); in.estimate itself when there is none.
  Estimate carriedOn(const NavigatorInput& in);
  /// The estimate of the present cycle, a held fix carried on (before the first cycle: the pose
  /// setGoal was given); the one pose of the machine the navigator keeps.
  Estimate estimate_;
  NavState state_ = NavState::Planning;
  PlanResult last_plan_;
  std::vector<ReplanRecord> replans_;
  std::vector<Trajectory> plans_;
  std::vector<double> replan_times_;  ///< [s] for the rate limit
  double map_update_ms_ = 0.0;        ///< [ms] spent absorbing changes since the last plan
  double map_update_total_ms_ = 0.0;  ///< [ms] over the run
  double no_path_since_ = -1.0, next_retry_ = 0.0;
  bool reopened_ = false;  ///< a box went since the last failed plan: retry now
  double wait_s_ = 0.0;
  double yield_since_ = 0.0;  ///< [s] start of the current yield
  /// [s] the start of the yield a retreat interrupted: the hold after it goes on counting
  std::optional<double> retreat_yield_since_;
  double retreat_m_ = 0.0;   ///< [m] the last retreat's length along the way driven
  double resumed_m_ = 0.0;   ///< [m] driven since it ended
  bool retreating_ = false;  ///< the plan followed is a retreat (its end: plan to the goal)
  bool resumed_ = false;  ///< planned after a retreat: the guard looks as at a hold until it drives
  std::optional<double> cornered_since_;  ///< [s] standing where no hold is left, since
  struct DrivenPose {
    Pose2 pose;
    Gear gear = Gear::Forward;
  };
  /// The plan's pose and gear `remaining` before the end of the follower's segment `segment`.
  DrivenPose planPose(int segment, double remaining) const;
  std::vector<DrivenPose> driven_;  ///< the way driven (retreat_max_m of it), the last now
  double mover_check_t_ = -1e9;     ///< [s] the last mover look
  MoverGuard guard_;
  GuardDecision decision_;  ///< the guard's last look
  std::vector<YieldRecord> yields_;
  int blocked_mover_ = -1;
  double blocked_wait_s_ = 0.0;
  std::vector<MoverState> movers_;     ///< perceived now, less the parked ones
  std::vector<int> crossing_checked_;  ///< movers whose lane was looked at (chooseCrossings)
  std::vector<int> crossing_skipped_;  ///< movers whose lane the plan does not cross
  std::size_t crossing_plans_ = 0;     ///< plans_.size() when crossing_skipped_ was made
  std::vector<LaneChoice> lanes_;
  std::vector<SiteBox> avoided_;  ///< every stretch taken in (pictures)
  int events_seen_ = 0;
  double remaining_ = 0.0;   ///< [m] the follower's distance to its segment's end
  std::vector<int> parked_;  ///< ids of the movers the map holds as obstacles
  ReplanCause plan_cause_ = ReplanCause::Blocked;  ///< why the Planning state plans
  bool plan_wide_ = false;                         ///< the plan driven now is a wide-route one
  int blocked_segment_ = -1;  ///< the last blocked pose of the plan: segment (-1: none)
  double blocked_s_ = 0.0;    ///< [m] and arc length in it
  double last_steering_ = 0.0;
  Gear last_gear_ = Gear::Forward;
  int corrections_ = 0;            ///< of followers replaced by a replan
  double uncertain_wait_s_ = 0.0;  ///< of followers replaced by a replan
};

}  // namespace sitenav
