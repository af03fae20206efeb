// Unit tests of the planner's pieces: the Fig. 3 transition table, the generic A*, the sector
// rule (Fig. 4), the straight-line check, and post-processing (Fig. 7).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "grid/astar.hpp"
#include "planning/lattice.hpp"
#include "planning/post_process.hpp"
#include "planning/sector_rule.hpp"
#include "planning/trivial_planner.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/stop_condition.hpp"

namespace sitenav {
namespace {

// ---- Fig. 3 / docs/PLANNING.md: the whole transition table, written out by hand
// ---------------------- For each heading: the six children (forward straight, left, right;
// backward straight, left, right) as block offset and new heading. Forward moves along the new
// heading, backward against.
struct Child {
  int dx, dy, h;
};
const std::map<int, std::vector<Child>> kFig3 = {
    // E: F->E(1,0) NE(1,1) SE(1,-1); B->E(-1,0) NE(-1,-1) SE(-1,1)
    {0, {{1, 0, 0}, {1, 1, 1}, {1, -1, 7}, {-1, 0, 0}, {-1, -1, 1}, {-1, 1, 7}}},
    // NE: F->NE(1,1) N(0,1) E(1,0); B->NE(-1,-1) N(0,-1) E(-1,0)
    {1, {{1, 1, 1}, {0, 1, 2}, {1, 0, 0}, {-1, -1, 1}, {0, -1, 2}, {-1, 0, 0}}},
    // N: F->N(0,1) NW(-1,1) NE(1,1); B->N(0,-1) NW(1,-1) NE(-1,-1)
    {2, {{0, 1, 2}, {-1, 1, 3}, {1, 1, 1}, {0, -1, 2}, {1, -1, 3}, {-1, -1, 1}}},
    // NW: F->NW(-1,1) W(-1,0) N(0,1); B->NW(1,-1) W(1,0) N(0,-1)
    {3, {{-1, 1, 3}, {-1, 0, 4}, {0, 1, 2}, {1, -1, 3}, {1, 0, 4}, {0, -1, 2}}},
    // W: F->W(-1,0) SW(-1,-1) NW(-1,1); B->W(1,0) SW(1,1) NW(1,-1)
    {4, {{-1, 0, 4}, {-1, -1, 5}, {-1, 1, 3}, {1, 0, 4}, {1, 1, 5}, {1, -1, 3}}},
    // SW: F->SW(-1,-1) S(0,-1) W(-1,0); B->SW(1,1) S(0,1) W(1,0)
    {5, {{-1, -1, 5}, {0, -1, 6}, {-1, 0, 4}, {1, 1, 5}, {0, 1, 6}, {1, 0, 4}}},
    // S: F->S(0,-1) SE(1,-1) SW(-1,-1); B->S(0,1) SE(-1,1) SW(1,1)
    {6, {{0, -1, 6}, {1, -1, 7}, {-1, -1, 5}, {0, 1, 6}, {-1, 1, 7}, {1, 1, 5}}},
    // SE: F->SE(1,-1) E(1,0) S(0,-1); B->SE(-1,1) E(-1,0) S(0,1)
    {7, {{1, -1, 7}, {1, 0, 0}, {0, -1, 6}, {-1, 1, 7}, {-1, 0, 0}, {0, 1, 6}}},
};

TEST(LatticeTable, AllHeadingsAndGearsMatchFig3) {
  PlannerConfig cfg;
  cfg.backward_factor = 2.5;
  cfg.turn_cost = 1.5;
  cfg.gear_change_cost = 17.0;
  const double L = 4.0;
  const lattice::Costs costs(cfg, L);
  for (int h = 0; h < 8; ++h) {
    const auto& expect = kFig3.at(h);
    for (int gear : {0, 1, -1}) {
      const LatticeState s{10, 20, static_cast<std::int8_t>(h), static_cast<std::int8_t>(gear)};
      for (int m = 0; m < 6; ++m) {
        const auto& mo = lattice::kMotions[static_cast<std::size_t>(m)];
        const LatticeState c = lattice::apply(s, mo);
        const Child& e = expect[static_cast<std::size_t>(m)];
        SCOPED_TRACE("h=" + std::to_string(h) + " gear=" + std::to_string(gear) +
                     " m=" + std::to_string(m));
        EXPECT_EQ(c.bx, 10 + e.dx);
        EXPECT_EQ(c.by, 20 + e.dy);
        EXPECT_EQ(c.heading, e.h);
        EXPECT_EQ(c.gear, m < 3 ? 1 : -1);
        const bool diag = e.dx != 0 && e.dy != 0;
        double want = diag ? L * std::sqrt(2.0) : L;
        if (m >= 3) want *= cfg.backward_factor;
        if (e.h != h) want += cfg.turn_cost;
        if (gear != 0 && gear != (m < 3 ? 1 : -1)) want += cfg.gear_change_cost;
        EXPECT_NEAR(costs.motion(gear, mo, h), want, 1e-12);
      }
    }
  }
}

TEST(LatticeTable, DiagonalStepNeedsBothOrthogonalNeighboursFree) {
  GridMap b(5, 5, 4.0);
  const LatticeState s{2, 2, 1, 1};  // heading NE
  EXPECT_TRUE(lattice::motionFree(b, s, {1, 0}));
  b.set(3, 2, true);  // east neighbour
  EXPECT_FALSE(lattice::motionFree(b, s, {1, 0}));
  EXPECT_TRUE(lattice::motionFree(b, s, {1, 1}));    // N step is orthogonal
  EXPECT_FALSE(lattice::motionFree(b, s, {1, -1}));  // E step into the occupied block
  b.set(3, 2, false);
  b.set(1, 2, true);  // west neighbour blocks the backward diagonal to SW
  EXPECT_FALSE(lattice::motionFree(b, s, {-1, 0}));
  EXPECT_TRUE(lattice::motionFree(b, s, {1, 0}));
  EXPECT_FALSE(lattice::motionFree(GridMap(1, 1, 1.0), LatticeState{0, 0, 0, 1}, {1, 0}));  // edge
}

TEST(LatticeTable, NearestHeadingAndYaw) {
  EXPECT_EQ(lattice::nearestHeading(0.0), 0);
  EXPECT_EQ(lattice::nearestHeading(deg2rad(44.0)), 1);
  EXPECT_EQ(lattice::nearestHeading(deg2rad(-44.0)), 7);
  EXPECT_EQ(lattice::nearestHeading(kPi), 4);
  EXPECT_EQ(lattice::nearestHeading(-kPi + 0.01), 4);
  EXPECT_EQ(lattice::nearestHeading(deg2rad(-100.0)), 6);
  EXPECT_EQ(lattice::nearestHeading(deg2rad(7 * 360.0 + 91.0)), 2);
  for (int h = 0; h < 8; ++h) EXPECT_EQ(lattice::nearestHeading(lattice::headingYaw(h)), h);
  EXPECT_DOUBLE_EQ(lattice::headingYaw(4), kPi);
}

// ---- generic A* on a tiny explicit graph ---------------------------------------------------
struct LineGraph {  // states 0..n-1 on a line, edges i -> i+1 cost 1, i -> i+2 cost 2.5
  std::size_t n;
  std::uint32_t target;
  std::size_t stateCount() const { return n; }
  float heuristic(std::uint32_t s) const {
    return s <= target ? static_cast<float>(target - s) : std::numeric_limits<float>::infinity();
  }
  bool isGoal(std::uint32_t s) const { return s == target; }
  template <class Emit>
  void expand(std::uint32_t s, Emit&& emit) const {
    if (s + 1 < n) emit(s + 1, 1.0f);
    if (s + 2 < n) emit(s + 2, 2.5f);
  }
};

TEST(GenericAStar, FindsOptimumAndHonoursBudgetsAndCancel) {
  AStarWorkspace ws;
  const LineGraph g{100, 60};
  const std::uint32_t start = 0;
  AStarBudget b;
  auto r = ws.search(g, std::span<const std::uint32_t>(&start, 1), b);
  ASSERT_EQ(r.outcome, AStarOutcome::Found);
  EXPECT_FLOAT_EQ(r.cost, 60.0f);
  std::vector<std::uint32_t> path;
  ws.extractPath(r.goal, path);
  ASSERT_EQ(path.size(), 61u);
  EXPECT_EQ(path.front(), 0u);
  EXPECT_EQ(path.back(), 60u);
  // The workspace is reused: a second search gives the same answer.
  r = ws.search(g, std::span<const std::uint32_t>(&start, 1), b);
  EXPECT_EQ(r.outcome, AStarOutcome::Found);
  b.max_expansions = 10;
  EXPECT_EQ(ws.search(g, std::span<const std::uint32_t>(&start, 1), b).outcome,
            AStarOutcome::BudgetExhausted);
  b = {};
  int calls = 0;
  const StopCondition cancel([&] { return ++calls >= 2; });
  b.stop = std::cref(cancel);
  b.check_interval = 4;
  r = ws.search(g, std::span<const std::uint32_t>(&start, 1), b);
  EXPECT_EQ(r.outcome, AStarOutcome::Cancelled);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.expansions, 8u);
  b = {};
  b.max_time_s = 1e-12;
  b.check_interval = 1;
  EXPECT_EQ(ws.search(g, std::span<const std::uint32_t>(&start, 1), b).outcome,
            AStarOutcome::BudgetExhausted);
  // Cost bound below the optimum: proved no cheaper path.
  EXPECT_EQ(ws.search(g, std::span<const std::uint32_t>(&start, 1), AStarBudget{}, 59.0f).outcome,
            AStarOutcome::NoPath);
  const LineGraph unreachable{100, 200};
  EXPECT_EQ(
      ws.search(unreachable, std::span<const std::uint32_t>(&start, 1), AStarBudget{}).outcome,
      AStarOutcome::NoPath);
}

// ---- Fig. 4: the sector rule --------------------------------------------------------------
TEST(SectorRule, MovesPatchObstaclesToTheNeighbourBlocks) {
  // 5x5 blocks of 5x5 cells; the position is the centre of cell (12, 12), the middle of block (2,
  // 2).
  GridMap fine(25, 25, 1.0);
  fine.set(14, 12, true);  // east of the position
  fine.set(10, 14, true);  // north-west (dx = -2, dy = +2)
  fine.set(12, 10, true);  // south
  fine.set(14, 13, true);  // dx = 2, dy = 1: 26.6 degrees -> north-east sector
  PlannerConfig cfg;
  cfg.block_size_cells = 5;
  cfg.growth_cells = 0;
  const PlanningMap pm(fine, VehicleParams{}, cfg);
  ASSERT_TRUE(pm.blocks().occupied(2, 2));
  const GridMap before = pm.blocks();
  GridMap q;
  buildQueryBlocks(pm, {}, Vec2(12.5, 12.5), Vec2(22.5, 22.5), q);
  EXPECT_EQ(pm.blocks(), before) << "the shared block map must not change";
  EXPECT_FALSE(q.occupied(2, 2)) << "the position's block is freed";
  EXPECT_TRUE(q.occupied(3, 2));   // E
  EXPECT_TRUE(q.occupied(3, 3));   // NE
  EXPECT_TRUE(q.occupied(1, 3));   // NW
  EXPECT_TRUE(q.occupied(2, 1));   // S
  EXPECT_FALSE(q.occupied(2, 3));  // N
  EXPECT_FALSE(q.occupied(1, 2));  // W
  EXPECT_FALSE(q.occupied(1, 1));  // SW
  EXPECT_FALSE(q.occupied(3, 1));  // SE
  int occupied = 0;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) occupied += q.occupied(i, j) ? 1 : 0;
  EXPECT_EQ(occupied, 4);
}

