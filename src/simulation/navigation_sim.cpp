#include "sitenav/simulation/navigation_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "run_tally.hpp"
#include "sitenav/tracking/lateral_controller.hpp"

namespace sitenav {

namespace {

/// The site as it truly is: the original map with the boxes present now. Its checker (a
/// capped distance field) is updated only where a box changes the map.
class TrueSite {
 public:
  TrueSite(const GridMap& original, const VehicleParams& v, double field_cap_m)
      : original_(original), map_(original), checker_(original, v, field_cap_m) {}
  void apply(const SiteEvent& e) {
    if (e.add) {
      boxes_.push_back(e);
    } else {
      boxes_.erase(std::remove_if(boxes_.begin(), boxes_.end(),
                                  [&](const SiteEvent& b) { return b.box_id == e.box_id; }),
                   boxes_.end());
    }
    std::vector<SiteBox> present;
    for (const SiteEvent& b : boxes_) present.push_back(b.box);
    const CellRect changed = applyBox(map_, original_, e.box, e.add, present);
    if (!changed.empty()) checker_ = checker_.withChanges(map_, changed);
  }
  const FootprintChecker& checker() const { return checker_; }
  /// The contact of the footprint at `pose`: an obstacle of the original map or a box present.
  CollisionRecord contact(double t, const Pose2& pose, const VehicleParams& v) const {
    CollisionRecord c = detail::obstacleContact(t, pose, v, map_);
    if (c.index < 0) return c;
    const Cell cell{c.index % map_.width(), c.index / map_.width()};
    if (original_.occupied(cell)) return c;
    for (const SiteEvent& b : boxes_) {
      const auto cells = cellsInside(map_, b.box);
      if (std::find(cells.begin(), cells.end(), cell) != cells.end()) {
        c.with = ContactWith::Box;
        c.index = b.box_id;
        break;
      }
    }
    return c;
  }

 private:
  const GridMap& original_;
  GridMap map_;
  std::vector<SiteEvent> boxes_;  // present now
  FootprintChecker checker_;
};

bool perceived(double range, const Vec2& rear_axle, const OrientedBox& b) {
  return !(range > 0.0) || distance(rear_axle, b) <= range;
}

/// Updates the closest approach to a mover; true when the footprint overlaps one now.
bool moverContact(const std::vector<MoverPath>& paths, double t, const Pose2& pose,
                  const VehicleParams& v, SimResult& r) {
  if (paths.empty()) return false;
  const OrientedBox machine = footprintBox(pose, v);
  bool touching = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const OrientedBox b = paths[i].at(t).box;
    const double reach = std::hypot(machine.half_length, machine.half_width) +
                         std::hypot(b.half_length, b.half_width);
    const double far = (machine.centre - b.centre).norm() - reach;
    if (far > r.closest_mover_approach.distance_m && r.closest_mover_approach.mover >= 0) continue;
    const double d = distance(machine, b);
    if (r.closest_mover_approach.mover < 0 || d < r.closest_mover_approach.distance_m)
      r.closest_mover_approach = MoverApproach{t, d, static_cast<int>(i)};
    if (d <= 0.0 && !touching) {
      touching = true;
      r.closest_mover_approach = MoverApproach{t, 0.0, static_cast<int>(i)};
    }
  }
  return touching;
}

SimStatus statusOf(const Navigator& nav) {
  if (nav.state() == NavState::Reached) return SimStatus::Reached;
  if (nav.state() == NavState::Blocked) return SimStatus::Blocked;
  return detail::simStatusOf(nav.followerStatus());
}

/// The lateral error of the TRUE rear axle against the segment the navigator's follower drives,
/// into the tally while the machine moves.
struct TrueLateral {
  std::size_t plan = 0;  ///< the plan (and segment) u belongs to
  int segment = -1;
  double u = 0.0;
  void update(const Navigator& nav, const VehicleState& s, const ControllerConfig& controller,
              detail::RunTally& tally) {
    const PathFollower* f = nav.follower();
    if (!f || f->trajectory().empty()) return;
    const auto& seg = f->trajectory().segments()[static_cast<std::size_t>(f->segment())];
    const double window = controller.closest_point_window;
    if (nav.plans().size() != plan || f->segment() != segment) {
      plan = nav.plans().size();
      segment = f->segment();
      u = seg.curve.closestPointNear(s.pose.position(), seg.curve.uMin(), window).u;
    }
    const double travel_yaw =
        normalizeAngle(s.pose.yaw + (seg.direction == Gear::Backward ? kPi : 0.0));
    const TrackingErrors te = trackingErrors(seg.curve, s.pose.position(), travel_yaw, u, window);
    u = te.u;
    if (std::abs(s.speed) > controller.standstill_speed) tally.lateral(te.lateral);
  }
};

/// One run of simulateNavigation: the true site, the machine, its sensors and localizer, the
/// movers and the Navigator, stepped at the simulation rate, the navigator at its control rate.
class NavigationRun {
 public:
  NavigationRun(const NavigationProblem& problem, const SimulationConfig& config)
      : problem_(problem),
        config_(config),
        veh_(problem.vehicle),
        nav_(*problem.map, veh_, problem.planner, problem.trajectory, problem.controller,
             problem.navigator),
        site_(*problem.map, veh_, problem.navigator.field_cap_m),
        model_(veh_, config.dt),
        localizer_(makeLocalizer(config.localization, config.sensors, config.ekf)),
        sensors_(detail::makeSensors(config)),
        told_(problem.dynamics.events.size(), false) {
    r_.final_pose = r_.final_estimate = problem.start;
    const PlanResult& first = nav_.setGoal(problem.goal, problem.start, 0.0);
    r_.planning_time_ms = first.stats.planning_time_ms;
    model_.reset(problem.start, first && !first.trajectory.empty()
                                    ? first.trajectory.segments().front().direction
                                    : Gear::Forward);
    localizer_->reset(0.0, problem.start);
    for (const Mover& m : problem.dynamics.movers) paths_.emplace_back(m);
    const double rate = problem.controller.rate_hz > 0.0 ? problem.controller.rate_hz : 20.0;
    steps_per_tick_ = std::max(1L, std::lround(1.0 / (rate * config.dt)));
    tick_dt_ = static_cast<double>(steps_per_tick_) * config.dt;
    max_steps_ = static_cast<long>(std::ceil(config.max_time / config.dt));
    tally_.min_clear = config.clearance_cap;
  }

