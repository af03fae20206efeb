// The configuration space's obstacle field (issue 28 point 3): the integer distance transform
// gives, bit for bit, what the double-precision transform it replaced gave (the exact distance
// to the nearest obstacle corner, capped, rounded down to float), from scratch and after local
// changes; the bit rows are the map's cells with an occupied frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sitenav/grid/obstacle_field.hpp"

using namespace sitenav;

namespace {

GridMap randomMap(std::mt19937& rng, int w, int h, double fill) {
  GridMap m(w, h, 0.1, Vec2(-1.5, 2.25));
  std::bernoulli_distribution occ(fill);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) m.set(i, j, occ(rng));
  return m;
}

// Brute force: the distance of every corner to every site (a corner touching an occupied
// padded cell; outside counts as occupied), stored as the field stores it.
std::vector<float> bruteForce(const GridMap& m, double cap_m) {
  const int pw = m.width() + 2, ph = m.height() + 2;
  const auto occ = [&](int I, int J) { return m.occupied(I - 1, J - 1); };
  std::vector<std::pair<int, int>> sites;
  for (int B = 0; B <= ph; ++B)
    for (int A = 0; A <= pw; ++A)
      if (occ(A - 1, B - 1) || occ(A, B - 1) || occ(A - 1, B) || occ(A, B))
        sites.emplace_back(A, B);
  const double cap = cap_m / m.resolution();
  std::vector<float> out;
  for (int B = 0; B <= ph; ++B)
    for (int A = 0; A <= pw; ++A) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [a, b] : sites)
        best = std::min(best, double(A - a) * (A - a) + double(B - b) * (B - b));
      const double d = std::min(std::sqrt(best), cap);
      float fd = static_cast<float>(d);
      if (double(fd) > d) fd = std::nextafter(fd, 0.0f);
      out.push_back(fd);
    }
  return out;
}

void expectField(const ObstacleField& f, const std::vector<float>& want, const GridMap& m) {
  const int pw = m.width() + 2, ph = m.height() + 2;
  ASSERT_EQ(f.paddedWidth(), pw);
  ASSERT_EQ(f.paddedHeight(), ph);
  for (int B = 0; B <= ph; ++B)
    for (int A = 0; A <= pw; ++A)
      ASSERT_EQ(f.cornerDistance(A, B), want[static_cast<std::size_t>(B) * (pw + 1) + A])
          << "corner " << A << ", " << B;
  for (int J = 0; J < ph; ++J)
    for (int I = 0; I < pw; ++I) {
      ASSERT_EQ(f.occupancy().test(I, J), m.occupied(I - 1, J - 1)) << I << ", " << J;
      const auto freeAt = [&](int a, int c) {
        return a >= 0 && c >= 0 && a < pw && c < ph && !m.occupied(a - 1, c - 1);
      };
      const bool boundary = m.occupied(I - 1, J - 1) && (freeAt(I - 1, J) || freeAt(I + 1, J) ||
                                                         freeAt(I, J - 1) || freeAt(I, J + 1));
      ASSERT_EQ(f.boundary().test(I, J), boundary) << I << ", " << J;
    }
}

}  // namespace

TEST(ObstacleField, EqualsTheBruteForceFieldBitForBit) {
  std::mt19937 rng(2812);
  // Widths across word boundaries (62..130 padded), sparse to dense, capped and not.
  for (const auto& [w, h, fill] :
       {std::tuple{60, 37, 0.02}, std::tuple{63, 64, 0.1}, std::tuple{126, 20, 0.001},
        std::tuple{1, 1, 0.0}, std::tuple{30, 90, 0.4}, std::tuple{128, 3, 0.0}}) {
    const GridMap m = randomMap(rng, w, h, fill);
    for (double cap : {std::numeric_limits<double>::infinity(), 0.35, 1.0}) {
      SCOPED_TRACE(testing::Message() << w << "x" << h << " fill " << fill << " cap " << cap);
      expectField(ObstacleField(m, cap), bruteForce(m, cap), m);
    }
  }
}

TEST(ObstacleField, LocalChangesEqualTheFieldFromScratch) {
  std::mt19937 rng(2813);
  GridMap m = randomMap(rng, 90, 70, 0.01);
  for (double cap : {0.6, 2.0, std::numeric_limits<double>::infinity()}) {
    ObstacleField f(m, cap);
    std::uniform_int_distribution<int> x(-3, 92), y(-3, 72), s(0, 6);
    for (int k = 0; k < 6; ++k) {
      const int i0 = x(rng), j0 = y(rng);
      const CellRect r{i0, j0, i0 + s(rng), j0 + s(rng)};
      for (int j = r.j0; j <= r.j1; ++j)
        for (int i = r.i0; i <= r.i1; ++i) m.set(i, j, k % 3 != 2);
      f = f.withChanges(m, r);
      SCOPED_TRACE(testing::Message() << "cap " << cap << " change " << k);
      expectField(f, bruteForce(m, cap), m);
    }
  }
}

TEST(ObstacleField, RejectsBadInput) {
  const GridMap m(10, 10, 0.5);
  EXPECT_THROW(ObstacleField(m, 0.0), std::invalid_argument);
  EXPECT_THROW(ObstacleField(m).withChanges(GridMap(11, 10, 0.5), CellRect{0, 0, 1, 1}),
               std::invalid_argument);
  EXPECT_GT(ObstacleField::bytesFor(4000, 4000), std::size_t{4} * 4000 * 4000);
}
