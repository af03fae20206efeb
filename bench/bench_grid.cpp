// Grid benchmarks: region growing (Algorithm 1, O(cells)), jump point route search over the
// MovingAI Boston_1_1024 scenarios, and the Dijkstra distance field used as the lattice
// planner's heuristic on block maps.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <random>

#include "sitenav/grid/region_growing.hpp"
#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"

using namespace sitenav;

namespace {

std::filesystem::path dataDir() {
  if (const char* env = std::getenv("SITENAV_DATA"); env && *env) return env;
  return std::filesystem::path(SITENAV_SOURCE_DIR) / ".." / "shared" / "data";
}

/// A seeded site-like map: scattered single obstacles plus rectangles (buildings, piles).
GridMap siteMap(int w, int h, unsigned seed) {
  GridMap m(w, h, 1.0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, w - 1), y(0, h - 1), side(2, 40);
  const long scattered = static_cast<long>(w) * h / 100;
  for (long k = 0; k < scattered; ++k) m.set(x(rng), y(rng), true);
  const long rects = static_cast<long>(w) * h / 20000;
  for (long k = 0; k < rects; ++k) {
    const int x0 = x(rng), y0 = y(rng), sw = side(rng), sh = side(rng);
    for (int j = y0; j < std::min(h, y0 + sh); ++j)
      for (int i = x0; i < std::min(w, x0 + sw); ++i) m.set(i, j, true);
  }
  return m;
}

void BM_RegionGrowing(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int growth = static_cast<int>(state.range(1));
  const GridMap m = siteMap(n, n, 1);
  for (auto _ : state) {
    GridMap g = regionGrowing(m, growth);
    benchmark::DoNotOptimize(g.data().data());
  }
  state.counters["Mcells/s"] = benchmark::Counter(static_cast<double>(m.cellCount()) * 1e-6,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RegionGrowing)
    ->Args({4000, 3})
    ->Args({4000, 10})
    ->Args({1000, 3})
    ->Unit(benchmark::kMillisecond);

/// One iteration = every query of a MovingAI scenario file; counters give the mean per query.
void BM_RouteMovingAi(benchmark::State& state, const std::string& name) {
  const auto dir = dataDir() / "movingai";
  const std::string map_path = (dir / name).string();
  if (!std::filesystem::exists(map_path)) {
    state.SkipWithError("MovingAI data not found (../shared/data/movingai or $SITENAV_DATA)");
    return;
  }
  const GridMap m = loadMap(map_path);
  const auto scen = loadScen(map_path + ".scen");
  RouteSearch rs(m);
  std::size_t mismatches = 0, expansions = 0;
  double max_us = 0.0;
  for (auto _ : state) {
    for (const auto& s : scen) {
      const auto t0 = std::chrono::steady_clock::now();
      const RouteResult r =
          rs.findPath(movingAiCell(m, s.start_x, s.start_y), movingAiCell(m, s.goal_x, s.goal_y));
      max_us = std::max(
          max_us,
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      expansions += r.expansions;
      if (!r || std::abs(r.length - s.optimal_length) > 1e-4 * std::max(1.0, s.optimal_length))
        ++mismatches;
    }
  }
  const double queries = static_cast<double>(scen.size());
  state.counters["queries"] = queries;
  state.counters["us_per_query"] = benchmark::Counter(
      queries * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["max_us"] = max_us;
  state.counters["expansions_per_query"] =
      static_cast<double>(expansions) / (queries * static_cast<double>(state.iterations()));
  state.counters["mismatches"] = static_cast<double>(mismatches);
}
BENCHMARK_CAPTURE(BM_RouteMovingAi, Boston_1_1024, std::string("Boston_1_1024.map"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RouteMovingAi, AcrosstheCape, std::string("AcrosstheCape.map"))
    ->Unit(benchmark::kMillisecond);

/// The lattice planner's heuristic: a full distance field on a block map of about 250 x 250.
void BM_DistanceField(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const GridMap m = siteMap(n, n, 2);
  RouteSearch rs(m);
  std::vector<float> field;
  Cell src{n / 2, n / 2};
  while (m.occupied(src)) ++src.i;
  std::size_t expanded = 0;
  for (auto _ : state) {
    expanded = rs.distanceField(src, field);
    benchmark::DoNotOptimize(field.data());
  }
  state.counters["cells_reached"] = static_cast<double>(expanded);
}
BENCHMARK(BM_DistanceField)->Arg(250)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
