#include "sitenav/simulation/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "sitenav/core/parallel.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

namespace sitenav {

std::vector<SimResult> runParallel(int n, int threads, const std::function<SimResult(int)>& run,
                                   const MonteCarloProgress& progress) {
  if (n < 0) throw std::invalid_argument("runParallel: negative run count");
  std::vector<SimResult> results(static_cast<std::size_t>(n));
  std::mutex progress_mutex;
  int done = 0;
  parallelFor(n, threads, [&](int i) {
    results[static_cast<std::size_t>(i)] = run(i);
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(++done, n);
    }
  });
  return results;
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  p.p50 = at(0.5);
  p.p95 = at(0.95);
  p.max = v.back();
  return p;
}

MonteCarloSummary summarize(const std::vector<SimResult>& runs) {
  MonteCarloSummary s;
  s.runs = static_cast<int>(runs.size());
  if (runs.empty()) return s;
  std::vector<double> pos, head, rms, maxlat, clear;
  double duration = 0.0;
  for (const SimResult& r : runs) {
    ++s.status_counts[static_cast<std::size_t>(r.status)];
    if (r.status == SimStatus::Reached) ++s.reached;
    if (r.min_clearance_m <= 0.0) ++s.contacts;
    s.consistency_samples += r.consistency_samples;
    s.consistency_inside += r.consistency_inside;
    pos.push_back(r.final_position_error_m);
    head.push_back(r.final_heading_error_deg);
    rms.push_back(r.rms_lateral_error_m);
    maxlat.push_back(r.max_lateral_error_m);
    clear.push_back(r.min_clearance_m);
    duration += r.duration_s;
  }
  s.success_rate = static_cast<double>(s.reached) / static_cast<double>(s.runs);
  s.final_position_error_m = percentiles(pos);
  s.final_heading_error_deg = percentiles(head);
  s.rms_lateral_error_m = percentiles(rms);
  s.max_lateral_error_m = percentiles(maxlat);
  s.min_clearance_m = *std::min_element(clear.begin(), clear.end());
  {
    // 5th percentile of the clearance = minus the 95th of the negated values
    for (double& c : clear) c = -c;
    s.min_clearance_p05_m = -percentiles(clear).p95;
  }
  s.mean_duration_s = duration / static_cast<double>(s.runs);
  return s;
}

namespace {

// Keeps the rows at least `spacing` [m] from the last kept one, and the last row.
void thinTrace(SimResult& r, double spacing) {
  r.estimates.clear();
  r.estimates.shrink_to_fit();
  r.estimate_covariances.clear();
  r.estimate_covariances.shrink_to_fit();
  if (r.trace.size() < 3) return;
  std::vector<TraceRow> kept{r.trace.front()};
  const double s2 = spacing * spacing;
  for (std::size_t i = 1; i + 1 < r.trace.size(); ++i) {
    const TraceRow& a = kept.back();
    const TraceRow& b = r.trace[i];
    if ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) >= s2) kept.push_back(b);
  }
  kept.push_back(r.trace.back());
  r.trace = std::move(kept);
}

}  // namespace

namespace {
template <class Simulate>
MonteCarloResult runSeeded(const Simulate& simulate_one, const SimulationConfig& base,
                           const MonteCarloConfig& mc) {
  if (mc.runs < 1) throw std::invalid_argument("runMonteCarlo: runs must be >= 1");
  if (mc.threads < 0) throw std::invalid_argument("runMonteCarlo: threads must be >= 0");
  const int threads = workerThreads(mc.threads);
  MonteCarloResult out;
  out.seeds.resize(static_cast<std::size_t>(mc.runs));
  for (int i = 0; i < mc.runs; ++i)
    out.seeds[static_cast<std::size_t>(i)] = mixSeed(mc.seed, static_cast<std::uint64_t>(i));
  const auto t0 = std::chrono::steady_clock::now();
  out.runs = runParallel(
      mc.runs, threads,
      [&](int i) {
        SimulationConfig c = base;  // per run: only the seed differs
        c.seed = out.seeds[static_cast<std::size_t>(i)];
        c.record_trace = mc.trace_spacing_m > 0.0;
        c.record_gps = false;
        SimResult r = simulate_one(c);
        if (c.record_trace) thinTrace(r, mc.trace_spacing_m);
        return r;
      },
      mc.progress);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.threads_used = std::max(1, std::min(threads, mc.runs));
  out.summary = summarize(out.runs);
  return out;
}
}  // namespace

MonteCarloResult runMonteCarlo(const SimulationProblem& problem, const SimulationConfig& base,
                               const MonteCarloConfig& mc) {
  return runSeeded([&](const SimulationConfig& c) { return simulate(problem, c); }, base, mc);
}

MonteCarloResult runMonteCarlo(const NavigationProblem& problem, const SimulationConfig& base,
                               const MonteCarloConfig& mc) {
  return runSeeded([&](const SimulationConfig& c) { return simulateNavigation(problem, c); }, base,
                   mc);
}

}  // namespace sitenav