TEST(SectorRule, FreeBlockIsLeftAloneAndBlockedBlocksApply) {
  GridMap fine(20, 20, 1.0);
  PlannerConfig cfg;
  cfg.block_size_cells = 4;
  cfg.growth_cells = 0;
  const PlanningMap pm(fine, VehicleParams{}, cfg);
  GridMap q;
  buildQueryBlocks(pm, {Cell{3, 3}, Cell{0, 0}}, Vec2(1.5, 1.5), Vec2(10.0, 10.0), q);
  EXPECT_TRUE(q.occupied(3, 3));
  EXPECT_FALSE(q.occupied(0, 0)) << "the start block is always free in its own query";
  EXPECT_EQ(applySectorRule(pm.grown(), 4, Vec2(10.0, 10.0), q), 0);
}

TEST(SectorRule, MapEdgeCountsAsOccupied) {
  GridMap fine(10, 10, 1.0);  // 3x3 blocks of 4, the last column/row of blocks reaches outside
  PlannerConfig cfg;
  cfg.block_size_cells = 4;
  cfg.growth_cells = 0;
  const PlanningMap pm(fine, VehicleParams{}, cfg);
  GridMap q = pm.blocks();
  EXPECT_TRUE(q.occupied(2, 1));
  // Position in block (2,1): cells 8..11 x 4..7; cells with i >= 10 are outside -> east sector.
  EXPECT_GE(applySectorRule(pm.grown(), 4, Vec2(8.5, 5.5), q), 1);
  EXPECT_TRUE(q.occupied(3, 1));  // outside anyway
}

