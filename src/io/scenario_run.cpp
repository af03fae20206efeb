#include "sitenav/io/scenario_run.hpp"

#include <cmath>
#include <stdexcept>

namespace sitenav::io {

SimResult driveScenario(const Scenario& sc, const PreparedScenario& prepared, bool record_gps) {
  const PlanResult& plan = prepared.plan;
  if (prepared.navigation) {
    // A changing site: the navigator plans, monitors and replans (no plan now may come later).
    SimulationConfig cfg = sc.simulation;
    cfg.record_trace = true;
    cfg.record_gps = record_gps;
    return simulateNavigation(*prepared.navigation, cfg);
  }
  if (!plan) {
    SimResult r = noPathResult(std::string(toString(plan.status)) + ": " + plan.message,
                               plan.stats.planning_time_ms);
    r.final_pose = sc.start;
    r.final_position_error_m = (sc.start.position() - sc.goal.position()).norm();
    r.final_heading_error_deg = rad2deg(std::abs(normalizeAngle(sc.start.yaw - sc.goal.yaw)));
    return r;
  }
  SimulationConfig cfg = sc.simulation;
  cfg.record_trace = true;
  cfg.record_gps = record_gps;
  return simulate(prepared.problem, cfg);
}

MonteCarloResult driveScenarioRuns(const Scenario& sc, const PreparedScenario& prepared,
                                   const MonteCarloConfig& mc) {
  SimulationConfig base = sc.simulation;
  base.record_trace = false;
  if (prepared.navigation) return runMonteCarlo(*prepared.navigation, base, mc);
  if (!prepared.plan) throw std::invalid_argument("driveScenarioRuns: the scenario's plan failed");
  return runMonteCarlo(prepared.problem, base, mc);
}

}  // namespace sitenav::io
