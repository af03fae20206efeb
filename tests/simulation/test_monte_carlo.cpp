// Monte Carlo: seeds per run, identical results whatever the thread count, summary
// statistics, progress reports and rejected arguments. Kept small (a 15 m drive).
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <set>

#include "sitenav/io/monte_carlo_json.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/sensor_sim.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {
namespace {

SimulationProblem straightDrive(const GridMap& map) {
  SimulationProblem p;
  p.map = &map;
  p.start = Pose2{10.0, 20.0, 0.0};
  p.goal = Pose2{25.0, 20.0, 0.0};
  PathSegment seg;
  seg.direction = Gear::Forward;
  seg.waypoints = {p.start, p.goal};
  p.trajectory = interpolatePath({seg});
  return p;
}

SimulationConfig noisy() {
  SimulationConfig c;
  c.localization = LocalizationMode::Ekf;
  c.sensors.gps_sigma_m = 1.0;
  c.max_time = 120.0;
  return c;
}

bool sameRun(const SimResult& a, const SimResult& b) {
  return a.status == b.status && a.final_position_error_m == b.final_position_error_m &&
         a.final_heading_error_deg == b.final_heading_error_deg &&
         a.rms_lateral_error_m == b.rms_lateral_error_m &&
         a.max_lateral_error_m == b.max_lateral_error_m && a.min_clearance_m == b.min_clearance_m &&
         a.duration_s == b.duration_s && a.distance_m == b.distance_m &&
         a.final_estimate.x == b.final_estimate.x && a.final_estimate.y == b.final_estimate.y;
}

TEST(MonteCarlo, SameResultWithOneAndTwoThreads) {
  const GridMap map(40, 40, 1.0);
  const SimulationProblem p = straightDrive(map);
  MonteCarloConfig mc;
  mc.runs = 6;
  mc.seed = 17;
  mc.threads = 1;
  const MonteCarloResult one = runMonteCarlo(p, noisy(), mc);
  mc.threads = 2;
  const MonteCarloResult two = runMonteCarlo(p, noisy(), mc);
  ASSERT_EQ(one.runs.size(), 6u);
  ASSERT_EQ(two.runs.size(), 6u);
  EXPECT_EQ(two.threads_used, 2);
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_TRUE(sameRun(one.runs[i], two.runs[i])) << "run " << i;
    EXPECT_EQ(one.seeds[i], mixSeed(17, i));
    EXPECT_TRUE(one.runs[i].trace.empty());  // traces off for Monte Carlo
  }
  EXPECT_EQ(io::monteCarloJson(one, 17)["runs"], io::monteCarloJson(two, 17)["runs"]);
  EXPECT_EQ(io::summaryJson(one.summary), io::summaryJson(two.summary));
  // Different seeds give different noise, hence different runs.
  std::set<double> finals;
  for (const auto& r : one.runs) finals.insert(r.final_estimate.x);
  EXPECT_EQ(finals.size(), one.runs.size());
  // A run of the set equals a single simulate() with its seed.
  SimulationConfig c = noisy();
  c.seed = one.seeds[3];
  c.record_trace = false;
  EXPECT_TRUE(sameRun(simulate(p, c), one.runs[3]));
}

TEST(MonteCarlo, ProgressCountsEveryRun) {
  const GridMap map(40, 40, 1.0);
  const SimulationProblem p = straightDrive(map);
  MonteCarloConfig mc;
  mc.runs = 4;
  mc.threads = 2;
  std::vector<int> seen;
  int total_seen = 0;
  mc.progress = [&](int done, int total) {  // serialised by the runner
    seen.push_back(done);
    total_seen = total;
  };
  SimulationConfig c;  // exact: fast
  runMonteCarlo(p, c, mc);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(total_seen, 4);
}

TEST(MonteCarlo, RejectsBadArguments) {
  const GridMap map(40, 40, 1.0);
  const SimulationProblem p = straightDrive(map);
  MonteCarloConfig mc;
  mc.runs = 0;
  EXPECT_THROW(runMonteCarlo(p, SimulationConfig{}, mc), std::invalid_argument);
  mc.runs = 2;
  mc.threads = -1;
  EXPECT_THROW(runMonteCarlo(p, SimulationConfig{}, mc), std::invalid_argument);
  // A bad noise parameter in a noisy mode is a programmer error below the loaders.
  SimulationConfig c = noisy();
  c.sensors.gps_rate_hz = 0.0;
  mc.threads = 2;
  EXPECT_THROW(runMonteCarlo(p, c, mc), std::invalid_argument);
}

TEST(MonteCarlo, RunParallelRethrowsAndKeepsOrder) {
  const auto r = runParallel(20, 2, [](int i) {
    SimResult s;
    s.duration_s = i;
    return s;
  });
  for (int i = 0; i < 20; ++i) EXPECT_EQ(r[static_cast<std::size_t>(i)].duration_s, i);
  EXPECT_THROW(runParallel(5, 2,
                           [](int i) -> SimResult {
                             if (i == 3) throw std::runtime_error("boom");
                             return {};
                           }),
               std::runtime_error);
  EXPECT_TRUE(runParallel(0, 2, [](int) { return SimResult{}; }).empty());
}

TEST(MonteCarloSummary, PercentilesAndCounts) {
  const Percentiles p = percentiles({5, 1, 4, 2, 3});
  EXPECT_DOUBLE_EQ(p.p50, 3.0);
  EXPECT_DOUBLE_EQ(p.p95, 4.8);  // linear between the 4th and 5th order statistic
  EXPECT_DOUBLE_EQ(p.max, 5.0);
  const Percentiles e = percentiles({});
  EXPECT_EQ(e.max, 0.0);

  std::vector<SimResult> runs(4);
  runs[0].status = SimStatus::Reached;
  runs[0].final_position_error_m = 0.1;
  runs[0].min_clearance_m = 2.0;
  runs[1].status = SimStatus::Reached;
  runs[1].final_position_error_m = 0.3;
  runs[1].min_clearance_m = 1.0;
  runs[2].status = SimStatus::StoppedShort;
  runs[2].final_position_error_m = 0.9;
  runs[2].min_clearance_m = 0.5;
  runs[3].status = SimStatus::Collision;
  runs[3].final_position_error_m = 2.0;
  runs[3].min_clearance_m = 0.0;
  runs[3].rms_lateral_error_m = 0.7;
  const MonteCarloSummary s = summarize(runs);
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.reached, 2);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_EQ(s.contacts, 1);
  EXPECT_DOUBLE_EQ(s.min_clearance_m, 0.0);
  EXPECT_DOUBLE_EQ(s.final_position_error_m.p50, 0.6);
  EXPECT_DOUBLE_EQ(s.final_position_error_m.max, 2.0);
  EXPECT_DOUBLE_EQ(s.rms_lateral_error_m.max, 0.7);
  EXPECT_EQ(s.status_counts[static_cast<std::size_t>(SimStatus::Collision)], 1);
  EXPECT_EQ(s.status_counts[static_cast<std::size_t>(SimStatus::StoppedShort)], 1);
  const auto j = io::summaryJson(s);
  EXPECT_EQ(j["success_rate"], 0.5);
  EXPECT_EQ(j["final_position_error_m"]["max"], 2.0);
  EXPECT_EQ(j["status_counts"]["collision"], 1);
  EXPECT_EQ(j["contacts"], 1);
}

}  // namespace
}  // namespace sitenav
