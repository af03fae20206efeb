// Replan latency on a changing 1 km² site (issue 16, docs/NAVIGATION.md "Incremental
// re-preparation"): a pile is dropped on the route ahead of the machine, which stands some way
// before it; the change is absorbed and a new verified plan made from where the machine stands.
//
//   BM_ReplanNavigator/route_clearance_cm:C   the Navigator (C: its wide route, 0 = none): the
//   change absorbed (Planner::withChanges: region
//                         growing, blocks, distance field redone only where the pile reaches),
//                         a detour planned back onto the old plan past the pile, the rest of the
//                         old plan verified again (its ReplanRecord::planning_time_ms)
//   BM_ReplanIncremental  Planner::withChanges + a plan to the goal
//   BM_ReplanFromScratch  a new PlanningMap, checker and Planner of the changed map + a plan to
//                         the goal (what the Navigator did before incremental re-preparation)
//   BM_Absorb*            the same without the plan
//
// One scenario per seed: a generated 1000 m x 1000 m site at 1 m cells (1 km², 10^6 cells), a
// query 400-900 m long, a pile 8-25 m x 6-20 m at 30-60 % of the route. Figures per scenario are
// wall-clock [ms] (the Navigator's ReplanRecord::planning_time_ms measures the same span);
// counters: median / p95 / max over the scenarios, and the share of replans that found a plan.
// Seeds: SITENAV_BENCH_SEEDS=FIRST-LAST (default 201-240, held out: tuning used 1-10).
//
//   make bench   (or: build/bench/bin/bench_navigation)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sitenav/navigation/navigator.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/simulation/monte_carlo.hpp"

