// The generic A* (grid/astar.hpp) with double costs and a stop predicate of its own, as the
// route search uses it; the float spelling and the planning StopCondition are tested with the
// lattice (tests/planning/test_lattice_units.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <span>
#include <vector>

#include "grid/astar.hpp"

using namespace sitenav;

namespace {

// States 0..n-1 on a line, edges i -> i+1 of cost 0.1 (not exact in binary: a float sum would
// drift from the double one).
struct TenthsLine {
  std::size_t n;
  std::uint32_t target;
  std::size_t stateCount() const { return n; }
  double heuristic(std::uint32_t s) const {
    return s <= target ? 0.0 : std::numeric_limits<double>::infinity();
  }
  bool isGoal(std::uint32_t s) const { return s == target; }
  template <class Emit>
  void expand(std::uint32_t s, Emit&& emit) const {
    if (s + 1 < n) emit(s + 1, 0.1);
  }
};

}  // namespace

TEST(GenericAStar, DoubleCostsSumInDouble) {
  BasicAStarWorkspace<double> ws;
  const TenthsLine line{1000, 700};
  const std::uint32_t start = 0;
  const auto r = ws.search(line, std::span<const std::uint32_t>(&start, 1), AStarBudget{});
  ASSERT_EQ(r.outcome, AStarOutcome::Found);
  double sum = 0.0;
  for (int k = 0; k < 700; ++k) sum += 0.1;
  EXPECT_EQ(r.cost, sum);         // bit for bit: the g-values are doubles
  EXPECT_EQ(r.expansions, 700u);  // the goal is not counted
  EXPECT_EQ(ws.parent(700), 699u);
  EXPECT_EQ(ws.parent(0), ws.kNone);
  EXPECT_EQ(ws.g(701), std::numeric_limits<double>::infinity());
}

TEST(GenericAStar, StopPredicateIsPolledEveryCheckInterval) {
  BasicAStarWorkspace<double> ws;
  const TenthsLine line{1000, 700};
  const std::uint32_t start = 0;
  AStarBudget b;
  int calls = 0;
  b.stop = [&calls] { return ++calls >= 3; };
  b.check_interval = 5;
  const auto r = ws.search(line, std::span<const std::uint32_t>(&start, 1), b);
  EXPECT_EQ(r.outcome, AStarOutcome::Cancelled);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.expansions, 15u);
}

namespace {

// An open 8-connected grid (costs 1 and sqrt 2): many entries tie in f and g.
struct OpenGrid {
  int w, h;
  std::uint32_t target;
  std::size_t stateCount() const { return static_cast<std::size_t>(w * h); }
  double heuristic(std::uint32_t s) const {
    const int dx = std::abs(static_cast<int>(s) % w - static_cast<int>(target) % w);
    const int dy = std::abs(static_cast<int>(s) / w - static_cast<int>(target) / w);
    return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
  }
  bool isGoal(std::uint32_t s) const { return s == target; }
  template <class Emit>
  void expand(std::uint32_t s, Emit&& emit) const {
    const int x = static_cast<int>(s) % w, y = static_cast<int>(s) / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx != 0 || dy != 0) && x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h)
          emit(static_cast<std::uint32_t>((y + dy) * w + x + dx),
               dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
  }
};

}  // namespace

TEST(GenericAStar, BothOpenListsFindTheOptimum) {
  BasicAStarWorkspace<double, OpenList::SiftDown> sift;
  BasicAStarWorkspace<double, OpenList::StdHeap> std_heap;
  for (std::uint32_t target : {0u, 17u, 399u, 250u}) {
    const OpenGrid grid{20, 20, target};
    const std::uint32_t start = 210;
    const auto a = sift.search(grid, std::span<const std::uint32_t>(&start, 1), AStarBudget{});
    const auto b = std_heap.search(grid, std::span<const std::uint32_t>(&start, 1), AStarBudget{});
    ASSERT_EQ(a.outcome, AStarOutcome::Found);
    ASSERT_EQ(b.outcome, AStarOutcome::Found);
    EXPECT_NEAR(a.cost, grid.heuristic(start), 1e-9);
    EXPECT_NEAR(b.cost, grid.heuristic(start), 1e-9);
  }
}
