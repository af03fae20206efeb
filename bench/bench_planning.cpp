// Lattice planner benchmarks (issue 3 "Speed"): preparing a site (region growing + block map;
// the configuration space: checker and axle cells) and planning on seeded generated construction
// sites of 250 m, 500 m, 1 km and 2 km at 1 m cells, start/goal 100-1000 m apart (clamped to the
// site). Per-query figures are reported as counters: median / p95 / max time [ms], mean expansions,
// success share, scratch memory [MB].
//
//   cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DSITENAV_BUILD_BENCH=ON
//   cmake --build build/bench --target bench_planning -j2
//   build/bench/bin/bench_planning
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "planning/heuristic.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/configuration_space.hpp"
#include "sitenav/planning/curve_shortcut.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"

namespace sitenav {
namespace {

constexpr std::uint64_t kSiteSeed = 42;
constexpr std::uint64_t kQuerySeed = 7;
constexpr std::size_t kQueries = 200;

const GridMap& site(int size_m) {
  static std::map<int, GridMap> cache;
  auto it = cache.find(size_m);
  if (it == cache.end()) {
    SiteGeneratorConfig c;
    c.size_m = size_m;
    c.seed = kSiteSeed;
    it = cache.emplace(size_m, generateSite(c)).first;
  }
  return it->second;
}

const PlanningMap& planningMap(int size_m) {
  static std::map<int, std::unique_ptr<PlanningMap>> cache;
  auto& p = cache[size_m];
  if (!p) p = std::make_unique<PlanningMap>(site(size_m), VehicleParams{});
  return *p;
}

void BM_Prepare(benchmark::State& state) {
  const GridMap& m = site(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    GridMap copy = m;  // the constructor takes the map by value; copying is not preparation
    state.ResumeTiming();
    PlanningMap pm(std::move(copy), VehicleParams{});
    benchmark::DoNotOptimize(pm.blocks().data().data());
  }
  state.counters["cells"] = static_cast<double>(m.cellCount());
}

// The rest of a site's preparation (issue 25): the configuration space of a prepared
// PlanningMap without fallback block maps, i.e. the footprint checker of the original map (its
// obstacle masks and distance field) and the hybrid search's axle cells.
void BM_PrepareSpace(benchmark::State& state) {
  const auto pm =
      std::make_shared<const PlanningMap>(planningMap(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    ConfigurationSpace space(pm, {}, {});
    benchmark::DoNotOptimize(&space.checker());
  }
  state.counters["cells"] = static_cast<double>(pm->original().cellCount());
}

void BM_Plan(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const PlanningMap& pm = planningMap(size);
  const double max_d = std::min(1000.0, 0.9 * size);
  const auto queries = generateQueries(pm, kQueries, 100.0, max_d, kQuerySeed);
  // Wall time and the thread's CPU time per query: on a shared, loaded machine the CPU time is
  // the figure that does not depend on what else runs.
  const auto cpu_ms = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  };
  std::vector<double> times_ms, cpu_times_ms;
  double expansions = 0.0, ok = 0.0, trivial = 0.0, peak_mb = 0.0;
  std::size_t runs = 0;
  LatticeWorkspace ws;
  ws.prepare(pm);  // size the scratch once
  for (auto _ : state) {
    for (const auto& [s, g] : queries) {
      const double c0 = cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = planLattice(pm, {}, s, g, {}, StopCondition{}, ws);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_times_ms.push_back(cpu_ms() - c0);
      benchmark::DoNotOptimize(r.segments.data());
      times_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      expansions += static_cast<double>(r.stats.expansions);
      ok += r.status == PlanStatus::Ok ? 1.0 : 0.0;
      trivial += r.stats.trivial ? 1.0 : 0.0;
      peak_mb = std::max(peak_mb, static_cast<double>(r.stats.workspace_bytes) / 1e6);
      ++runs;
    }
  }
  std::sort(times_ms.begin(), times_ms.end());
  std::sort(cpu_times_ms.begin(), cpu_times_ms.end());
  const auto pick = [](const std::vector<double>& v, double p) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  };
  const auto pct = [&](double p) { return pick(times_ms, p); };
  state.counters["cpu_median_ms"] = pick(cpu_times_ms, 0.5);
  state.counters["cpu_p95_ms"] = pick(cpu_times_ms, 0.95);
  state.counters["cpu_max_ms"] = cpu_times_ms.back();
  state.counters["queries"] = static_cast<double>(queries.size());
  state.counters["median_ms"] = pct(0.5);
  state.counters["p95_ms"] = pct(0.95);
  state.counters["max_ms"] = times_ms.back();
  state.counters["expansions"] = expansions / static_cast<double>(runs);
  state.counters["ok_share"] = ok / static_cast<double>(runs);
  state.counters["trivial_share"] = trivial / static_cast<double>(runs);
  state.counters["scratch_MB"] = peak_mb;
  state.counters["blocks"] = static_cast<double>(pm.blocks().cellCount());
}

// Issue 12, "fail fast": a target fenced in on the 1 km site (a closed ring of wall 30 m across
// around a free spot): the whole Planner (default strategies) until it reports no_path. The 2-D
// proof (ConfigurationSpace::mayConnect) ends it after the lattice's failure.
void BM_ProvenNoPath(benchmark::State& state) {
  GridMap m = site(1000);
  const PlanningMap free_map(m, VehicleParams{});
  const auto q = generateQueries(free_map, 1, 300.0, 600.0, 11);
  if (q.empty()) {
    state.SkipWithError("no query");
    return;
  }
  const Vec2 g = q[0].second.position();
  for (int j = -16; j <= 16; ++j)
    for (int i = -16; i <= 16; ++i) {
      const bool ring = std::max(std::abs(i), std::abs(j)) >= 15;
      const Cell c = m.worldToCell(g + Vec2(i, j));
      m.set(c, ring || m.occupied(c));
      if (!ring) m.set(c, false);
    }
  const Planner planner(std::make_shared<const PlanningMap>(m, VehicleParams{}));
  PlanResult r;
  for (auto _ : state) {
    r = planner.plan(q[0].first, q[0].second);
    benchmark::DoNotOptimize(r.status);
  }
  state.counters["no_path"] =
      r.status == PlanStatus::NoPath && r.reason == PlanReason::Unreachable ? 1.0 : 0.0;
  state.counters["planning_ms"] = r.stats.planning_time_ms;
}

// Issues 12 and 28: the one-off free-space heuristic tables. Arguments: block length [cm] and
// cost set (0 the defaults; 1 costlier turns, gear changes and reversing: turn 4, gear change
// 60, backward factor 4). BM_FreeSpaceTable is one table (goal heading E, forward arrival);
// BM_FreeSpaceTables all four a cost set can need (goal heading parity x arrival gear), as a
// new Planner's FreeSpaceTables computes them.
SearchConfig freeSpaceCosts(std::int64_t set) {
  SearchConfig c;
  if (set == 1) {
    c.turn_cost = 4.0;
    c.gear_change_cost = 60.0;
    c.backward_factor = 4.0;
  }
  return c;
}
void BM_FreeSpaceTable(benchmark::State& state) {
  const SearchConfig c = freeSpaceCosts(state.range(1));
  const double block = static_cast<double>(state.range(0)) / 100.0;
  for (auto _ : state) {
    const FreeSpaceTable t(c, block, 0, 1, FreeSpaceTable::kMargin);
    benchmark::DoNotOptimize(t.at(3, 2, 1, 0));
  }
}
void BM_FreeSpaceTables(benchmark::State& state) {
  const SearchConfig c = freeSpaceCosts(state.range(1));
  const double block = static_cast<double>(state.range(0)) / 100.0;
  for (auto _ : state) {
    FreeSpaceTables tables;  // a new owner, as a process's Planner: the scratch reused in it
    for (int parity : {0, 1})
      for (int gear : {1, -1}) benchmark::DoNotOptimize(tables.get(c, block, parity, gear));
  }
}

// Issue 12, "the hybrid search's collision test": what the hybrid search asks for every
// primitive it expands (curveIsClearFrom of a 1.06 m arc or straight, both gears) at poses near
// obstacles, where the exact clearance is needed: the bay and dead-end manoeuvres of tuning seeds
// 1-10 (0.5 m cells), 200 poses each whose footprint lower bound is below 1 m and that are clear,
// six primitives per pose. Reported per primitive (items/s) and the share found clear.
struct PrimitiveCase {
  std::shared_ptr<const FootprintChecker> checker;
  std::vector<CurvePath> prims;
  std::vector<double> start_clearance;  // per primitive: its start pose's, as the search knows it
};

const std::vector<PrimitiveCase>& primitiveCases() {
  static const std::vector<PrimitiveCase> cases = [] {
    std::vector<PrimitiveCase> out;
    const VehicleParams v;
    for (ManoeuvreFamily fam : {ManoeuvreFamily::Bay, ManoeuvreFamily::DeadEnd})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const Manoeuvre m = generateManoeuvre(fam, seed);
        PrimitiveCase pc;
        pc.checker = std::make_shared<const FootprintChecker>(m.map, v);
        std::mt19937 rng(static_cast<unsigned>(seed));
        const Vec2 o = m.map.origin();
        std::uniform_real_distribution<double> ux(o.x(),
                                                  o.x() + m.map.width() * m.map.resolution());
        std::uniform_real_distribution<double> uy(o.y(),
                                                  o.y() + m.map.height() * m.map.resolution());
        std::uniform_real_distribution<double> uyaw(-kPi, kPi);
        const double step = 1.5 * std::sqrt(2.0) * 0.5;
        for (int n = 0, tries = 0; n < 200 && tries < 200000; ++tries) {
          const Pose2 p{ux(rng), uy(rng), uyaw(rng)};
          if (pc.checker->clearanceLowerBound(p) >= 1.0 || pc.checker->clearance(p, 1.0) <= 0.3)
            continue;
          ++n;
          for (Gear g : {Gear::Forward, Gear::Backward})
            for (Steer st : {Steer::Left, Steer::Straight, Steer::Right}) {
              CurvePath c;
              c.start = p;
              c.radius = v.minTurningRadius();
              c.pieces = {{st, g, step}};
              pc.prims.push_back(c);
              // The search passes the clearance its previous primitive measured at this pose
              // (capped at the 0.3 m demand + 0.5 m).
              pc.start_clearance.push_back(pc.checker->clearanceAbove(p, 0.3, 0.8));
            }
        }
        out.push_back(std::move(pc));
      }
    return out;
  }();
  return cases;
}

