#pragma once
/// \file Driving a prepared scenario as `sitenav simulate` does, for every front end (the CLI
/// and the Python module): one run with its trace, or seeded Monte Carlo runs.
#include <string>

#include "sitenav/io/scenario_io.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::io {

/// One closed-loop run with its trace. When planning failed, the no_path result: nothing
/// driven, the final pose is the start and the final errors are measured from it.
/// `record_gps` keeps the GPS fixes (for a picture).
SimResult driveScenario(const Scenario& scenario, const PreparedScenario& prepared,
                        bool record_gps = false);

/// `mc.runs` seeded runs of a prepared scenario whose plan succeeded, without their full traces
/// (`mc.trace_spacing_m` as given). \throws std::invalid_argument when the plan failed.
MonteCarloResult driveScenarioRuns(const Scenario& scenario, const PreparedScenario& prepared,
                                   const MonteCarloConfig& mc);

}  // namespace sitenav::io