namespace sitenav {
namespace {

constexpr double kFieldCap = 30.0;  // NavigatorConfig::field_cap_m's default

struct Scenario {
  GridMap map;  // the site with the pile
  SiteBox pile;
  Pose2 start;                            // the query's start (the first plan's)
  CellRect changed;                       // the pile's cells
  std::shared_ptr<const Planner> before;  // prepared before the pile (as the Navigator holds it)
  Pose2 stand, goal;                      // the machine stands here when it learns of the pile
};

std::pair<std::uint64_t, std::uint64_t> seedRange() {
  std::uint64_t a = 201, b = 240;
  if (const char* s = std::getenv("SITENAV_BENCH_SEEDS")) {
    unsigned long long x = 0, y = 0;
    if (std::sscanf(s, "%llu-%llu", &x, &y) == 2 && x <= y) a = x, b = y;
  }
  return {a, b};
}

Planner scratchPlanner(const GridMap& map, const PlannerConfig& pc) {
  return Planner(std::make_shared<const PlanningMap>(map, VehicleParams{}, pc), pc,
                 TrajectoryConfig{},
                 std::make_shared<const FootprintChecker>(map, VehicleParams{}, kFieldCap));
}

std::optional<Scenario> makeScenario(std::uint64_t seed) {
  SiteGeneratorConfig sc;
  sc.size_m = 1000.0;
  sc.seed = seed;
  Scenario s;
  s.map = generateSite(sc);
  const PlannerConfig pc;
  s.before = std::make_shared<const Planner>(scratchPlanner(s.map, pc));
  const auto q = generateQueries(s.before->map(), 1, 400.0, 900.0, seed);
  if (q.empty()) return std::nullopt;
  const PlanResult first = s.before->plan(q[0].first, q[0].second);
  if (!first || first.trajectory.empty()) return std::nullopt;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> at(0.3, 0.6), len(8.0, 25.0), wid(6.0, 20.0),
      turn(-0.5, 0.5);
  // The pile on the route, somewhere along its first segment long enough to hold the approach.
  const double total = first.trajectory.length();
  double s_pile = at(rng) * total;
  const SiteBox pile{0, 0, 0, len(rng), wid(rng)};
  const double approach =
      0.5 * std::hypot(pile.length, pile.width) + VehicleParams{}.footprintRadius() + 15.0;
  for (const TrajectorySegment& seg : first.trajectory.segments()) {
    const double L = seg.curve.length();
    if (s_pile > L) {
      s_pile -= L;
      continue;
    }
    if (s_pile < approach) return std::nullopt;  // too near a gear change to stand before it
    const Pose2 p = seg.poseAt(s_pile);
    SiteBox b = pile;
    b.x = p.x;
    b.y = p.y;
    b.yaw = p.yaw + turn(rng);
    s.map = s.before->map().original();
    for (const Cell& c : cellsInside(s.map, b)) {
      s.map.set(c, true);
      s.changed.include(c);
    }
    s.pile = b;
    s.start = q[0].first;
    s.stand = seg.poseAt(s_pile - approach);
    s.goal = q[0].second;
    return s;
  }
  return std::nullopt;
}

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = [] {
    std::vector<Scenario> out;
    const auto [a, b] = seedRange();
    for (std::uint64_t seed = a; seed <= b; ++seed)
      if (auto s = makeScenario(seed)) out.push_back(std::move(*s));
    return out;
  }();
  return all;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <class Prepare>
void runReplans(benchmark::State& state, Prepare&& prepare, bool plan) {
  const auto& all = scenarios();
  std::vector<double> ms;
  double ok = 0.0;
  for (auto _ : state) {
    ms.clear();
    ok = 0.0;
    for (const Scenario& s : all) {
      const auto t0 = std::chrono::steady_clock::now();
      const Planner p = prepare(s);
      if (plan) {
        const PlanResult r = p.plan(s.stand, s.goal);
        ok += static_cast<bool>(r);
        benchmark::DoNotOptimize(r.trajectory.length());
      }
      ms.push_back(msSince(t0));
      benchmark::DoNotOptimize(p.map().blocks().data().data());
    }
  }
  const Percentiles p = percentiles(ms);
  state.counters["scenarios"] = static_cast<double>(all.size());
  state.counters["median_ms"] = p.p50;
  state.counters["p95_ms"] = p.p95;
  state.counters["max_ms"] = p.max;
  if (plan) state.counters["ok_share"] = all.empty() ? 0.0 : ok / static_cast<double>(all.size());
}

const auto kIncremental = [](const Scenario& s) { return s.before->withChanges(s.map, s.changed); };
const auto kFromScratch = [](const Scenario& s) { return scratchPlanner(s.map, PlannerConfig{}); };

void BM_ReplanNavigator(benchmark::State& state) {
  const auto& all = scenarios();
  // Arg: the wide route's clearance [cm] (NavigatorConfig::route_clearance_m; 300: about what
  // the uncertainty rule needs under a 1 m GNSS receiver, k = 3): the wide planner tries first.
  NavigatorConfig nc;
  nc.route_clearance_m = static_cast<double>(state.range(0)) / 100.0;
  std::vector<double> ms;
  double ok = 0.0, rejoined = 0.0;
  for (auto _ : state) {
    ms.clear();
    ok = rejoined = 0.0;
    for (const Scenario& s : all) {
      state.PauseTiming();
      Navigator nav(s.before->map().original(), VehicleParams{}, PlannerConfig{},
                    TrajectoryConfig{}, ControllerConfig{}, nc);
      nav.setGoal(s.goal, s.start, 0.0);
      NavigatorInput in;
      in.t = 1.0;
      in.dt = 0.05;
      in.estimate.pose = s.stand;  // standing where it learns of the pile: it replans at once
      in.changes.push_back(MapChange{0, s.pile, true});
      state.ResumeTiming();
      nav.step(in);
      if (nav.replans().size() < 2) continue;  // (the pile did not block this plan)
      const ReplanRecord& r = nav.replans().back();
      ms.push_back(r.planning_time_ms);
      ok += r.ok;
      rejoined += r.rejoined;
    }
  }
  const Percentiles p = percentiles(ms);
  const double n = static_cast<double>(ms.size());
  state.counters["replans"] = n;
  state.counters["median_ms"] = p.p50;
  state.counters["p95_ms"] = p.p95;
  state.counters["max_ms"] = p.max;
  state.counters["ok_share"] = n > 0 ? ok / n : 0.0;
  state.counters["rejoined_share"] = n > 0 ? rejoined / n : 0.0;
}

void BM_ReplanIncremental(benchmark::State& state) { runReplans(state, kIncremental, true); }
void BM_ReplanFromScratch(benchmark::State& state) { runReplans(state, kFromScratch, true); }
void BM_AbsorbIncremental(benchmark::State& state) { runReplans(state, kIncremental, false); }
void BM_AbsorbFromScratch(benchmark::State& state) { runReplans(state, kFromScratch, false); }

BENCHMARK(BM_AbsorbIncremental)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AbsorbFromScratch)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ReplanNavigator)
    ->ArgName("route_clearance_cm")
    ->Arg(0)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_ReplanIncremental)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ReplanFromScratch)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace sitenav

BENCHMARK_MAIN();
