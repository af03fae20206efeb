// Optimality of the lattice A* (issue 3 "Must show"): on seeded random small maps the planner's
// cost equals a brute-force Dijkstra over the same lattice (written here again from the motion
// rules of docs/PLANNING.md), including the sector-rule overlay and both alternate goals; no-path
// cases agree; every returned state is free in the query's block map and
// consecutive states are joined by a legal motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "planning/sector_rule.hpp"
#include "planning/trivial_planner.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/block_map.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planning_map.hpp"

namespace sitenav {
namespace {

constexpr int kCompass[8][2] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

struct Move {
  int bx, by, h, gear;
  double cost;
};

// All legal motions from (bx, by, h, gear) on `blocks`, straight from the docs/PLANNING.md text.
std::vector<Move> children(const GridMap& blocks, const PlannerConfig& c, double L, int bx, int by,
                           int h, int gear) {
  std::vector<Move> out;
  for (int mg : {1, -1}) {
    if (mg < 0 && !c.allow_backward) continue;
    for (int turn : {0, 1, -1}) {
      const int nh = ((h + turn) % 8 + 8) % 8;
      const int dx = mg * kCompass[nh][0], dy = mg * kCompass[nh][1];
      if (blocks.occupied(bx + dx, by + dy)) continue;
      const bool diag = dx != 0 && dy != 0;
      if (diag && (blocks.occupied(bx + dx, by) || blocks.occupied(bx, by + dy))) continue;
      double cost = (diag ? L * std::sqrt(2.0) : L) * (mg > 0 ? 1.0 : c.backward_factor);
      if (turn != 0) cost += c.turn_cost;
      if (gear != 0 && gear != mg) cost += c.gear_change_cost;
      out.push_back({bx + dx, by + dy, nh, mg, cost});
    }
  }
  return out;
}

// Dijkstra over (block, heading, gear in {0, +1, -1}) from the gear-less start state to the
// state (goal block, goal heading, arrival gear); the start itself counts when block and heading
// match. Returns +inf when unreachable.
double bruteForce(const GridMap& blocks, const PlannerConfig& c, double L, Cell s, int sh, Cell g,
                  int gh, int arrival) {
  if (s == g && sh == gh) return 0.0;
  const int w = blocks.width(), hgt = blocks.height();
  auto id = [&](int bx, int by, int h, int gear) {
    return ((by * w + bx) * 8 + h) * 3 + (gear == 0 ? 0 : (gear > 0 ? 1 : 2));
  };
  std::vector<double> dist(static_cast<std::size_t>(w * hgt * 24), INFINITY);
  using Q = std::pair<double, int>;
  std::priority_queue<Q, std::vector<Q>, std::greater<>> pq;
  dist[static_cast<std::size_t>(id(s.i, s.j, sh, 0))] = 0.0;
  pq.push({0.0, id(s.i, s.j, sh, 0)});
  while (!pq.empty()) {
    const auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    const int gi = u % 3, h = (u / 3) % 8, cell = u / 24;
    const int bx = cell % w, by = cell / w;
    const int gear = gi == 0 ? 0 : (gi == 1 ? 1 : -1);
    if (bx == g.i && by == g.j && h == gh && gear == arrival) return d;
    for (const Move& m : children(blocks, c, L, bx, by, h, gear)) {
      const int v = id(m.bx, m.by, m.h, m.gear);
      if (d + m.cost < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = d + m.cost;
        pq.push({d + m.cost, v});
      }
    }
  }
  return INFINITY;
}

int nearest8(double yaw) {
  int h = static_cast<int>(std::lround(normalizeAngle(yaw) / (kPi / 4.0)));
  return ((h % 8) + 8) % 8;
}

struct Expected {
  double total = INFINITY;  // lattice + approach
  double lattice = INFINITY;
};

// The reference answer for one arrival gear, or +inf when that arrival is unusable.
Expected reference(const PlanningMap& pm, const PlannerConfig& c, const Pose2& s, const Pose2& g,
                   Gear arr) {
  Expected e;
  const double approach = c.approach_distance.value_or(2.0 * pm.blockLength());
  const Vec2 alt = g.position() - sign(arr) * approach * g.heading();
  if (!pm.grown().inside(pm.grown().worldToCell(alt)) || pm.grown().occupiedAt(alt) ||
      !segmentFree(pm.grown(), alt, g.position()))
    return e;
  GridMap q;
  buildQueryBlocks(pm, {}, s.position(), alt, q);
  e.lattice = bruteForce(q, c, pm.blockLength(), blockOfPosition(pm, s.position()), nearest8(s.yaw),
                         blockOfPosition(pm, alt), nearest8(g.yaw), sign(arr));
  e.total = e.lattice + approach * (arr == Gear::Forward ? 1.0 : c.backward_factor);
  return e;
}

// Every state free in the query's block map, consecutive states joined by a legal motion whose
// costs add up to the reported cost; start and end states as required.
void checkPath(const PlanningMap& pm, const PlannerConfig& c, const Pose2& s, const Pose2& g,
               const LatticePlanResult& r, const std::string& ctx) {
  const double approach = c.approach_distance.value_or(2.0 * pm.blockLength());
  const Gear arr = r.stats.arrival;
  const Vec2 alt = g.position() - sign(arr) * approach * g.heading();
  GridMap q;
  buildQueryBlocks(pm, {}, s.position(), alt, q);
  ASSERT_FALSE(r.states.empty()) << ctx;
  const Cell sb = blockOfPosition(pm, s.position());
  const Cell gb = blockOfPosition(pm, alt);
  EXPECT_EQ(r.states.front().bx, sb.i) << ctx;
  EXPECT_EQ(r.states.front().by, sb.j) << ctx;
  EXPECT_EQ(r.states.front().heading, nearest8(s.yaw)) << ctx;
  EXPECT_EQ(r.states.front().gear, 0) << ctx;
  EXPECT_EQ(r.states.back().bx, gb.i) << ctx;
  EXPECT_EQ(r.states.back().by, gb.j) << ctx;
  EXPECT_EQ(r.states.back().heading, nearest8(g.yaw)) << ctx;
  if (r.states.size() > 1) {
    EXPECT_EQ(r.states.back().gear, sign(arr)) << ctx;
  }
  double cost = 0.0;
  for (std::size_t n = 0; n < r.states.size(); ++n) {
    const LatticeState& st = r.states[n];
    EXPECT_FALSE(q.occupied(st.bx, st.by)) << ctx << " state " << n;
    if (n == 0) continue;
    const LatticeState& pr = r.states[n - 1];
    bool legal = false;
    for (const Move& m : children(q, c, pm.blockLength(), pr.bx, pr.by, pr.heading, pr.gear))
      if (m.bx == st.bx && m.by == st.by && m.h == st.heading && m.gear == st.gear) {
        legal = true;
        cost += m.cost;
      }
    EXPECT_TRUE(legal) << ctx << " motion into state " << n;
  }
  EXPECT_NEAR(cost, r.stats.cost, 1e-3 * (1.0 + cost)) << ctx;
  ASSERT_FALSE(r.segments.empty()) << ctx;
  EXPECT_EQ(r.segments.front().waypoints.front().x, s.x) << ctx;
  EXPECT_EQ(r.segments.front().waypoints.front().y, s.y) << ctx;
  EXPECT_EQ(r.segments.back().waypoints.back().x, g.x) << ctx;
  EXPECT_EQ(r.segments.back().waypoints.back().y, g.y) << ctx;
  EXPECT_DOUBLE_EQ(r.segments.back().waypoints.back().yaw, normalizeAngle(g.yaw)) << ctx;
  EXPECT_EQ(r.segments.back().direction, arr) << ctx;
}

TEST(LatticeOptimality, EqualsBruteForceDijkstraOnSeededRandomMaps) {
  const unsigned seed = std::getenv("SITENAV_SEED")
                            ? static_cast<unsigned>(std::atoi(std::getenv("SITENAV_SEED")))
                            : 20261214u;
  const int cases = std::getenv("SITENAV_CASES") ? std::atoi(std::getenv("SITENAV_CASES")) : 600;
  std::mt19937 rng(seed);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  int found = 0, none = 0, sector_cases = 0;
  for (int t = 0; t < cases; ++t) {
    const int k = 1 + pick(3);
    const int bw = 8 + pick(9), bh = 8 + pick(9);
    GridMap m(bw * k - pick(k), bh * k - pick(k), 1.0);  // ragged edges: partial edge blocks
    const double density = uni(0.0, 0.15);
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) m.set(i, j, uni(0, 1) < density);
    const int rects = pick(4);
    for (int r = 0; r < rects; ++r) {
      const int i0 = pick(m.width()), j0 = pick(m.height());
      const int i1 = std::min(m.width() - 1, i0 + pick(6)),
                j1 = std::min(m.height() - 1, j0 + pick(6));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) m.set(i, j, true);
    }
    PlannerConfig c;
    c.block_size_cells = k;
    c.growth_cells = 0;
    // Cost sets: the defaults, cheap and dear reversing, free and dear turns, no gear-change
    // cost (each set builds its own free-space heuristic tables, so the list is kept short).
    struct CostSet {
      double bf, turn, gear;
    };
    constexpr CostSet kSets[] = {{2.0, 1.0, 20.0}, {1.0, 0.0, 0.0}, {3.0, 0.5, 5.0},
                                 {1.5, 3.0, 20.0}, {1.0, 1.0, 5.0}, {2.0, 0.0, 0.0}};
    const CostSet& cs = kSets[pick(6)];
    c.backward_factor = cs.bf;
    c.turn_cost = cs.turn;
    c.gear_change_cost = cs.gear;
    c.allow_backward = pick(10) != 0;
    if (pick(3) == 0) c.approach_distance = static_cast<double>(pick(3) * k);
    const PlanningMap pm(m, VehicleParams{}, c);
    auto freePose = [&]() {
      for (;;) {
        const int i = pick(m.width()), j = pick(m.height());
        if (m.occupied(i, j)) continue;
        return Pose2{i + uni(0.01, 0.99), j + uni(0.01, 0.99), uni(-kPi, kPi)};
      }
    };
    if (m.occupiedCount() + 2 >= m.cellCount()) continue;
    const Pose2 s = freePose(), g = freePose();
    if (pm.blocks().occupied(blockOfPosition(pm, s.position()))) ++sector_cases;
    const std::string ctx = "case " + std::to_string(t) + " seed " + std::to_string(seed);
    QueryOptions o;
    o.disable_trivial = true;
    // Each arrival forced, then both (the cheaper kept).
    Expected best;
    for (Gear arr : {Gear::Forward, Gear::Backward}) {
      if (arr == Gear::Backward && !c.allow_backward) continue;
      o.arrival = arr;
      const Expected e = reference(pm, c, s, g, arr);
      const auto r = planLattice(pm, c, s, g, o);
      ASSERT_NE(r.status, PlanStatus::BudgetExhausted) << ctx;
      ASSERT_NE(r.status, PlanStatus::InvalidInput) << ctx << " " << r.message;
      if (std::isinf(e.total)) {
        EXPECT_EQ(r.status, PlanStatus::NoPath) << ctx << " " << toString(arr) << " " << r.message;
      } else {
        ASSERT_EQ(r.status, PlanStatus::Ok) << ctx << " " << toString(arr) << " " << r.message;
        EXPECT_NEAR(r.stats.cost, e.lattice, 1e-3 * (1.0 + e.lattice))
            << ctx << " " << toString(arr);
        checkPath(pm, c, s, g, r, ctx + " " + toString(arr));
      }
      if (e.total < best.total) best = e;
    }
    o.arrival.reset();
    const auto r = planLattice(pm, c, s, g, o);
    if (std::isinf(best.total)) {
      EXPECT_EQ(r.status, PlanStatus::NoPath) << ctx;
      ++none;
    } else {
      ASSERT_EQ(r.status, PlanStatus::Ok) << ctx << " " << r.message;
      EXPECT_NEAR(r.stats.cost + r.stats.approach_cost, best.total, 1e-3 * (1.0 + best.total))
          << ctx;
      checkPath(pm, c, s, g, r, ctx + " both");
      ++found;
    }
  }
  std::printf("cases %d: found %d, no path %d, start in an occupied block %d\n", cases, found, none,
              sector_cases);
  // The random set must exercise both outcomes and the sector rule.
  EXPECT_GT(found, cases / 4);
  EXPECT_GT(none, 5);
  EXPECT_GT(sector_cases, 20);
}

}  // namespace
}  // namespace sitenav
