// Localization micro-benchmarks (EKF predict / corrections, sensor step) and, once the
// closed-loop simulator exists, the 100-run Monte Carlo of the Fig. 12b long drive.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "sitenav/io/map_io.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/localization/ekf.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

namespace sitenav {
namespace {

void BM_EkfPredict(benchmark::State& state) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  ekf.onOdometry(0.0, 1.2, 0.05);
  for (auto _ : state) {
    ekf.predict(0.02);
    benchmark::DoNotOptimize(ekf.state());
  }
}
BENCHMARK(BM_EkfPredict);

/// One odometry sample: predict to its time and hold the new input (what the simulator does
/// 50 times a second).
void BM_EkfOdometryStep(benchmark::State& state) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  double t = 0.0;
  for (auto _ : state) {
    t += 0.02;
    ekf.onOdometry(t, 1.2, 0.05);
    benchmark::DoNotOptimize(ekf.state());
  }
}
BENCHMARK(BM_EkfOdometryStep);

void BM_EkfGpsUpdate(benchmark::State& state) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  NormalStream n(1);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-6;
    ekf.onGps(t, Vec2(n(), n()));
    benchmark::DoNotOptimize(ekf.state());
  }
}
BENCHMARK(BM_EkfGpsUpdate);

void BM_EkfYawUpdate(benchmark::State& state) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  NormalStream n(2);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-6;
    ekf.onImuYaw(t, 0.004 * n());
    benchmark::DoNotOptimize(ekf.state());
  }
}
BENCHMARK(BM_EkfYawUpdate);

void BM_EkfEstimate(benchmark::State& state) {
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  ekf.onOdometry(0.0, 1.2, 0.05);
  for (auto _ : state) benchmark::DoNotOptimize(ekf.estimate(0.01));
}
BENCHMARK(BM_EkfEstimate);

/// One simulator step (0.01 s) of all sensors into the EKF: odometry + IMU every other step,
/// GPS every tenth.
void BM_SensorsIntoEkfPerStep(benchmark::State& state) {
  SensorSimulator sensors(SensorConfig{}, 5);
  EkfLocalizer ekf(EkfNoise{});
  ekf.reset(0.0, Pose2{});
  std::int64_t k = 0;
  Pose2 truth;
  for (auto _ : state) {
    const double t = 0.01 * static_cast<double>(k++);
    truth.x = t;
    sensors.update(t, truth, 1.0, 0.0, ekf);
  }
  benchmark::DoNotOptimize(ekf.state());
}
BENCHMARK(BM_SensorsIntoEkfPerStep);

/// 100 seeded runs of the Fig. 12b long drive (168 m, about 130 s simulated each) with the
/// scenario's localization (range(0): 0 = Fig. 18 ekf 5 m, 1 = Fig. 18 simple 5 m) on 2
/// threads; planning once, outside the timing.
void BM_MonteCarloLongDrive100(benchmark::State& state) {
  const std::string name = state.range(0) == 0 ? "fig18_passages_gps5_ekf" : "fig18_passages_gps5";
  const io::Scenario sc =
      io::loadScenario(std::string(SITENAV_SOURCE_DIR) + "/scenarios/paper/" + name + ".yaml");
  const PreparedRun prepared = io::prepareScenario(sc);
  if (!prepared.plan) {
    state.SkipWithError("planning failed");
    return;
  }
  const SimulationProblem& problem = prepared.problem;
  MonteCarloConfig mc;
  mc.runs = 100;
  mc.threads = 2;
  for (auto _ : state) {
    const MonteCarloResult r = runMonteCarlo(problem, sc.simulation, mc);
    benchmark::DoNotOptimize(r.summary.reached);
  }
  state.SetLabel(name);
}
BENCHMARK(BM_MonteCarloLongDrive100)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace sitenav

BENCHMARK_MAIN();
