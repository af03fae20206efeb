// Reeds-Shepp and Dubins shortest-path queries (the planner's analytic shot and shortcuts):
// time per call of shortestReedsShepp / shortestDubins on seeded random pose pairs, radius
// 4.85 m (the machine's), in two mixes: "near" (goal within 6 radii, where every word family
// is in play) and "far" (5-100 m, what the analytic shot sees most), plus poseAt and toSegments.
//
//   cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DSITENAV_BUILD_BENCH=ON
//   cmake --build build/bench --target bench_reeds_shepp -j2
//   build/bench/bin/bench_reeds_shepp
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "sitenav/planning/reeds_shepp.hpp"

namespace sitenav {
namespace {

constexpr double kRadius = 4.85;  // [m] the excavator's minimum turning radius (Thor's defaults)
constexpr std::size_t kPairs = 4096;

struct Pair {
  Pose2 a, b;
};

/// Seeded pairs: goal at a uniform direction and a distance uniform in [lo, hi] [m].
const std::vector<Pair>& pairs(int mix) {
  static std::vector<Pair> cache[2];
  std::vector<Pair>& v = cache[mix];
  if (v.empty()) {
    std::mt19937_64 rng(mix == 0 ? 101 : 202);
    std::uniform_real_distribution<double> ang(-kPi, kPi);
    std::uniform_real_distribution<double> dist(mix == 0 ? 0.0 : 5.0,
                                                mix == 0 ? 6.0 * kRadius : 100.0);
    std::uniform_real_distribution<double> pos(-200.0, 200.0);
    for (std::size_t i = 0; i < kPairs; ++i) {
      const Pose2 a{pos(rng), pos(rng), ang(rng)};
      const double d = dist(rng), dir = ang(rng);
      v.push_back({a, {a.x + d * std::cos(dir), a.y + d * std::sin(dir), ang(rng)}});
    }
  }
  return v;
}

void BM_ShortestReedsShepp(benchmark::State& state) {
  const auto& v = pairs(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  double total = 0.0;
  for (auto _ : state) {
    const Pair& p = v[i++ % kPairs];
    const auto path = shortestReedsShepp(p.a, p.b, kRadius);
    benchmark::DoNotOptimize(path);
    total += path->length();
  }
  state.counters["mean_len_m"] =
      benchmark::Counter(total / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_ShortestReedsShepp)->Arg(0)->Arg(1)->ArgName("far");

void BM_ShortestDubins(benchmark::State& state) {
  const auto& v = pairs(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const Pair& p = v[i++ % kPairs];
    auto path = shortestDubins(p.a, p.b, kRadius, Gear::Forward);
    benchmark::DoNotOptimize(path);
  }
}
BENCHMARK(BM_ShortestDubins)->Arg(0)->Arg(1)->ArgName("far");

void BM_PoseAt(benchmark::State& state) {
  const auto& v = pairs(0);
  std::vector<CurvePath> paths;
  for (std::size_t i = 0; i < 256; ++i)
    paths.push_back(*shortestReedsShepp(v[i].a, v[i].b, kRadius));
  std::size_t i = 0;
  for (auto _ : state) {
    const CurvePath& p = paths[i++ % paths.size()];
    benchmark::DoNotOptimize(p.poseAt(0.618 * p.length()));
  }
}
BENCHMARK(BM_PoseAt);

void BM_ToSegments(benchmark::State& state) {
  const auto& v = pairs(0);
  std::vector<CurvePath> paths;
  for (std::size_t i = 0; i < 256; ++i)
    paths.push_back(*shortestReedsShepp(v[i].a, v[i].b, kRadius));
  std::size_t i = 0;
  for (auto _ : state) {
    auto segs = paths[i++ % paths.size()].toSegments(0.5);
    benchmark::DoNotOptimize(segs);
  }
}
BENCHMARK(BM_ToSegments);

}  // namespace
}  // namespace sitenav

BENCHMARK_MAIN();
