// The navigator among moving machines (issue 24, docs/NAVIGATION.md "Moving machines"):
//
//   BM_NavigatorCycle/plans_known:K   one Navigator::step() with 20 movers in perception, in
//       closed loop (the vehicle model drives the command, exact localization): a 200 m x 80 m
//       yard crossed by four truck lanes from wall to wall (a shuttling truck on each, two on one)
//       and 15 more machines about the yard (shuttling, parked, driving off); K = 1 publishes
//       their plans. Counters: per-cycle wall time p50 / p99 / max [us] over every cycle of the
//       run (a look of the mover guard every 0.1 s, the other cycles in between), the run's
//       status and its simulated time.
//   BM_ClosedLoopCrossing/plans_known:K   simulateNavigation() on generated crossing yards
//       (navigation/crossing_scenarios.hpp, every family, seeds SITENAV_BENCH_SEEDS, default
//       6001-6005), exact localization: simulated seconds per wall second ("x_real_time").
//
//   build/bench/bin/bench_movers   (make bench)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "sitenav/navigation/crossing_scenarios.hpp"
#include "sitenav/navigation/navigator.hpp"
#include "sitenav/simulation/navigation_sim.hpp"
#include "sitenav/simulation/vehicle_model.hpp"

namespace sitenav {
namespace {

using Clock = std::chrono::steady_clock;

Mover truck(std::vector<Vec2> path, double speed, double start_t, bool loop) {
  Mover m;
  m.length = 8.0;
  m.width = 3.0;
  m.speed = speed;
  m.start_t = start_t;
  m.loop = loop;
  m.path = std::move(path);
  return m;
}

/// The yard: fenced, four lanes from wall to wall at x 50, 90, 130, 160 (two trucks on the one
/// at 90), and 15 machines elsewhere: 20 movers in all.
std::vector<Mover> yardMovers() {
  std::vector<Mover> m;
  for (const double x : {50.0, 90.0, 130.0, 160.0})
    m.push_back(truck({Vec2(x, 3.0), Vec2(x, 77.0)}, 2.0, 0.1 * x, true));
  m.push_back(truck({Vec2(90.0, 77.0), Vec2(90.0, 3.0)}, 1.5, 20.0, true));
  for (int k = 0; k < 15; ++k) {
    const double y = 8.0 + 4.5 * k;
    const bool parked = k % 3 == 0;
    // Along the yard's far ends, clear of the route across its middle.
    const double x0 = k % 2 == 0 ? 5.0 : 175.0;
    m.push_back(truck({Vec2(x0, y), Vec2(x0 + 15.0, y)}, parked ? 1.0 : 1.5, parked ? 1e6 : 2.0 * k,
                      !parked));
  }
  return m;
}

void BM_NavigatorCycle(benchmark::State& state) {
  const bool known = state.range(0) != 0;
  GridMap map(200, 80, 1.0);
  for (int i = 0; i < 200; ++i) map.set(i, 0, true), map.set(i, 79, true);
  for (int j = 0; j < 80; ++j) map.set(0, j, true), map.set(199, j, true);
  std::vector<Mover> movers = yardMovers();
  for (Mover& m : movers) m.plan_known = known;
  std::vector<MoverPath> paths;
  for (const Mover& m : movers) paths.emplace_back(m);
  const VehicleParams thor;
  PlannerConfig pc;
  TrajectoryConfig tc;
  applyVehicleMargins(thor, pc, tc);  // the default planning deadline (1 s)
  std::vector<double> us;
  SimStatus status = SimStatus::Timeout;
  double simulated = 0.0;
  for (auto _ : state) {
    Navigator nav(map, thor, pc, tc, ControllerConfig{});
    const Pose2 start{20.0, 40.0, 0.0}, goal{185.0, 40.0, 0.0};
    nav.setGoal(goal, start, 0.0);
    VehicleModel model(thor, 0.01);
    model.reset(start);
    VehicleCommand cmd;
    us.clear();
    double t = 0.0;
    for (; t < 1200.0 && !isFinal(nav.state()); t += 0.05) {
      NavigatorInput in;
      in.t = t;
      in.dt = t > 0.0 ? 0.05 : 0.0;
      in.estimate.pose = model.state().pose;
      in.estimate.speed = model.state().speed;
      in.estimate.covariance.setZero();
      in.measured_speed = model.state().speed;
      for (std::size_t i = 0; i < paths.size(); ++i) {
        in.movers.push_back(paths[i].at(t));
        in.movers.back().id = static_cast<int>(i);
        if (known) in.movers.back().plan = movers[i];
      }
      const auto t0 = Clock::now();
      const NavigatorOutput out = nav.step(in);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      cmd.speed = out.command.speed;
      cmd.steering = out.command.steering;
      for (int k = 0; k < 5; ++k) model.step(cmd);
    }
    simulated = t;
    status = nav.state() == NavState::Reached ? SimStatus::Reached : SimStatus::Blocked;
  }
  std::sort(us.begin(), us.end());
  auto q = [&](double p) { return us[static_cast<std::size_t>(p * (us.size() - 1))]; };
  state.counters["cycles"] = static_cast<double>(us.size());
  state.counters["p50_us"] = q(0.5);
  state.counters["p99_us"] = q(0.99);
  state.counters["max_us"] = us.back();
  state.counters["simulated_s"] = simulated;
  state.counters["reached"] = status == SimStatus::Reached ? 1.0 : 0.0;
}

void BM_ClosedLoopCrossing(benchmark::State& state) {
  const bool known = state.range(0) != 0;
  unsigned long long first = 6001, last = 6005;
  if (const char* s = std::getenv("SITENAV_BENCH_SEEDS"))
    std::sscanf(s, "%llu-%llu", &first, &last);
  std::vector<NavigationProblem> problems;
  for (const CrossingFamily f :
       {CrossingFamily::Shuttle, CrossingFamily::Pair, CrossingFamily::Corner,
        CrossingFamily::ParkedStart, CrossingFamily::TwoLanes, CrossingFamily::Fast})
    for (unsigned long long seed = first; seed <= last; ++seed) {
      const LiveScenario s = generateCrossingScenario(f, seed);
      if (!s.path_exists) continue;
      NavigationProblem p;
      p.map = std::make_shared<const GridMap>(s.map);
      p.start = s.start;
      p.goal = s.goal;
      applyVehicleMargins(p.vehicle, p.planner, p.trajectory);
      p.planner.time_budget_s = 10.0;
      p.dynamics = s.dynamics;
      for (Mover& m : p.dynamics.movers) m.plan_known = known;
      problems.push_back(std::move(p));
    }
  SimulationConfig c;
  c.max_time = 900.0;
  c.record_trace = false;
  double simulated = 0.0, wall = 0.0;
  for (auto _ : state) {
    for (const NavigationProblem& p : problems) {
      const auto t0 = Clock::now();
      const SimResult r = simulateNavigation(p, c);
      wall += std::chrono::duration<double>(Clock::now() - t0).count();
      simulated += r.duration_s;
    }
  }
  state.counters["runs"] = static_cast<double>(problems.size());
  state.counters["x_real_time"] = simulated / std::max(1e-9, wall);
}

BENCHMARK(BM_NavigatorCycle)
    ->ArgName("plans_known")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_ClosedLoopCrossing)
    ->ArgName("plans_known")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace sitenav

BENCHMARK_MAIN();