void BM_HybridPrimitiveCheck(benchmark::State& state) {
  CurveRules rules;
  rules.radius = VehicleParams{}.minTurningRadius();
  rules.clearance_m = 0.30;
  rules.end_relief_m = 0.05;
  std::size_t n = 0, clear = 0;
  for (auto _ : state) {
    for (const PrimitiveCase& pc : primitiveCases())
      for (std::size_t k = 0; k < pc.prims.size(); ++k) {
        double end = 0.0;
        const bool ok =
            curveIsClearFrom(pc.prims[k], *pc.checker, rules, pc.start_clearance[k], &end);
        clear += ok ? 1 : 0;
        ++n;
        benchmark::DoNotOptimize(end);
      }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  state.counters["clear_share"] = n ? static_cast<double>(clear) / static_cast<double>(n) : 0.0;
}

// The exact footprint clearance alone (capped at 0.75 m, as the curve walk asks) at the same poses.
void BM_ExactClearanceNearObstacles(benchmark::State& state) {
  std::size_t n = 0;
  for (auto _ : state) {
    for (const PrimitiveCase& pc : primitiveCases())
      for (std::size_t k = 0; k < pc.prims.size(); k += 6) {
        benchmark::DoNotOptimize(pc.checker->clearance(pc.prims[k].start, 0.75));
        ++n;
      }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
}

BENCHMARK(BM_HybridPrimitiveCheck)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactClearanceNearObstacles)->Unit(benchmark::kMillisecond);
// Block lengths: Thor's 4 m, the TPCAP car's 3 m, 1 m, the 0.5 m robot's 0.5 m and 12 m.
BENCHMARK(BM_FreeSpaceTable)
    ->ArgsProduct({{400, 300, 100, 50, 1200}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FreeSpaceTables)
    ->ArgsProduct({{400, 300, 100, 50, 1200}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProvenNoPath)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Prepare)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrepareSpace)->Arg(250)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace sitenav

BENCHMARK_MAIN();
