#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>
#include <utility>

#include "sitenav/grid/route_search.hpp"

using namespace sitenav;

namespace {

constexpr double kSqrt2 = 1.4142135623730951;

/// Textbook Dijkstra straight from the rules (8-connected, costs 1 and sqrt 2, a diagonal step
/// needs both orthogonal neighbours free), double precision: the reference.
std::vector<double> bruteForce(const GridMap& m, Cell s) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(m.cellCount(), inf);
  if (m.occupied(s)) return d;
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[m.index(s.i, s.j)] = 0;
  q.push({0, m.index(s.i, s.j)});
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    const Cell c = m.cellOfIndex(u);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        if (m.occupied(c.i + dx, c.j + dy)) continue;
        if (dx && dy && (m.occupied(c.i + dx, c.j) || m.occupied(c.i, c.j + dy))) continue;
        const std::size_t v = m.index(c.i + dx, c.j + dy);
        const double nd = du + ((dx && dy) ? kSqrt2 : 1.0);
        if (nd < d[v]) {
          d[v] = nd;
          q.push({nd, v});
        }
      }
  }
  return d;
}

GridMap randomMap(std::mt19937& rng, int w, int h, double density) {
  GridMap m(w, h, 1.0);
  std::bernoulli_distribution occ(density);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.set(i, j, occ(rng));
  // Some wall segments with gaps make corridors, corners and long straight runs.
  std::uniform_int_distribution<int> walls(0, 4);
  for (int k = walls(rng); k > 0; --k) {
    const bool horizontal = rng() % 2;
    const int at = static_cast<int>(rng() % static_cast<unsigned>(horizontal ? h : w));
    const int gap = static_cast<int>(rng() % static_cast<unsigned>(horizontal ? w : h));
    for (int t = 0; t < (horizontal ? w : h); ++t)
      if (std::abs(t - gap) > 1) horizontal ? m.set(t, at, true) : m.set(at, t, true);
  }
  return m;
}

Cell randomFree(std::mt19937& rng, const GridMap& m) {
  for (int tries = 0; tries < 1000; ++tries) {
    const Cell c{static_cast<int>(rng() % static_cast<unsigned>(m.width())),
                 static_cast<int>(rng() % static_cast<unsigned>(m.height()))};
    if (!m.occupied(c)) return c;
  }
  return {-1, -1};
}

/// The route is a chain of legal moves from start to goal over free cells whose costs sum to
/// the reported length.
void expectValidRoute(const GridMap& m, const RouteResult& r, Cell a, Cell b) {
  ASSERT_FALSE(r.cells.empty());
  EXPECT_EQ(r.cells.front(), a);
  EXPECT_EQ(r.cells.back(), b);
  double sum = 0;
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    const Cell c = r.cells[k];
    ASSERT_FALSE(m.occupied(c));
    if (k == 0) continue;
    const Cell p = r.cells[k - 1];
    const int dx = c.i - p.i, dy = c.j - p.j;
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx || dy));
    if (dx && dy) {
      ASSERT_FALSE(m.occupied(p.i + dx, p.j) || m.occupied(p.i, p.j + dy)) << "corner cut";
    }
    sum += (dx && dy) ? kSqrt2 : 1.0;
  }
  EXPECT_NEAR(sum, r.length, 1e-9 * (1 + sum));
}

}  // namespace

TEST(RouteSearch, OptimalVersusBruteForceOnSeededRandomGrids) {
  const unsigned seed = 20240601;
  std::mt19937 rng(seed);
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 600; ++trial) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " trial " + std::to_string(trial));
    // Widths across 64-cell word boundaries exercise the bit-parallel jumps.
    const int w = 1 + static_cast<int>(rng() % (trial % 5 == 0 ? 150 : 40));
    const int h = 1 + static_cast<int>(rng() % (trial % 7 == 0 ? 150 : 40));
    const double density = std::uniform_real_distribution<double>(0.0, 0.45)(rng);
    const GridMap m = randomMap(rng, w, h, density);
    const Cell a = randomFree(rng, m);
    if (a.i < 0) continue;
    const auto ref = bruteForce(m, a);
    RouteSearch rs(m);
    std::vector<float> field;
    rs.distanceField(a, field);
    for (int q = 0; q < 4; ++q) {
      const Cell b = randomFree(rng, m);
      const double want = ref[m.index(b.i, b.j)];
      const RouteResult r = rs.findPath(a, b);
      if (std::isinf(want)) {
        EXPECT_EQ(r.status, RouteStatus::Unreachable);
        ++unreachable;
      } else {
        ASSERT_EQ(r.status, RouteStatus::Ok);
        EXPECT_NEAR(r.length, want, 1e-9 * (1 + want));
        expectValidRoute(m, r, a, b);
        ++compared;
      }
    }
    for (std::size_t k = 0; k < ref.size(); ++k) {
      if (std::isinf(ref[k]))
        ASSERT_EQ(field[k], RouteSearch::kUnreachable) << "cell " << k;
      else
        ASSERT_NEAR(field[k], ref[k], 1e-5 * (1 + ref[k])) << "cell " << k;
    }
  }
  EXPECT_GT(compared, 1200);
  EXPECT_GT(unreachable, 20);
}