  SimResult run() {
    long k = 0;
    for (; k <= max_steps_; ++k) {
      if (step(k) || k == max_steps_) break;
      model_.step(vcmd_);
    }
    return finish(k);
  }

 private:
  /// The simulation step k (the navigator's cycle on its ticks); true when the run ends here.
  bool step(long k) {
    const double t = static_cast<double>(k) * config_.dt;
    const std::vector<SiteEvent>& events = problem_.dynamics.events;
    while (next_event_ < events.size() && events[next_event_].t <= t)
      site_.apply(events[next_event_++]);
    const VehicleState& s = model_.state();
    detail::sense(t, s, veh_.wheelbase, sensors_.get(), *localizer_);
    // Any overlap with a mover, standing or driving, is a contact (checked every step).
    const bool touching = moverContact(paths_, t, s.pose, veh_, r_);
    if (touching && !r_.collision) {
      r_.collision =
          CollisionRecord{t, s.pose, ContactWith::Mover, r_.closest_mover_approach.mover};
      tally_.min_clear = 0.0;
      if (k % steps_per_tick_ != 0) {  // between controller ticks: the run ends here
        ++r_.mover_contacts;
        status_ = SimStatus::Collision;
        r_.message = detail::collisionMessage(*r_.collision);
        r_.final_estimate = localizer_->estimate(t).pose;
        done_ = true;
        return true;
      }
    }
    if (k % steps_per_tick_ != 0) return false;
    return tick(t, k, touching);
  }

  /// What the machine learns of at `t`: events that have happened, within its perception range,
  /// and the movers it sees.
  NavigatorInput input(double t, long k, const Pose2& pose) {
    const SiteDynamics& dyn = problem_.dynamics;
    NavigatorInput in;
    in.t = t;
    in.dt = k == 0 ? 0.0 : tick_dt_;
    in.estimate = localizer_->estimate(t);
    in.measured_speed = in.estimate.speed;
    for (std::size_t i = 0; i < next_event_; ++i) {
      if (told_[i] ||
          !perceived(dyn.perception_range_m, pose.position(), toOrientedBox(dyn.events[i].box)))
        continue;
      told_[i] = true;
      in.changes.push_back(MapChange{dyn.events[i].box_id, dyn.events[i].box, dyn.events[i].add});
    }
    for (std::size_t i = 0; i < paths_.size(); ++i) {
      MoverState m = paths_[i].at(t);
      m.id = static_cast<int>(i);
      if (paths_[i].mover().plan_known) m.plan = paths_[i].mover();
      if (perceived(dyn.perception_range_m, pose.position(), m.box))
        in.movers.push_back(std::move(m));
    }
    return in;
  }

