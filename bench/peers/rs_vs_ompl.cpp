// Peer check of sitenav's Reeds-Shepp shortest paths against OMPL's ReedsSheppStateSpace
// (an independent implementation of the same 1990 paper): on seeded random pose pairs, the
// largest relative difference of the two lengths, how often one is shorter than the other by
// more than 1e-9 relative, and the time per query of each. Built only with
// -DSITENAV_BUILD_BENCH=ON and OMPL installed:
//
//   cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DSITENAV_BUILD_BENCH=ON
//   cmake --build build/bench --target rs_vs_ompl -j2
//   build/bench/bin/rs_vs_ompl [pairs=10000] [seed=1]
//
// Our endpoint is checked too (the end pose of every path equals the goal to 1e-9), so a
// shorter length than OMPL's can never come from a path that misses the goal.
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "sitenav/planning/reeds_shepp.hpp"

namespace {

using sitenav::Pose2;

struct Pair {
  Pose2 a, b;
  double r;
};

struct Mix {
  const char* name;
  double lo, hi;  ///< [radii] goal distance range
};

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10000;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1u;
  const Mix mixes[] = {{"near (0-6 r)", 0.0, 6.0},
                       {"far (1-20 r)", 1.0, 20.0},
                       {"mixed radius 0.5-20 m, 0-100 m", -1, -1}};
  int status = 0;
  for (const Mix& mix : mixes) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ang(-sitenav::kPi, sitenav::kPi);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Pair> pairs;
    for (int i = 0; i < n; ++i) {
      const double r = mix.lo < 0 ? 0.5 + 19.5 * unit(rng) : 4.85;
      const double d =
          mix.lo < 0 ? 100.0 * unit(rng) : r * (mix.lo + (mix.hi - mix.lo) * unit(rng));
      const Pose2 a{-100.0 + 200.0 * unit(rng), -100.0 + 200.0 * unit(rng), ang(rng)};
      const double dir = ang(rng);
      pairs.push_back({a, {a.x + d * std::cos(dir), a.y + d * std::sin(dir), ang(rng)}, r});
    }

    // Ours.
    std::vector<double> ours(pairs.size());
    double worst_end = 0.0;
    auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto p = sitenav::shortestReedsShepp(pairs[i].a, pairs[i].b, pairs[i].r);
      ours[i] = p ? p->length() : -1.0;
    }
    auto t1 = std::chrono::steady_clock::now();
    const double ours_ns =
        std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto p = sitenav::shortestReedsShepp(pairs[i].a, pairs[i].b, pairs[i].r);
      const Pose2 e = p->poseAt(p->length());
      worst_end = std::max({worst_end, std::hypot(e.x - pairs[i].b.x, e.y - pairs[i].b.y),
                            std::abs(sitenav::normalizeAngle(e.yaw - pairs[i].b.yaw))});
    }

    // OMPL: one state space of radius 1 with every pair scaled by 1 / r (OMPL normalises by
    // the radius internally, so this is the same computation; it avoids building a space per
    // radius for the mixed set).
    std::vector<double> theirs(pairs.size());
    double ompl_ns = 0.0;
    {
      const auto space = std::make_shared<ompl::base::ReedsSheppStateSpace>(1.0);
      std::vector<ompl::base::State*> sa, sb;
      for (const Pair& p : pairs) {
        ompl::base::State* x = space->allocState();
        ompl::base::State* y = space->allocState();
        auto* xs = x->as<ompl::base::SE2StateSpace::StateType>();
        auto* ys = y->as<ompl::base::SE2StateSpace::StateType>();
        xs->setXY(p.a.x / p.r, p.a.y / p.r);
        xs->setYaw(p.a.yaw);
        ys->setXY(p.b.x / p.r, p.b.y / p.r);
        ys->setYaw(p.b.yaw);
        sa.push_back(x);
        sb.push_back(y);
      }
      t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < pairs.size(); ++i)
        theirs[i] = pairs[i].r * space->distance(sa[i], sb[i]);
      t1 = std::chrono::steady_clock::now();
      ompl_ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        space->freeState(sa[i]);
        space->freeState(sb[i]);
      }
    }

    double max_rel = 0.0, max_shorter = 0.0, max_longer = 0.0;
    int shorter = 0, longer = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const double rel = (ours[i] - theirs[i]) / std::max(1.0, theirs[i]);
      max_rel = std::max(max_rel, std::abs(rel));
      if (rel < -1e-9) {
        ++shorter;
        max_shorter = std::max(max_shorter, -rel);
      }
      if (rel > 1e-9) {
        ++longer;
        max_longer = std::max(max_longer, rel);
        if (longer <= 5)
          std::printf(
              "  longer than OMPL: a=(%.17g,%.17g,%.17g) b=(%.17g,%.17g,%.17g) r=%.17g ours=%.12g "
              "ompl=%.12g\n",
              pairs[i].a.x, pairs[i].a.y, pairs[i].a.yaw, pairs[i].b.x, pairs[i].b.y,
              pairs[i].b.yaw, pairs[i].r, ours[i], theirs[i]);
      }
    }
    std::printf(
        "%-32s pairs %d | max |rel diff| %.3g | ours shorter %d (max %.3g) | ours longer %d (max "
        "%.3g) | "
        "worst end error %.3g m | ours %.0f ns/query, OMPL %.0f ns/query (ratio %.2f)\n",
        mix.name, n, max_rel, shorter, max_shorter, longer, max_longer, worst_end, ours_ns, ompl_ns,
        ompl_ns / ours_ns);
    std::fflush(stdout);
    if (longer > 0 || worst_end > 1e-9) status = 1;
  }
  return status;
}