// ---- straight-line check --------------------------------------------------------------------
TEST(SegmentFree, ExactTraversalIncludingCorners) {
  GridMap m(10, 10, 1.0);
  m.set(5, 5, true);
  EXPECT_FALSE(segmentFree(m, Vec2(0.5, 5.5), Vec2(9.5, 5.5)));
  EXPECT_TRUE(segmentFree(m, Vec2(0.5, 6.5), Vec2(9.5, 6.5)));
  EXPECT_FALSE(segmentFree(m, Vec2(5.5, 0.5), Vec2(5.5, 9.5)));
  EXPECT_TRUE(segmentFree(m, Vec2(0.5, 0.5), Vec2(4.5, 4.5)));
  EXPECT_FALSE(segmentFree(m, Vec2(0.5, 0.5), Vec2(9.5, 9.5)));
  // A diagonal through the corner between two occupied cells must not slip through.
  GridMap c(4, 4, 1.0);
  c.set(1, 2, true);
  c.set(2, 1, true);
  EXPECT_FALSE(segmentFree(c, Vec2(1.0, 1.0), Vec2(3.0, 3.0)));
  EXPECT_FALSE(segmentFree(c, Vec2(0.5, 0.5), Vec2(3.5, 3.5)));
  // A line that just grazes the occupied cell's row but stays in free cells.
  EXPECT_TRUE(segmentFree(c, Vec2(0.2, 0.5), Vec2(3.8, 0.5)));
  EXPECT_FALSE(segmentFree(c, Vec2(0.5, 0.5), Vec2(12.0, 0.5))) << "leaving the map";
  // Brute-force comparison with dense sampling on random segments.
  std::uint64_t x = 7;
  auto rnd = [&] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  GridMap r(20, 20, 0.5);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) r.set(i, j, rnd() < 0.08);
  for (int t = 0; t < 2000; ++t) {
    const Vec2 a(rnd() * 10.0, rnd() * 10.0), b(rnd() * 10.0, rnd() * 10.0);
    bool free = true;
    for (int s = 0; s <= 4000 && free; ++s) free = !r.occupiedAt(a + (b - a) * (s / 4000.0));
    if (free) {
      // Sampling may miss a cell clipped at a corner; the exact check may only be stricter.
      continue;
    }
    EXPECT_FALSE(segmentFree(r, a, b)) << "sampled hit missed by the traversal, trial " << t;
  }
}