  /// The navigator's cycle at step k; true when the run ends here.
  bool tick(double t, long k, bool touching) {
    const VehicleState& s = model_.state();
    const NavigatorInput in = input(t, k, s.pose);
    const NavigatorOutput out = nav_.step(in);
    vcmd_.speed = out.command.speed;
    vcmd_.steering = out.command.steering;
    if (config_.record_trace) {
      r_.trace.push_back({t, s.pose.x, s.pose.y, s.pose.yaw, s.speed, s.steering});
      r_.estimates.push_back(in.estimate.pose);
      r_.estimate_covariances.push_back(in.estimate.covariance);
      if (r_.nav_states.empty() || r_.nav_states.back().second != toString(out.state))
        r_.nav_states.emplace_back(t, toString(out.state));
    }
    lateral_.update(nav_, s, problem_.controller, tally_);
    // Contacts with the site as it is now (the movers are looked at every step, in step()).
    tally_.min_clear =
        std::min(tally_.min_clear, site_.checker().clearance(s.pose, config_.clearance_cap));
    if (tally_.min_clear <= 0.0 && !r_.collision) r_.collision = site_.contact(t, s.pose, veh_);
    if (touching) ++r_.mover_contacts;
    if (sensors_) detail::RunTally::consistency(in.estimate, s.pose, r_);
    if (r_.collision) {
      status_ = SimStatus::Collision;
      r_.message = detail::collisionMessage(*r_.collision);
      done_ = true;
    } else if (isFinal(out.state)) {
      status_ = statusOf(nav_);
      r_.abort_reason = status_ == SimStatus::Blocked ? AbortReason::None : nav_.abortReason();
      r_.message = detail::messageOf(status_, r_.abort_reason);
      done_ = true;
    }
    if (done_) r_.final_estimate = in.estimate.pose;
    return done_;
  }

  /// The result after the last step k.
  SimResult finish(long k) {
    const double end = static_cast<double>(k) * config_.dt;
    if (!done_) {
      r_.message = "time limit reached";
      r_.final_estimate = localizer_->estimate(end).pose;
    }
    tally_.finish(r_, status_, model_.state(), problem_.goal, end);
    r_.corrections = nav_.corrections() + (nav_.follower() ? nav_.follower()->corrections() : 0);
    r_.uncertain_wait_s = nav_.uncertainWaitTime();
    r_.segments_driven = 0;
    for (const Trajectory& p : nav_.plans())
      r_.segments_driven += static_cast<int>(p.segments().size());
    r_.plans = nav_.plans();
    r_.replan_records = nav_.replans();
    if (!r_.replan_records.empty())
      r_.replan_records.erase(r_.replan_records.begin());  // the first plan
    r_.replans = static_cast<int>(r_.replan_records.size());
    finishMovers();
    r_.events_seen = nav_.eventsSeen();
    if (sensors_ && config_.record_gps) r_.gps_fixes = sensors_->gpsFixes();
    if (nav_.plans().empty() && status_ != SimStatus::Collision && status_ != SimStatus::Blocked) {
      // Never had a plan: the static semantics (no_path) unless it timed out waiting.
      if (status_ != SimStatus::Timeout) status_ = r_.status = SimStatus::NoPath;
    }
    if (r_.message.empty()) r_.message = toString(r_.status);
    return std::move(r_);
  }

  /// The result's holds for movers and what blocked the machine.
  void finishMovers() {
    r_.wait_s = nav_.waitTime();
    r_.yield_records = nav_.yields();
    r_.avoided_stretches = nav_.avoidedStretches();
    r_.blocked_by_mover = status_ == SimStatus::Blocked ? nav_.blockedBy() : -1;
    if (r_.blocked_by_mover >= 0)
      r_.message = "blocked: mover " + std::to_string(r_.blocked_by_mover) +
                   " left no safe gap for " + detail::seconds(nav_.blockedWait());
  }

  const NavigationProblem& problem_;
  const SimulationConfig& config_;
  const VehicleParams& veh_;
  SimResult r_;
  Navigator nav_;
  TrueSite site_;
  VehicleModel model_;
  std::unique_ptr<Localizer> localizer_;
  std::unique_ptr<SensorSimulator> sensors_;
  std::vector<MoverPath> paths_;
  long steps_per_tick_ = 1;
  double tick_dt_ = 0.0;
  long max_steps_ = 0;
  std::size_t next_event_ = 0;  ///< the next event to happen on the true site
  std::vector<bool> told_;      ///< the navigator has learnt of event i
  detail::RunTally tally_;
  TrueLateral lateral_;
  SimStatus status_ = SimStatus::Timeout;
  bool done_ = false;
  VehicleCommand vcmd_;
};

}  // namespace

SimResult simulateNavigation(const NavigationProblem& problem, const SimulationConfig& config) {
  if (!problem.map) throw std::invalid_argument("simulateNavigation: no map");
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulateNavigation: dt must be > 0");
  return NavigationRun(problem, config).run();
}

}  // namespace sitenav
