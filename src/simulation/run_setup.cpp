#include "sitenav/simulation/run_setup.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sitenav/planning/route_planner.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {

double routeClearance(const RunSettings& sc) {
  const ControllerConfig& c = sc.controller;
  if (sc.simulation.localization == LocalizationMode::Exact || !(c.uncertainty_k > 0.0)) return 0.0;
  const SensorConfig& s = sc.simulation.sensors;
  const GnssQualityNoise n = s.gnssNoise(s.gnss.enabled ? s.gnss.nominal : GnssQuality::Single);
  // A correlated error does not average away; white fixes do, over the hold at the segment
  // start (ControllerConfig::uncertainty_start_hold_s): sigma / sqrt(the fixes of that hold).
  const double fixes = std::max(1.0, s.gps_rate_hz * c.uncertainty_start_hold_s);
  const double sigma = n.correlation_time_s > 0.0 ? n.sigma_m : n.sigma_m / std::sqrt(fixes);
  const double r = sc.vehicle.footprintRadius();
  return c.uncertainty_k * (sigma + r * deg2rad(s.imu_yaw_sigma_deg)) + c.uncertainty_clearance_m;
}

namespace {

// The navigation problem of a changing site: the Navigator plans from the start itself, with
// at least the route clearance of the uncertainty rule.
std::shared_ptr<const NavigationProblem> navigationProblem(const RunSettings& sc,
                                                           const PreparedRun& out) {
  auto nav = std::make_shared<NavigationProblem>();
  nav->map = std::make_shared<const GridMap>(out.planning_map->original());
  nav->start = sc.start;
  nav->goal = sc.goal;
  nav->vehicle = sc.vehicle;
  nav->planner = sc.planner;
  nav->trajectory = sc.trajectory;
  nav->controller = sc.controller;
  nav->navigator = sc.navigation;
  nav->navigator.route_clearance_m =
      std::max(nav->navigator.route_clearance_m, out.uncertainty_clearance_m);
  nav->dynamics = sc.dynamics;
  return nav;
}

}  // namespace

PreparedRun prepareRun(const RunSettings& sc, GridMap map) {
  PreparedRun out;
  out.planning_map = std::make_shared<const PlanningMap>(std::move(map), sc.vehicle, sc.planner);
  // The planner uses the uncertainty too: first a route whose footprint keeps the clearance the
  // follower will need (k sigma of a correlated receiver error does not average away), on a map
  // grown by it; the ordinary route when there is none (the follower then waits where it does
  // not fit, or stops uncertain).
  const double wide = routeClearance(sc);
  const RoutePlanner route(out.planning_map, sc.planner, sc.trajectory, wide);
  if (wide > route.ordinary().requiredClearance()) out.uncertainty_clearance_m = wide;
  out.plan = route.plan(sc.start, sc.goal).result;
  SimulationProblem& p = out.problem;
  p.checker = route.ordinary().checkerPtr();
  p.trajectory = out.plan.trajectory;
  p.start = sc.start;
  p.goal = sc.goal;
  p.vehicle = sc.vehicle;
  p.controller = sc.controller;
  p.planning_time_ms = out.plan.stats.planning_time_ms;
  if (!sc.dynamics.empty()) out.navigation = navigationProblem(sc, out);
  return out;
}

SimResult driveRun(const RunSettings& sc, const PreparedRun& prepared, bool record_gps) {
  SimulationConfig cfg = sc.simulation;
  cfg.record_trace = true;
  cfg.record_gps = record_gps;
  // A changing site: the navigator plans, monitors and replans (no plan now may come later).
  if (prepared.navigation) return simulateNavigation(*prepared.navigation, cfg);
  const PlanResult& plan = prepared.plan;
  if (!plan) {
    SimResult r = noPathResult(std::string(toString(plan.status)) + ": " + plan.message,
                               plan.stats.planning_time_ms);
    r.final_pose = sc.start;
    r.final_position_error_m = (sc.start.position() - sc.goal.position()).norm();
    r.final_heading_error_deg = rad2deg(std::abs(normalizeAngle(sc.start.yaw - sc.goal.yaw)));
    return r;
  }
  return simulate(prepared.problem, cfg);
}

MonteCarloResult driveRuns(const RunSettings& sc, const PreparedRun& prepared,
                           const MonteCarloConfig& mc) {
  SimulationConfig base = sc.simulation;
  base.record_trace = false;
  if (prepared.navigation) return runMonteCarlo(*prepared.navigation, base, mc);
  if (!prepared.plan) throw std::invalid_argument("driveRuns: the run's plan failed");
  return runMonteCarlo(prepared.problem, base, mc);
}

}  // namespace sitenav
