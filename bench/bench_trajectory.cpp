// Trajectory generation + verification, closest-point queries (issue 4 "Speed").
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

// A drivable 1 km drive along x with gentle bends (curvature <= 0.06 1/m), waypoints every 2 m
// as the planner's smoothing produces them, on a 1100 m x 300 m site with obstacle rows 6 m
// beside the path (a loose clearance bound would need the exact measurement at many poses;
// BM_Verify1kmExact10m asks for the exact minimum everywhere).
struct Fixture {
  GridMap map;
  PathSegment seg;
  Fixture() : map(1100, 300, 1.0) {
    auto yOf = [](double x) { return 150.0 + 20.0 * std::sin(x / 60.0); };
    for (int i = 0; i < map.width(); i += 3) {
      const int yl = static_cast<int>(yOf(i + 0.5) + 7.0),
                yr = static_cast<int>(yOf(i + 0.5) - 8.0);
      map.set(i, yl, true);
      map.set(i, yr, true);
    }
    seg.direction = Gear::Forward;
    double s = 0.0, x = 20.0;
    while (s < 1000.0) {
      const double dy = 20.0 / 60.0 * std::cos(x / 60.0);
      seg.waypoints.push_back({x, yOf(x), std::atan2(dy, 1.0)});
      const double step = 2.0 / std::sqrt(1.0 + dy * dy);
      x += step;
      s += 2.0;
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// What a check found and how much work it took (poses examined / bounded / measured exactly).
struct Counts {
  double min_clearance = 0.0, poses = 0.0, bounded = 0.0, measured = 0.0, ok = 0.0;
  Counts() = default;
  explicit Counts(const TrajectoryCheck& c)
      : min_clearance(c.min_clearance_m),
        poses(double(c.poses_checked)),
        bounded(double(c.poses_bounded)),
        measured(double(c.poses_measured)),
        ok(c.ok() ? 1.0 : 0.0) {}
  void report(benchmark::State& state) const {
    state.counters["min_clearance_m"] = min_clearance;
    state.counters["poses"] = poses;
    state.counters["bounded"] = bounded;
    state.counters["measured"] = measured;
    state.counters["ok"] = ok;
  }
};

void BM_GenerateAndVerify1km(benchmark::State& state) {
  const Fixture& f = fixture();
  const FootprintChecker checker(f.map, VehicleParams{});  // per site, not per trajectory
  double len = 0.0;
  Counts n;
  for (auto _ : state) {
    const Trajectory t = interpolatePath({f.seg});
    const TrajectoryCheck c = checker.check(t, {});
    benchmark::DoNotOptimize(c.min_clearance_m);  // const: the read-only overload
    len = t.length();
    n = Counts(c);
  }
  state.counters["length_m"] = len;
  n.report(state);
}
BENCHMARK(BM_GenerateAndVerify1km)->Unit(benchmark::kMillisecond);

// The two halves of the above apart.
void BM_Generate1km(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    const Trajectory t = interpolatePath({f.seg});
    benchmark::DoNotOptimize(t.length());
  }
}
BENCHMARK(BM_Generate1km)->Unit(benchmark::kMillisecond);

void BM_Verify1km(benchmark::State& state) {
  const Fixture& f = fixture();
  const FootprintChecker checker(f.map, VehicleParams{});
  const Trajectory t = interpolatePath({f.seg});
  for (auto _ : state) {
    const TrajectoryCheck c = checker.check(t, {});
    benchmark::DoNotOptimize(c.min_clearance_m);
  }
}
BENCHMARK(BM_Verify1km)->Unit(benchmark::kMillisecond);

// The same trajectory with an exact minimum everywhere (exact_below_m = 10 m): every pose
// nearer than 10 m + required is measured or bounded to the last digit.
void BM_Verify1kmExact10m(benchmark::State& state) {
  const Fixture& f = fixture();
  const FootprintChecker checker(f.map, VehicleParams{});
  const Trajectory t = interpolatePath({f.seg});
  TrajectoryCheckOptions o;
  o.exact_below_m = 10.0;
  Counts n;
  for (auto _ : state) {
    const TrajectoryCheck c = checker.check(t, o);
    benchmark::DoNotOptimize(c.min_clearance_m);
    n = Counts(c);
  }
  n.report(state);
}
BENCHMARK(BM_Verify1kmExact10m)->Unit(benchmark::kMillisecond);

// The planner's case: many checks of short pieces (30 m, the fixture's first 15 waypoints),
// clear, and with an obstacle on the path 15 m in (with and without stop_at_first_contact).
void BM_VerifyPiece30m(benchmark::State& state) {
  const Fixture& f = fixture();
  GridMap map = f.map;
  const bool blocked = state.range(0) != 0;
  if (blocked) map.set(map.worldToCell(f.seg.waypoints[8].position()), true);
  const FootprintChecker checker(map, VehicleParams{});
  PathSegment piece{Gear::Forward, {f.seg.waypoints.begin(), f.seg.waypoints.begin() + 15}};
  const Trajectory t = interpolatePath({piece});
  TrajectoryCheckOptions o;
  o.stop_at_first_contact = state.range(1) != 0;
  Counts n;
  for (auto _ : state) {
    const TrajectoryCheck c = checker.check(t, o);
    benchmark::DoNotOptimize(c.min_clearance_m);
    n = Counts(c);
  }
  n.report(state);
}
BENCHMARK(BM_VerifyPiece30m)
    ->ArgNames({"blocked", "stop"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1});

void BM_ClosestPointWarm(benchmark::State& state) {
  const CubicBSpline c = interpolateWaypoints(fixture().seg.waypoints, Gear::Forward);
  // A walk along the curve 0.4 m beside it in 5 cm steps (a tracker at 20 Hz and 1 m/s).
  std::vector<Vec2> qs;
  for (double s = 0.0; s < c.length(); s += 0.05) {
    const double u = c.paramAtArcLength(s);
    const Vec2 t = c.tangent(u);
    qs.push_back(c.point(u) + 0.4 * Vec2(-t.y(), t.x()));
  }
  std::size_t i = 0;
  double u = c.uMin();
  for (auto _ : state) {
    const ClosestPoint cp = c.closestPointNear(qs[i], u, 5.0);
    u = cp.u;
    benchmark::DoNotOptimize(cp.distance);
    if (++i == qs.size()) i = 0, u = c.uMin();
  }
}
BENCHMARK(BM_ClosestPointWarm);

void BM_ClosestPointCold1km(benchmark::State& state) {
  const CubicBSpline c = interpolateWaypoints(fixture().seg.waypoints, Gear::Forward);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(0.0, 1050.0), uy(100.0, 200.0);
  std::vector<Vec2> qs(4096);
  for (auto& q : qs) q = Vec2(ux(rng), uy(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.closestPoint(qs[i]).distance);
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_ClosestPointCold1km);

// The whole pipeline (lattice + trajectory + verification + repair) on a generated 500 m site.
void BM_PlannerGeneratedSite500(benchmark::State& state) {
  SiteGeneratorConfig sc;
  sc.size_m = 500.0;
  sc.seed = 3;
  auto map = std::make_shared<const PlanningMap>(generateSite(sc), VehicleParams{});
  const Planner p(map);
  const auto qs = generateQueries(*map, 32, 100.0, 400.0, 5);
  std::size_t i = 0, ok = 0, n = 0;
  for (auto _ : state) {
    const PlanResult r = p.plan(qs[i].first, qs[i].second);
    ok += r ? 1 : 0;
    ++n;
    i = (i + 1) % qs.size();
  }
  state.counters["ok_share"] = double(ok) / double(n);
}
BENCHMARK(BM_PlannerGeneratedSite500)->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace

BENCHMARK_MAIN();
