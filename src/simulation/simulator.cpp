#include "sitenav/simulation/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "run_tally.hpp"
#include "sitenav/tracking/lateral_controller.hpp"

namespace sitenav {

const char* toString(ContactWith w) {
  switch (w) {
    case ContactWith::Obstacle:
      return "obstacle";
    case ContactWith::Box:
      return "box";
    case ContactWith::Mover:
      return "mover";
  }
  return "unknown";
}

const char* toString(SimStatus s) {
  switch (s) {
    case SimStatus::Reached:
      return "reached";
    case SimStatus::StoppedShort:
      return "stopped_short";
    case SimStatus::Aborted:
      return "aborted";
    case SimStatus::Collision:
      return "collision";
    case SimStatus::Timeout:
      return "timeout";
    case SimStatus::NoPath:
      return "no_path";
    case SimStatus::StoppedUncertain:
      return "stopped_uncertain";
    case SimStatus::Blocked:
      return "blocked";
  }
  return "unknown";
}

SimResult noPathResult(const std::string& message, double planning_time_ms) {
  SimResult r;
  r.status = SimStatus::NoPath;
  r.message = message;
  r.planning_time_ms = planning_time_ms;
  return r;
}

namespace {

// Nothing to drive: reached when the machine already stands on the target (a zero-length
// plan), otherwise there was no plan.
SimResult nothingToDrive(const SimulationProblem& problem, const SimulationConfig& config,
                         SimResult r) {
  r.final_position_error_m = (problem.start.position() - problem.goal.position()).norm();
  r.final_heading_error_deg =
      rad2deg(std::abs(normalizeAngle(problem.start.yaw - problem.goal.yaw)));
  const bool there = r.final_position_error_m <= problem.controller.goal_position_tolerance &&
                     r.final_heading_error_deg <= problem.controller.goal_heading_tolerance_deg;
  r.status = there ? SimStatus::Reached : SimStatus::NoPath;
  r.message = there ? "the start is the target: nothing to drive" : "empty trajectory";
  r.min_clearance_m = problem.checker
                          ? problem.checker->clearance(problem.start, config.clearance_cap)
                          : config.clearance_cap;
  return r;
}

// The lateral error of the TRUE rear axle against the segment the follower drives (its
// trajectory: the plan and any re-approach it appended), into the tally while the machine moves.
struct TrueTracking {
  int seg_index = -1;
  double u_true = 0.0;
  void update(const PathFollower& follower, int segment, const VehicleState& s,
              const ControllerConfig& controller, detail::RunTally& tally, SimResult& r) {
    const auto& seg = follower.trajectory().segments()[static_cast<std::size_t>(segment)];
    if (segment != seg_index) {
      seg_index = segment;
      u_true = seg.curve
                   .closestPointNear(s.pose.position(), seg.curve.uMin(),
                                     controller.closest_point_window)
                   .u;
      ++r.segments_driven;
    }
    const double travel_yaw =
        normalizeAngle(s.pose.yaw + (seg.direction == Gear::Backward ? kPi : 0.0));
    const TrackingErrors te = trackingErrors(seg.curve, s.pose.position(), travel_yaw, u_true,
                                             controller.closest_point_window);
    u_true = te.u;
    if (std::abs(s.speed) > controller.standstill_speed) tally.lateral(te.lateral);
  }
};

// The true footprint's clearance into the tally; true (a collision) once it touches.
bool touched(const FootprintChecker* checker, double t, const Pose2& pose, const VehicleParams& veh,
             double cap, detail::RunTally& tally, SimStatus& status, SimResult& r) {
  if (!checker) return false;
  tally.min_clear = std::min(tally.min_clear, checker->clearance(pose, cap));
  if (tally.min_clear > 0.0) return false;
  status = SimStatus::Collision;
  r.collision = detail::obstacleContact(t, pose, veh, checker->map());
  r.message = detail::collisionMessage(*r.collision);
  return true;
}

void reserveTrace(SimResult& r, std::size_t rows) {
  r.trace.reserve(std::min<std::size_t>(rows, 1'000'000));
  r.estimates.reserve(std::min<std::size_t>(rows, 1'000'000));
}

// A run's result before it starts: the planning time, the machine at the start.
SimResult startResult(const SimulationProblem& problem) {
  SimResult r;
  r.planning_time_ms = problem.planning_time_ms;
  r.final_pose = problem.start;
  r.final_estimate = problem.start;
  return r;
}

}  // namespace

SimResult simulate(const SimulationProblem& problem, const SimulationConfig& config) {
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulate: dt must be > 0");
  SimResult r = startResult(problem);
  const Trajectory& traj = problem.trajectory;
  if (traj.empty()) return nothingToDrive(problem, config, std::move(r));

  const VehicleParams& veh = problem.vehicle;
  VehicleModel model(veh, config.dt);
  model.reset(problem.start, traj.segments().front().direction);
  std::shared_ptr<const FootprintChecker> checker = problem.checker;
  if (!checker && problem.map) checker = std::make_shared<FootprintChecker>(*problem.map, veh);
  // The follower knows the site map (as the machine does): the uncertainty rule and the
  // arrival corrections check against it.
  PathFollower follower(traj, veh, problem.controller, checker);
  std::unique_ptr<Localizer> localizer =
      makeLocalizer(config.localization, config.sensors, config.ekf);
  localizer->reset(0.0, problem.start);
  std::unique_ptr<SensorSimulator> sensors = detail::makeSensors(config);

  const double rate = problem.controller.rate_hz > 0.0 ? problem.controller.rate_hz : 20.0;
  const long steps_per_tick = std::max(1L, std::lround(1.0 / (rate * config.dt)));
  const double tick_dt = static_cast<double>(steps_per_tick) * config.dt;
  const long max_steps = static_cast<long>(std::ceil(config.max_time / config.dt));
  if (config.record_trace)
    reserveTrace(r, static_cast<std::size_t>(max_steps / steps_per_tick + 2));

  detail::RunTally tally;
  tally.min_clear = config.clearance_cap;
  TrueTracking truth;
  VehicleCommand vcmd;
  SimStatus status = SimStatus::Timeout;
  bool done = false;
  long k = 0;
  for (; k <= max_steps; ++k) {
    const double t = static_cast<double>(k) * config.dt;
    const VehicleState& s = model.state();
    detail::sense(t, s, veh.wheelbase, sensors.get(), *localizer);
    if (k % steps_per_tick == 0) {
      const Estimate est = localizer->estimate(t);
      // The speed the follower reads is the localizer's: the measured wheel odometry (with its
      // noise) in the noisy modes, the true speed only with exact localization.
      const Command c = follower.step(est, est.speed, k == 0 ? 0.0 : tick_dt);
      vcmd.speed = c.speed;
      vcmd.steering = c.steering;
      if (config.record_trace) {
        r.trace.push_back({t, s.pose.x, s.pose.y, s.pose.yaw, s.speed, s.steering});
        r.estimates.push_back(est.pose);
        r.estimate_covariances.push_back(est.covariance);
      }
      truth.update(follower, c.segment, s, problem.controller, tally, r);
      done = touched(checker.get(), t, s.pose, veh, config.clearance_cap, tally, status, r);
      if (sensors) detail::RunTally::consistency(est, s.pose, r);
      if (!done && isFinal(c.status)) {
        status = detail::simStatusOf(c.status);
        r.abort_reason = c.abort_reason;
        r.message = detail::messageOf(status, c.abort_reason);
        done = true;
      }
      if (done) {
        r.final_estimate = est.pose;
        break;
      }
    }
    if (k == max_steps) break;
    model.step(vcmd);
  }
  if (!done) {
    r.message = "time limit reached";
    r.final_estimate = localizer->estimate(static_cast<double>(k) * config.dt).pose;
  }

  tally.finish(r, status, model.state(), problem.goal, static_cast<double>(k) * config.dt);
  r.corrections = follower.corrections();
  r.uncertain_wait_s = follower.uncertainWaitTime();
  if (sensors && config.record_gps) r.gps_fixes = sensors->gpsFixes();
  if (r.message.empty()) r.message = toString(status);
  return r;
}

}  // namespace sitenav
