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

}  // namespace

SimResult simulateNavigation(const NavigationProblem& problem, const SimulationConfig& config) {
  if (!problem.map) throw std::invalid_argument("simulateNavigation: no map");
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulateNavigation: dt must be > 0");
  const VehicleParams& veh = problem.vehicle;
  SimResult r;
  r.final_pose = r.final_estimate = problem.start;

  Navigator nav(*problem.map, veh, problem.planner, problem.trajectory, problem.controller,
                problem.navigator);
  const PlanResult& first = nav.setGoal(problem.goal, problem.start, 0.0);
  r.planning_time_ms = first.stats.planning_time_ms;
  TrueSite site(*problem.map, veh, problem.navigator.field_cap_m);

  VehicleModel model(veh, config.dt);
  model.reset(problem.start, first && !first.trajectory.empty()
                                 ? first.trajectory.segments().front().direction
                                 : Gear::Forward);
  std::unique_ptr<Localizer> localizer =
      makeLocalizer(config.localization, config.sensors, config.ekf);
  localizer->reset(0.0, problem.start);
  std::unique_ptr<SensorSimulator> sensors;
  if (config.localization != LocalizationMode::Exact) {
    sensors = std::make_unique<SensorSimulator>(config.sensors, config.seed);
    sensors->reset(0.0);
    sensors->setRecording(config.record_gps);
  }

  const SiteDynamics& dyn = problem.dynamics;
  std::vector<MoverPath> paths;
  for (const Mover& m : dyn.movers) paths.emplace_back(m);
  const double rate = problem.controller.rate_hz > 0.0 ? problem.controller.rate_hz : 20.0;
  const long steps_per_tick = std::max(1L, std::lround(1.0 / (rate * config.dt)));
  const double tick_dt = static_cast<double>(steps_per_tick) * config.dt;
  const long max_steps = static_cast<long>(std::ceil(config.max_time / config.dt));
  std::size_t next_event = 0;                        // the next event to happen on the true site
  std::vector<bool> told(dyn.events.size(), false);  // the navigator has learnt of event i

  detail::RunTally tally;
  tally.min_clear = config.clearance_cap;
  std::size_t lat_plan = 0;  // the plan (and segment) u_true belongs to
  int lat_segment = -1;
  double u_true = 0.0;
  SimStatus status = SimStatus::Timeout;
  bool done = false;
  VehicleCommand vcmd;
  long k = 0;
  for (; k <= max_steps; ++k) {
    const double t = static_cast<double>(k) * config.dt;
    while (next_event < dyn.events.size() && dyn.events[next_event].t <= t)
      site.apply(dyn.events[next_event++]);
    const VehicleState& s = model.state();
    if (sensors) {
      sensors->update(t, s.pose, s.speed, s.speed * std::tan(s.steering) / veh.wheelbase,
                      *localizer);
    } else {
      localizer->onTruth(t, s.pose, s.speed);
    }
    // Any overlap with a mover, standing or driving, is a contact (checked every step).
    const bool touching = moverContact(paths, t, s.pose, veh, r);
    if (touching && !r.collision) {
      r.collision = CollisionRecord{t, s.pose, ContactWith::Mover, r.closest_mover_approach.mover};
      tally.min_clear = 0.0;
      if (k % steps_per_tick != 0) {  // between controller ticks: the run ends here
        ++r.mover_contacts;
        status = SimStatus::Collision;
        r.message = detail::collisionMessage(*r.collision);
        r.final_estimate = localizer->estimate(t).pose;
        done = true;
        break;
      }
    }
    if (k % steps_per_tick != 0) {
      if (k == max_steps) break;
      model.step(vcmd);
      continue;
    }
    NavigatorInput in;
    in.t = t;
    in.dt = k == 0 ? 0.0 : tick_dt;
    in.estimate = localizer->estimate(t);
    in.measured_speed = in.estimate.speed;
    // What the machine learns of now: events that have happened, within its perception range.
    for (std::size_t i = 0; i < next_event; ++i) {
      if (told[i] ||
          !perceived(dyn.perception_range_m, s.pose.position(), toOrientedBox(dyn.events[i].box)))
        continue;
      told[i] = true;
      in.changes.push_back(MapChange{dyn.events[i].box_id, dyn.events[i].box, dyn.events[i].add});
    }
    for (std::size_t i = 0; i < paths.size(); ++i) {
      MoverState m = paths[i].at(t);
      m.id = static_cast<int>(i);
      if (paths[i].mover().plan_known) m.plan = paths[i].mover();
      if (perceived(dyn.perception_range_m, s.pose.position(), m.box))
        in.movers.push_back(std::move(m));
    }
    const NavigatorOutput out = nav.step(in);
    vcmd.speed = out.command.speed;
    vcmd.steering = out.command.steering;
    if (config.record_trace) {
      r.trace.push_back({t, s.pose.x, s.pose.y, s.pose.yaw, s.speed, s.steering});
      r.estimates.push_back(in.estimate.pose);
      r.estimate_covariances.push_back(in.estimate.covariance);
      if (r.nav_states.empty() || r.nav_states.back().second != toString(out.state))
        r.nav_states.emplace_back(t, toString(out.state));
    }
    if (const PathFollower* f = nav.follower(); f && !f->trajectory().empty()) {
      // Lateral error of the TRUE rear axle against the segment the follower drives.
      const auto& seg = f->trajectory().segments()[static_cast<std::size_t>(f->segment())];
      const double window = problem.controller.closest_point_window;
      if (nav.plans().size() != lat_plan || f->segment() != lat_segment) {
        lat_plan = nav.plans().size();
        lat_segment = f->segment();
        u_true = seg.curve.closestPointNear(s.pose.position(), seg.curve.uMin(), window).u;
      }
      const double travel_yaw =
          normalizeAngle(s.pose.yaw + (seg.direction == Gear::Backward ? kPi : 0.0));
      const TrackingErrors te =
          trackingErrors(seg.curve, s.pose.position(), travel_yaw, u_true, window);
      u_true = te.u;
      if (std::abs(s.speed) > problem.controller.standstill_speed) tally.lateral(te.lateral);
    }
    // Contacts with the site as it is now (the movers are looked at every step, above).
    tally.min_clear =
        std::min(tally.min_clear, site.checker().clearance(s.pose, config.clearance_cap));
    if (tally.min_clear <= 0.0 && !r.collision) r.collision = site.contact(t, s.pose, veh);
    if (touching) ++r.mover_contacts;
    if (sensors) detail::RunTally::consistency(in.estimate, s.pose, r);
    if (r.collision) {
      status = SimStatus::Collision;
      r.message = detail::collisionMessage(*r.collision);
      done = true;
    } else if (isFinal(out.state)) {
      status = statusOf(nav);
      r.abort_reason = status == SimStatus::Blocked ? AbortReason::None : nav.abortReason();
      r.message = detail::messageOf(status, r.abort_reason);
      done = true;
    }
    if (done) {
      r.final_estimate = in.estimate.pose;
      break;
    }
    if (k == max_steps) break;
    model.step(vcmd);
  }
  if (!done) {
    r.message = "time limit reached";
    r.final_estimate = localizer->estimate(static_cast<double>(k) * config.dt).pose;
  }
  tally.finish(r, status, model.state(), problem.goal, static_cast<double>(k) * config.dt);
  r.corrections = nav.corrections() + (nav.follower() ? nav.follower()->corrections() : 0);
  r.uncertain_wait_s = nav.uncertainWaitTime();
  r.segments_driven = 0;
  for (const Trajectory& p : nav.plans())
    r.segments_driven += static_cast<int>(p.segments().size());
  r.plans = nav.plans();
  r.replan_records = nav.replans();
  if (!r.replan_records.empty())
    r.replan_records.erase(r.replan_records.begin());  // the first plan
  r.replans = static_cast<int>(r.replan_records.size());
  r.wait_s = nav.waitTime();
  r.yield_records = nav.yields();
  r.avoided_stretches = nav.avoidedStretches();
  r.blocked_by_mover = status == SimStatus::Blocked ? nav.blockedBy() : -1;
  if (r.blocked_by_mover >= 0)
    r.message = "blocked: mover " + std::to_string(r.blocked_by_mover) + " left no safe gap for " +
                detail::seconds(nav.blockedWait());
  r.events_seen = nav.eventsSeen();
  if (sensors && config.record_gps) r.gps_fixes = sensors->gpsFixes();
  if (nav.plans().empty() && status != SimStatus::Collision && status != SimStatus::Blocked) {
    // Never had a plan: the static semantics (no_path) unless it timed out waiting.
    if (status != SimStatus::Timeout) status = r.status = SimStatus::NoPath;
  }
  if (r.message.empty()) r.message = toString(r.status);
  return r;
}

}  // namespace sitenav