TEST(RouteSearch, DistanceFieldEqualsPathLengthsBothWays) {
  std::mt19937 rng(99);
  const GridMap m = randomMap(rng, 90, 70, 0.25);
  const Cell src = randomFree(rng, m);
  RouteSearch rs(m);
  std::vector<float> field;
  const std::size_t expansions = rs.distanceField(src, field);
  std::size_t reachable = 0;
  for (std::size_t k = 0; k < field.size(); ++k) reachable += field[k] < RouteSearch::kUnreachable;
  EXPECT_EQ(expansions, reachable);
  for (int q = 0; q < 200; ++q) {
    const Cell b = randomFree(rng, m);
    const float f = field[m.index(b.i, b.j)];
    const RouteResult r = rs.findPath(b, src);  // routes are symmetric
    if (f == RouteSearch::kUnreachable) {
      EXPECT_EQ(r.status, RouteStatus::Unreachable);
    } else {
      ASSERT_TRUE(r);
      EXPECT_NEAR(r.length, f, 1e-4);
    }
  }
}

TEST(RouteSearch, StatusesAndTrivialCases) {
  GridMap m(5, 3, 1.0);
  m.set(2, 0, true);
  m.set(2, 1, true);
  m.set(2, 2, true);  // a full wall: left and right halves disconnected
  RouteSearch rs(m);
  EXPECT_EQ(rs.findPath({2, 1}, {0, 0}).status, RouteStatus::StartOccupied);
  EXPECT_EQ(rs.findPath({0, 0}, {2, 1}).status, RouteStatus::GoalOccupied);
  EXPECT_EQ(rs.findPath({-1, 0}, {0, 0}).status, RouteStatus::StartOccupied);  // outside = occupied
  EXPECT_EQ(rs.findPath({0, 0}, {5, 0}).status, RouteStatus::GoalOccupied);
  const RouteResult none = rs.findPath({0, 0}, {4, 2});
  EXPECT_EQ(none.status, RouteStatus::Unreachable);
  EXPECT_FALSE(none);
  EXPECT_TRUE(none.cells.empty());
  const RouteResult same = rs.findPath({1, 1}, {1, 1});
  ASSERT_TRUE(same);
  EXPECT_EQ(same.length, 0.0);
  ASSERT_EQ(same.cells.size(), 1u);
  std::vector<float> field;
  EXPECT_EQ(rs.distanceField({2, 2}, field), 0u);
  EXPECT_EQ(field.size(), m.cellCount());
  for (float f : field) EXPECT_EQ(f, RouteSearch::kUnreachable);
  EXPECT_STREQ(toString(RouteStatus::Unreachable), "unreachable");
}

TEST(RouteSearch, NoCornerCutting) {
  // .#    From (0,0) to (1,1): the diagonal squeezes between two obstacles: not allowed.
  // #.
  GridMap m(2, 2, 1.0);
  m.set(1, 1 - 0, false);
  m.set(0, 1, true);
  m.set(1, 0, true);
  RouteSearch rs(m);
  EXPECT_EQ(rs.findPath({0, 0}, {1, 1}).status, RouteStatus::Unreachable);
  // One obstacle at a corner also forbids the diagonal: the route goes around (length 2).
  GridMap m2(2, 2, 1.0);
  m2.set(1, 0, true);
  RouteSearch rs2(m2);
  const RouteResult r = rs2.findPath({0, 0}, {1, 1});
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r.length, 2.0);
}

TEST(RouteSearch, PicksUpMapChangesBetweenQueries) {
  GridMap m(200, 5, 1.0);
  RouteSearch rs(m);
  EXPECT_DOUBLE_EQ(rs.findPath({0, 2}, {199, 2}).length, 199.0);
  for (int j = 0; j < 5; ++j) m.set(100, j, true);
  EXPECT_EQ(rs.findPath({0, 2}, {199, 2}).status, RouteStatus::Unreachable);
  m.set(100, 4, false);
  const RouteResult r = rs.findPath({0, 2}, {199, 2});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r.length, 195.0 + 4 * kSqrt2, 1e-9);
}

TEST(RouteSearch, MovedSearchKeepsWorking) {
  GridMap m(40, 30, 1.0);
  for (int j = 0; j < 25; ++j) m.set(20, j, true);
  RouteSearch a(m);
  const RouteResult first = a.findPath({2, 2}, {38, 2});
  ASSERT_TRUE(first);
  RouteSearch b(std::move(a));
  const RouteResult again = b.findPath({2, 2}, {38, 2});
  EXPECT_EQ(again.length, first.length);
  EXPECT_EQ(again.cells, first.cells);
  EXPECT_EQ(again.expansions, first.expansions);
  EXPECT_EQ(b.findPath({5, 5}, {5, 5}).expansions, 1u);  // the goal counts as expanded
}

TEST(RouteSearch, OpenFieldIsOctile) {
  GridMap m(300, 260, 0.5);
  RouteSearch rs(m);
  std::mt19937 rng(5);
  for (int q = 0; q < 100; ++q) {
    const Cell a{static_cast<int>(rng() % 300), static_cast<int>(rng() % 260)};
    const Cell b{static_cast<int>(rng() % 300), static_cast<int>(rng() % 260)};
    const RouteResult r = rs.findPath(a, b);
    ASSERT_TRUE(r);
    EXPECT_NEAR(r.length, octileDistance(a, b), 1e-9);
    expectValidRoute(m, r, a, b);
  }
}
