// The heuristic's pieces: the two-queue distance field (grid/distance_field.hpp, the one solver
// of the grid searches) equals a plain heap Dijkstra written here, and the free-space table is
// window-independent (its margin suffices) and a lower bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include "planning/heuristic.hpp"
#include "planning/lattice.hpp"
#include "sitenav/grid/route_search.hpp"

namespace sitenav {
namespace {

// 8-connected Dijkstra with a binary heap, no corner cutting: the reference.
std::vector<double> heapDijkstra(const GridMap& m, Cell src) {
  const int w = m.width(), h = m.height();
  std::vector<double> d(m.cellCount(), std::numeric_limits<double>::infinity());
  if (m.occupied(src)) return d;
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<>> open;
  d[m.index(src.i, src.j)] = 0.0;
  open.push({0.0, static_cast<int>(m.index(src.i, src.j))});
  const auto free = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < w && j < h && !m.occupied({i, j});
  };
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[static_cast<std::size_t>(u)]) continue;
    const int ui = u % w, uj = u / w;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !free(ui + di, uj + dj)) continue;
        if (di != 0 && dj != 0 && (!free(ui + di, uj) || !free(ui, uj + dj))) continue;
        const double nd = du + ((di != 0 && dj != 0) ? std::sqrt(2.0) : 1.0);
        const std::size_t v = m.index(ui + di, uj + dj);
        if (nd < d[v]) {
          d[v] = nd;
          open.push({nd, static_cast<int>(v)});
        }
      }
  }
  return d;
}

TEST(Heuristic, TwoQueueFieldEqualsAHeapDijkstraAndRouteSearchUsesIt) {
  std::mt19937 rng(77);
  TwoQueueDistanceField tq;
  PaddedMask mask;
  std::vector<float> a, b;
  std::size_t reachable_total = 0;
  for (int t = 0; t < 300; ++t) {
    const int w = 1 + static_cast<int>(rng() % 60), h = 1 + static_cast<int>(rng() % 60);
    GridMap m(w, h, 1.0);
    const double density = (rng() % 40) / 100.0;
    std::bernoulli_distribution occ(density);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) m.set(i, j, occ(rng));
    const Cell src{static_cast<int>(rng() % static_cast<unsigned>(w)),
                   static_cast<int>(rng() % static_cast<unsigned>(h))};
    RouteSearch rs(m);
    const std::size_t settled = rs.distanceField(src, a);
    mask.assign(m);
    tq.compute(mask, mask.index(src.i, src.j), b);
    const std::vector<double> ref = heapDijkstra(m, src);
    std::size_t reachable = 0;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const double x = ref[m.index(i, j)];
        const float y = b[mask.index(i, j)];
        ASSERT_EQ(a[m.index(i, j)], y) << t << " " << i << "," << j;  // the same solver
        if (std::isinf(x)) {
          ASSERT_TRUE(std::isinf(y)) << t << " " << i << "," << j;
        } else {
          ASSERT_NEAR(x, y, 1e-4 * (1.0 + x)) << t << " " << i << "," << j;
          ++reachable;
        }
      }
    ASSERT_EQ(settled, reachable) << t;
    reachable_total += reachable;
  }
  EXPECT_GT(reachable_total, 100000u);
}

TEST(Heuristic, BoundedFieldIsExactBelowTheBoundAndClampedAbove) {
  GridMap m(50, 40, 1.0);
  for (int j = 5; j < 35; ++j) m.set(25, j, true);
  m.set(10, 30, true);
  PaddedMask mask;
  mask.assign(m);
  TwoQueueDistanceField tq;
  std::vector<float> full, bounded;
  const std::size_t src = mask.index(5, 20);
  tq.compute(mask, src, full);
  const float K = 23.5f;
  tq.compute(mask, src, bounded, K);
  std::size_t exact = 0;
  for (std::size_t c = 0; c < full.size(); ++c) {
    if (full[c] <= K) {
      ASSERT_FLOAT_EQ(bounded[c], full[c]) << c;
      ++exact;
    } else {
      ASSERT_FLOAT_EQ(bounded[c], K) << c;  // a lower bound of the true (larger or infinite) value
    }
  }
  EXPECT_GT(exact, 200u);
}

