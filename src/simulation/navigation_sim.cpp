#include "sitenav/simulation/navigation_sim.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "closed_loop.hpp"
#include "run_tally.hpp"

namespace sitenav {

namespace {

SimStatus statusOf(const Navigator& nav) {
  if (nav.state() == NavState::Reached) return SimStatus::Reached;
  if (nav.state() == NavState::Blocked) return SimStatus::Blocked;
  return detail::simStatusOf(nav.followerStatus());
}

/// The Navigator (simulateNavigation): plans at t = 0 from the start, then follows, monitors,
/// replans and yields on what the machine learns.
class NavigatorDriver final : public detail::ClosedLoopDriver {
 public:
  explicit NavigatorDriver(const NavigationProblem& problem)
      : problem_(problem),
        nav_(*problem.map, problem.vehicle, problem.planner, problem.trajectory, problem.controller,
             problem.navigator) {
    const PlanResult& first = nav_.setGoal(problem.goal, problem.start, 0.0);
    planning_time_ms_ = first.stats.planning_time_ms;
    gear_ = first && !first.trajectory.empty() ? first.trajectory.segments().front().direction
                                               : Gear::Forward;
  }

  const Pose2& goal() const override { return problem_.goal; }
  const ControllerConfig& controller() const override { return problem_.controller; }
  Gear startGear() const override { return gear_; }
  VehicleCommand tick(const NavigatorInput& in) override {
    const NavigatorOutput out = nav_.step(in);
    state_ = out.state;
    return VehicleCommand{out.command.speed, out.command.steering};
  }
  // The segment the navigator's follower drives; the lateral error restarts with every plan.
  detail::DrivenSegment driving() const override {
    const PathFollower* f = nav_.follower();
    if (!f || f->trajectory().empty()) return {};
    const auto& segments = f->trajectory().segments();
    return {&segments[static_cast<std::size_t>(f->segment())], nav_.plans().size(), f->segment()};
  }
  std::optional<detail::DriverEnding> ending() const override {
    if (!isFinal(state_)) return std::nullopt;
    const SimStatus status = statusOf(nav_);
    return detail::DriverEnding{
        status, status == SimStatus::Blocked ? AbortReason::None : nav_.abortReason()};
  }
  void trace(double t, SimResult& r) const override {
    if (r.nav_states.empty() || r.nav_states.back().second != toString(state_))
      r.nav_states.emplace_back(t, toString(state_));
  }
  void finish(SimResult& r) const override;

 private:
  void finishMovers(SimResult& r) const;

  const NavigationProblem& problem_;
  Navigator nav_;
  double planning_time_ms_ = 0.0;
  Gear gear_ = Gear::Forward;
  NavState state_ = NavState::Planning;  // after the last tick
};

void NavigatorDriver::finish(SimResult& r) const {
  r.planning_time_ms = planning_time_ms_;
  r.corrections = nav_.corrections() + (nav_.follower() ? nav_.follower()->corrections() : 0);
  r.uncertain_wait_s = nav_.uncertainWaitTime();
  r.segments_driven = 0;  // the plans' segments, not those the lateral error restarted on
  for (const Trajectory& p : nav_.plans())
    r.segments_driven += static_cast<int>(p.segments().size());
  r.plans = nav_.plans();
  r.replan_records = nav_.replans();
  if (!r.replan_records.empty())
    r.replan_records.erase(r.replan_records.begin());  // the first plan
  r.replans = static_cast<int>(r.replan_records.size());
  finishMovers(r);
  r.events_seen = nav_.eventsSeen();
  // Never had a plan: the static semantics (no_path) unless it timed out waiting.
  if (nav_.plans().empty() && r.status != SimStatus::Collision && r.status != SimStatus::Blocked &&
      r.status != SimStatus::Timeout)
    r.status = SimStatus::NoPath;
}

/// The result's holds for movers and what blocked the machine.
void NavigatorDriver::finishMovers(SimResult& r) const {
  r.wait_s = nav_.waitTime();
  r.yield_records = nav_.yields();
  r.avoided_stretches = nav_.avoidedStretches();
  r.blocked_by_mover = r.status == SimStatus::Blocked ? nav_.blockedBy() : -1;
  if (r.blocked_by_mover >= 0)
    r.message = "blocked: mover " + std::to_string(r.blocked_by_mover) + " left no safe gap for " +
                detail::seconds(nav_.blockedWait());
}

}  // namespace

SimResult simulateNavigation(const NavigationProblem& problem, const SimulationConfig& config) {
  if (!problem.map) throw std::invalid_argument("simulateNavigation: no map");
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulateNavigation: dt must be > 0");
  NavigatorDriver driver(problem);
  detail::ClosedLoopWorld world(problem.vehicle, problem.start,
                                std::make_shared<const FootprintChecker>(
                                    *problem.map, problem.vehicle, problem.navigator.field_cap_m),
                                problem.dynamics);
  return detail::runClosedLoop(world, driver, config);
}

}  // namespace sitenav