// ---- Fig. 7: post-processing --------------------------------------------------------------
TEST(PostProcess, SimplifiesSplitsAndHandsOverOrientation) {
  GridMap blocks(20, 20, 4.0);
  // start (gear 0) E, forward E x3, forward turn to NE, forward NE, then backward NE x2 (gear
  // change), backward straight, forward again x2.
  const std::vector<LatticeState> s = {{2, 2, 0, 0}, {3, 2, 0, 1}, {4, 2, 0, 1},  {5, 2, 0, 1},
                                       {6, 3, 1, 1}, {7, 4, 1, 1}, {6, 3, 1, -1}, {5, 2, 1, -1},
                                       {6, 3, 1, 1}, {7, 4, 1, 1}};
  const auto kept = simplifyStraightRuns(s);
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 3, 5, 7, 9}));
  const Pose2 start{9.0, 9.5, 0.1}, target{31.0, 20.0, 0.7};
  const auto seg = postProcess(s, blocks, start, target, Gear::Forward);
  ASSERT_EQ(seg.size(), 3u);
  EXPECT_EQ(seg[0].direction, Gear::Forward);
  EXPECT_EQ(seg[1].direction, Gear::Backward);
  EXPECT_EQ(seg[2].direction, Gear::Forward);
  ASSERT_EQ(seg[0].waypoints.size(), 3u);  // start, (5,2), (7,4)
  EXPECT_DOUBLE_EQ(seg[0].waypoints[0].x, start.x);
  EXPECT_DOUBLE_EQ(seg[0].waypoints[0].yaw, start.yaw);
  EXPECT_DOUBLE_EQ(seg[0].waypoints[1].x, 22.0);
  EXPECT_DOUBLE_EQ(seg[0].waypoints[1].y, 10.0);
  EXPECT_DOUBLE_EQ(seg[0].waypoints[1].yaw, 0.0);
  ASSERT_EQ(seg[1].waypoints.size(), 2u);  // (7,4) -> (5,2)
  EXPECT_DOUBLE_EQ(seg[1].waypoints[0].x, seg[0].waypoints.back().x);
  EXPECT_DOUBLE_EQ(seg[1].waypoints[1].x, 22.0);
  ASSERT_EQ(seg[2].waypoints.size(), 3u);  // (5,2) -> (7,4) -> target
  EXPECT_DOUBLE_EQ(seg[2].waypoints.back().x, target.x);
  EXPECT_DOUBLE_EQ(seg[2].waypoints.back().yaw, target.yaw);
  for (std::size_t n = 0; n + 1 < seg.size(); ++n) {
    EXPECT_DOUBLE_EQ(seg[n].waypoints.back().yaw, seg[n + 1].waypoints.front().yaw);
    EXPECT_DOUBLE_EQ(seg[n].waypoints.back().x, seg[n + 1].waypoints.front().x);
    EXPECT_DOUBLE_EQ(seg[n].waypoints.back().y, seg[n + 1].waypoints.front().y);
  }
  // A path of one state is just the approach.
  const auto one = postProcess({{2, 2, 0, 0}}, blocks, start, target, Gear::Backward);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].direction, Gear::Backward);
  EXPECT_EQ(one[0].waypoints.size(), 2u);
}