TEST(Heuristic, FreeSpaceTableDoesNotDependOnTheWindow) {
  // The default costs and costlier gear changes, turns and reversing (wider manoeuvres).
  PlannerConfig costly;
  costly.gear_change_cost = 60.0;
  costly.turn_cost = 4.0;
  costly.backward_factor = 4.0;
  for (const PlannerConfig& c : {PlannerConfig{}, costly})
    for (int gh : {0, 1, 3, 6}) {
      for (int arr : {1, -1}) {
        // Symmetric (rotated E / NE table) against a direct computation in a larger window.
        const FreeSpaceTable small(c, 4.0, gh, arr, FreeSpaceTable::kMargin);
        const FreeSpaceTable large(c, 4.0, gh, arr, FreeSpaceTable::kMargin + 12, false);
        const int r = FreeSpaceTable::kRadius;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx)
            for (int h = 0; h < 8; ++h)
              for (int gi = 0; gi < 2; ++gi)
                ASSERT_FLOAT_EQ(small.at(dx, dy, h, gi), large.at(dx, dy, h, gi))
                    << gh << " " << arr << " " << dx << "," << dy << " h" << h << " g" << gi;
        // The goal state costs nothing; everything else at least the straight-line block steps.
        EXPECT_FLOAT_EQ(small.at(0, 0, gh, arr > 0 ? 0 : 1), 0.0f);
        EXPECT_GE(small.at(5, 0, gh, 0), 4.0f * 5.0f * 0.999f);
        EXPECT_FLOAT_EQ(small.at(r + 1, 0, 0, 0), 0.0f) << "outside the radius: no information";
        const auto cached = FreeSpaceTable::get(c, 4.0, gh, arr);
        EXPECT_FLOAT_EQ(cached->at(3, -2, 5, 1), small.at(3, -2, 5, 1));
      }
    }
  // Turning around in place costs maneuvers: the opposite heading at the goal block is
  // expensive (gear changes or a loop), which the block distance field cannot see.
  const FreeSpaceTable t(PlannerConfig{}, 4.0, 0, 1, FreeSpaceTable::kMargin);
  EXPECT_GT(t.at(0, 0, 4, 0), 20.0f);
}

// FreeSpaceTables computes a table when first asked for and then hands out the same one: for the
// four goal headings of a parity and an arrival gear, and for the same costs asked again; other
// costs or block lengths get their own. The kept tables equal a fresh computation.
TEST(Heuristic, FreeSpaceTablesAreComputedOnceAndKept) {
  FreeSpaceTables tables;
  const SearchConfig d;
  for (int gh = 0; gh < 8; ++gh)
    for (int arr : {1, -1}) {
      const auto kept = tables.get(d, 4.0, gh, arr);
      EXPECT_EQ(&kept->values(), &tables.get(d, 4.0, gh & 1, arr)->values());
      const FreeSpaceTable now(d, 4.0, gh, arr, FreeSpaceTable::kMargin);
      const int r = FreeSpaceTable::kRadius;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          for (int h = 0; h < 8; ++h)
            for (int gi = 0; gi < 2; ++gi)
              ASSERT_EQ(kept->at(dx, dy, h, gi), now.at(dx, dy, h, gi))
                  << gh << " " << arr << " " << dx << "," << dy;
    }
  EXPECT_NE(&tables.get(d, 4.0, 0, 1)->values(), &tables.get(d, 4.0, 0, -1)->values());
  EXPECT_NE(&tables.get(d, 4.0, 0, 1)->values(), &tables.get(d, 3.0, 0, 1)->values());
  SearchConfig other = d;
  other.turn_cost = 2.5;
  const auto t = tables.get(other, 4.0, 0, 1);
  EXPECT_EQ(t->at(2, 3, 1, 0),
            FreeSpaceTable(other, 4.0, 0, 1, FreeSpaceTable::kMargin).at(2, 3, 1, 0));
  EXPECT_NE(t->at(2, 3, 1, 0), tables.get(d, 4.0, 0, 1)->at(2, 3, 1, 0));
}

