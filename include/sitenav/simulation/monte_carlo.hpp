#pragma once
/// \file Monte Carlo over seeded closed-loop runs (`sitenav simulate --runs N`): run i uses the
/// seed mixSeed(base seed, i), runs are spread over T threads through a work queue and collected by
/// index, so the result is identical whatever T.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "sitenav/simulation/navigation_sim.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav {

/// Called after each finished run with (finished, total); calls are serialised but may come
/// from any worker thread.
using MonteCarloProgress = std::function<void(int done, int total)>;

struct MonteCarloConfig {
  int runs = 100;               ///< number of seeded runs (>= 1)
  std::uint64_t seed = 1;       ///< base seed; run i uses mixSeed(seed, i)
  int threads = 0;              ///< worker threads; 0 = std::thread::hardware_concurrency()
  MonteCarloProgress progress;  ///< optional
  /// > 0: keep each run's trace, thinned to rows at least this far apart [m] (and the last row),
  /// e.g. to draw every driven path; 0: no traces (a long drive's full traces are MBs per run).
  double trace_spacing_m = 0.0;
};

/// p50 / p95 / max of one quantity over the runs (linear interpolation between order
/// statistics, as numpy's default percentile).
struct Percentiles {
  double p50 = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

struct MonteCarloSummary {
  int runs = 0;
  int reached = 0;                      ///< runs with status reached
  double success_rate = 0.0;            ///< reached / runs
  Percentiles final_position_error_m;   ///< [m] true rear axle to the goal
  Percentiles final_heading_error_deg;  ///< [deg]
  Percentiles rms_lateral_error_m;      ///< [m] per-run RMS lateral error over the runs
  Percentiles max_lateral_error_m;      ///< [m] per-run maximum over the runs
  double min_clearance_m = 0.0;         ///< [m] smallest clearance of any run
  double min_clearance_p05_m = 0.0;     ///< [m] 5th percentile of the per-run minimum clearance
  int contacts = 0;                     ///< runs whose clearance fell to <= 0 (contact)
  long consistency_samples = 0;         ///< SimResult::consistency_* summed over the runs
  long consistency_inside = 0;
  std::array<int, 8> status_counts{};  ///< indexed by SimStatus
  double mean_duration_s = 0.0;        ///< [s] simulated time per run
};

struct MonteCarloResult {
  std::vector<std::uint64_t> seeds;  ///< seed of run i
  std::vector<SimResult> runs;       ///< by run index (traces as configured, normally off)
  MonteCarloSummary summary;
  double wall_time_s = 0.0;  ///< [s] elapsed, all threads
  int threads_used = 0;
};

/// Runs `run(i)` for i = 0..n-1 on `threads` workers (work queue, results by index) and
/// reports progress. An exception of a run is rethrown (the lowest index) after all workers end.
std::vector<SimResult> runParallel(int n, int threads, const std::function<SimResult(int)>& run,
                                   const MonteCarloProgress& progress = {});

/// The summary of a set of runs.
MonteCarloSummary summarize(const std::vector<SimResult>& runs);
/// Percentiles of a sample (empty sample -> zeros).
Percentiles percentiles(std::vector<double> values);

/// N seeded runs of one problem: `base` with seed = mixSeed(mc.seed, i); traces as
/// `mc.trace_spacing_m` says.
/// \throws std::invalid_argument for runs < 1 or threads < 0.
MonteCarloResult runMonteCarlo(const SimulationProblem& problem, const SimulationConfig& base,
                               const MonteCarloConfig& mc);
/// The same on a changing site (simulateNavigation per run).
MonteCarloResult runMonteCarlo(const NavigationProblem& problem, const SimulationConfig& base,
                               const MonteCarloConfig& mc);

}  // namespace sitenav
