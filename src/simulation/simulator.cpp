#include "sitenav/simulation/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "closed_loop.hpp"
#include "run_tally.hpp"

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
SimResult nothingToDrive(const SimulationProblem& problem, const SimulationConfig& config) {
  SimResult r;
  r.planning_time_ms = problem.planning_time_ms;
  r.final_pose = problem.start;
  r.final_estimate = problem.start;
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

// The follower of a fixed plan (simulate): it knows the site map (as the machine does), the
// uncertainty rule and the arrival corrections check against it.
class FollowerDriver final : public detail::ClosedLoopDriver {
 public:
  FollowerDriver(const SimulationProblem& problem, std::shared_ptr<const FootprintChecker> checker)
      : problem_(problem),
        follower_(problem.trajectory, problem.vehicle, problem.controller, std::move(checker)) {}

  const Pose2& goal() const override { return problem_.goal; }
  const ControllerConfig& controller() const override { return problem_.controller; }
  Gear startGear() const override { return problem_.trajectory.segments().front().direction; }
  VehicleCommand tick(const NavigatorInput& in) override {
    command_ = follower_.step(in.estimate, in.measured_speed, in.dt);
    return VehicleCommand{command_.speed, command_.steering};
  }
  // The segment of the command (of the follower's trajectory: the plan and any re-approach).
  detail::DrivenSegment driving() const override {
    const auto& segments = follower_.trajectory().segments();
    return {&segments[static_cast<std::size_t>(command_.segment)], 0, command_.segment};
  }
  std::optional<detail::DriverEnding> ending() const override {
    if (!isFinal(command_.status)) return std::nullopt;
    return detail::DriverEnding{detail::simStatusOf(command_.status), command_.abort_reason};
  }
  void finish(SimResult& r) const override {
    r.planning_time_ms = problem_.planning_time_ms;
    r.corrections = follower_.corrections();
    r.uncertain_wait_s = follower_.uncertainWaitTime();
  }

 private:
  const SimulationProblem& problem_;
  PathFollower follower_;
  Command command_;
};

}  // namespace

SimResult simulate(const SimulationProblem& problem, const SimulationConfig& config) {
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulate: dt must be > 0");
  if (problem.trajectory.empty()) return nothingToDrive(problem, config);
  std::shared_ptr<const FootprintChecker> checker = problem.checker;
  if (!checker && problem.map)
    checker = std::make_shared<FootprintChecker>(*problem.map, problem.vehicle);
  detail::ClosedLoopWorld world(problem.vehicle, problem.start, checker);
  FollowerDriver driver(problem, std::move(checker));
  return detail::runClosedLoop(world, driver, config);
}

}  // namespace sitenav