// The table is the exact free-space cost-to-go: at every state whose successors stay inside the
// radius it satisfies Bellman's equation over the lattice motions (a check of the search that
// does not repeat it).
TEST(Heuristic, FreeSpaceTableSatisfiesBellmansEquation) {
  for (const bool backward : {true, false}) {
    PlannerConfig c;
    c.allow_backward = backward;
    const double block = 4.0;
    const lattice::Costs costs(c, block);
    const FreeSpaceTable t(c, block, 1, 1, FreeSpaceTable::kMargin, false);
    constexpr double kScale = 1.0 - 1e-5;  // the stored values are shrunk by this (a strict bound)
    const int r = FreeSpaceTable::kRadius - 1;
    std::size_t checked = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        for (int h = 0; h < 8; ++h)
          for (int gi = 0; gi < (backward ? 2 : 1); ++gi) {
            if (dx == 0 && dy == 0 && h == 1 && gi == 0) continue;  // the goal state
            double best = std::numeric_limits<double>::infinity();
            for (int g : {1, -1}) {
              if (g < 0 && !backward) continue;
              for (int turn = -1; turn <= 1; ++turn) {
                const lattice::Motion m{static_cast<std::int8_t>(g),
                                        static_cast<std::int8_t>(turn)};
                const int nh = lattice::turnHeading(h, turn);
                const int nx = dx + g * lattice::kStepX[static_cast<std::size_t>(nh)];
                const int ny = dy + g * lattice::kStepY[static_cast<std::size_t>(nh)];
                const float next = t.at(nx, ny, nh, g > 0 ? 0 : 1);
                const bool is_goal = nx == 0 && ny == 0 && nh == 1 && g > 0;
                if (next == 0.0f && !is_goal) continue;  // unreachable from there
                best = std::min(best, kScale * costs.motion(gi == 0 ? 1 : -1, m, h) + next);
              }
            }
            const float v = t.at(dx, dy, h, gi);
            if (v == 0.0f) continue;  // no information (unreachable inside the window)
            ASSERT_NEAR(v, best, 1e-3 * (1.0 + best)) << dx << "," << dy << " h" << h << " g" << gi;
            ++checked;
          }
    EXPECT_GT(checked, 2800u);
  }
}

// The tables are the same, bit for bit, as those of the whole-window Dial search before the
// mirror-symmetric half-window search (issue 28): FNV-1a hashes of the float bits of the 16
// tables (goal headings 0..7 computed directly, both arrival gears) of each cost set, recorded
// with the library before the change (the defaults at Thor's 4 m blocks and other block lengths,
// costlier and free turns and gear changes, cheap reversing, forward only, and a gear change of
// 100 000 blocks that takes the heap instead of the buckets).
TEST(Heuristic, FreeSpaceTablesEqualThoseOfTheWholeWindowSearch) {
  struct Case {
    double block, backward, turn, gear;
    bool allow_backward;
    std::uint64_t hash;
  };
  const Case cases[] = {
      {4, 2, 1, 20, true, 0xf4487ec69a1655d7ull},  {0.5, 2, 1, 20, true, 0x8828fc72732b510bull},
      {1, 2, 1, 20, true, 0xac979c274522b0efull},  {3, 2, 1, 20, true, 0x81e9228de0137e37ull},
      {12, 2, 1, 20, true, 0x3752c173350dcaebull}, {4, 4, 4, 60, true, 0xb78deea3442bb643ull},
      {4, 1, 2.5, 5, true, 0x8389c89a553e458bull}, {2, 0.5, 0, 0, true, 0xb5b3cd857c4ecb6bull},
      {4, 2, 1, 20, false, 0x4a396b085b01765full}, {0.05, 2, 1, 5000, true, 0x116a7cc8b4e87823ull},
  };
  for (const Case& k : cases) {
    SearchConfig c;
    c.backward_factor = k.backward;
    c.turn_cost = k.turn;
    c.gear_change_cost = k.gear;
    c.allow_backward = k.allow_backward;
    std::uint64_t h = 1469598103934665603ull;
    for (int gh = 0; gh < 8; ++gh)
      for (int arr : {1, -1}) {
        const FreeSpaceTable t(c, k.block, gh, arr, FreeSpaceTable::kMargin, false);
        for (float f : t.values()) {
          std::uint32_t bits = 0;
          std::memcpy(&bits, &f, sizeof bits);
          for (int i = 0; i < 4; ++i) {
            h ^= (bits >> (8 * i)) & 0xffu;
            h *= 1099511628211ull;
          }
        }
      }
    EXPECT_EQ(h, k.hash) << "block " << k.block << " backward " << k.backward << " turn " << k.turn
                         << " gear " << k.gear << " allow_backward " << k.allow_backward;
  }
}

}  // namespace
}  // namespace sitenav