TEST(PlanningMapDefaults, BlockSizeAndGrowthFromTheMachine) {
  const VehicleParams thor;
  EXPECT_NEAR(thor.minTurningRadius(), 4.85, 0.01);
  EXPECT_EQ(defaultBlockSize(thor, 1.0), 4);
  EXPECT_EQ(defaultBlockSize(thor, 0.5), 8);
  const PlanningMap pm(GridMap(40, 30, 1.0), thor);
  EXPECT_EQ(pm.blockSize(), 4);
  EXPECT_EQ(pm.growth(), 2);  // ceil((1.275 + 0.25) / 1)
  EXPECT_EQ(pm.blocks().width(), 10);
  EXPECT_EQ(pm.blocks().height(), 8);
  EXPECT_DOUBLE_EQ(pm.blockLength(), 4.0);
  PlannerConfig bad;
  bad.block_size_cells = 0;
  EXPECT_THROW(PlanningMap(GridMap(4, 4, 1.0), thor, bad), std::invalid_argument);
  bad = {};
  bad.growth_cells = -1;
  EXPECT_THROW(PlanningMap(GridMap(4, 4, 1.0), thor, bad), std::invalid_argument);
  EXPECT_THROW(PlanningMap(GridMap(), thor), std::invalid_argument);
}

}  // namespace
}  // namespace sitenav
