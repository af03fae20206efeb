// Tracking speed (issue 5): one path-follower step (look-ahead, two warm-started closest
// points, equation 11, speed profile) and the whole closed loop (vehicle model at 100 Hz,
// follower at 20 Hz, true-footprint clearance) on a ~300 m drive.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "sitenav/simulation/simulator.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

void arc(std::vector<Pose2>& w, double r, double turn, int n) {
  const Pose2 p = w.back();
  const double sgn = turn > 0 ? 1.0 : -1.0;
  const Vec2 c = p.position() + r * sgn * Vec2(-std::sin(p.yaw), std::cos(p.yaw));
  for (int i = 1; i <= n; ++i) {
    const double a = p.yaw + turn * i / n;
    const Vec2 q = c - r * sgn * Vec2(-std::sin(a), std::cos(a));
    w.push_back({q.x(), q.y(), normalizeAngle(a)});
  }
}
void line(std::vector<Pose2>& w, double l) {
  const Pose2 p = w.back();
  w.push_back({p.x + l * std::cos(p.yaw), p.y + l * std::sin(p.yaw), p.yaw});
}

/// A ~300 m forward drive on an open 200 m x 140 m yard: straights and 90-degree bends, R = 10 m.
struct Course {
  GridMap map{200, 140, 1.0};
  Trajectory trajectory;
  Pose2 start{20.0, 20.0, 0.0};
  Pose2 goal;
  Course() {
    for (int i = 0; i < 200; ++i) {
      map.set(i, 0, true);
      map.set(i, 139, true);
    }
    for (int j = 0; j < 140; ++j) {
      map.set(0, j, true);
      map.set(199, j, true);
    }
    std::vector<Pose2> w{start};
    line(w, 75);
    arc(w, 10, kPi / 2, 6);
    line(w, 50);
    arc(w, 10, kPi / 2, 6);
    line(w, 50);
    arc(w, 10, -kPi / 2, 6);
    line(w, 20);
    arc(w, 10, -kPi / 2, 6);
    line(w, 40);
    goal = w.back();
    trajectory = interpolatePath({PathSegment{Gear::Forward, w}});
  }
};

const Course& course() {
  static const Course c;
  return c;
}

void BM_FollowerStep(benchmark::State& state) {
  const Course& c = course();
  // Record a real drive's estimates, then replay them: each iteration is one step() call.
  SimulationProblem p;
  p.trajectory = c.trajectory;
  p.start = c.start;
  p.goal = c.goal;
  const SimResult r = simulate(p, SimulationConfig{});
  PathFollower f(c.trajectory);
  std::size_t i = 0;
  Estimate e;
  for (auto _ : state) {
    if (i == r.trace.size()) {
      state.PauseTiming();
      f.reset();
      i = 0;
      state.ResumeTiming();
    }
    const TraceRow& t = r.trace[i++];
    e.time = t.t;
    e.pose = {t.x, t.y, t.yaw};
    benchmark::DoNotOptimize(f.step(e, t.v, 0.05));
  }
  state.counters["trace_rows"] = static_cast<double>(r.trace.size());
}
BENCHMARK(BM_FollowerStep);

void BM_ClosedLoop300m(benchmark::State& state) {
  const Course& c = course();
  SimulationProblem p;
  p.trajectory = c.trajectory;
  p.start = c.start;
  p.goal = c.goal;
  p.checker = std::make_shared<const FootprintChecker>(c.map, p.vehicle);
  SimulationConfig cfg;
  cfg.record_trace = state.range(0) != 0;
  SimResult r;
  for (auto _ : state) {
    r = simulate(p, cfg);
    benchmark::DoNotOptimize(r.final_pose);
  }
  state.counters["sim_s"] = r.duration_s;
  state.counters["drive_m"] = r.distance_m;
  state.counters["realtime_x"] = benchmark::Counter(
      r.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(toString(r.status));
}
BENCHMARK(BM_ClosedLoop300m)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
