// Reeds-Shepp and Dubins shortest paths: exact end poses, optimality invariants, segments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sitenav/planning/reeds_shepp.hpp"

namespace sitenav {
namespace {

constexpr double kEndTol = 1e-9;  // [m], [rad] the public guarantee

// slow_reeds_shepp.cpp includes this file with SITENAV_RS_SCALE > 1: the same tests with more
// cases and other seeds, in the `slow` label.
#ifndef SITENAV_RS_SCALE
#define SITENAV_RS_SCALE 1
#endif

/// Number of random cases; SITENAV_RS_CASES overrides it (seed: SITENAV_RS_SEED).
int caseCount(int base) {
  if (const char* e = std::getenv("SITENAV_RS_CASES")) return std::max(1, std::atoi(e));
  return base * SITENAV_RS_SCALE;
}
unsigned seed() {
  if (const char* e = std::getenv("SITENAV_RS_SEED")) return static_cast<unsigned>(std::atoi(e));
  return 20261214u + 1000u * (SITENAV_RS_SCALE - 1);
}

double poseError(const Pose2& p, const Pose2& q) {
  return std::max(std::hypot(p.x - q.x, p.y - q.y), std::abs(normalizeAngle(p.yaw - q.yaw)));
}

/// Pose reached from p after driving signed distance ds with steer k (independent of the
/// library's integration: circle centre + rotation).
Pose2 driveRef(const Pose2& p, int k, double ds, double r) {
  if (k == 0) return {p.x + ds * std::cos(p.yaw), p.y + ds * std::sin(p.yaw), p.yaw};
  const double cx = p.x - k * r * std::sin(p.yaw);
  const double cy = p.y + k * r * std::cos(p.yaw);
  const double yaw = p.yaw + k * ds / r;
  return {cx + k * r * std::sin(yaw), cy - k * r * std::cos(yaw), normalizeAngle(yaw)};
}

struct Case {
  Pose2 a, b;
  double r;
};

/// The case in full precision, for reproducing a failure.
std::string describe(const Case& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, " a=(%.17g, %.17g, %.17g) b=(%.17g, %.17g, %.17g) r=%.17g", c.a.x,
                c.a.y, c.a.yaw, c.b.x, c.b.y, c.b.yaw, c.r);
  return buf;
}

/// Random pairs covering the near-degenerate configurations listed in the brief.
class CaseGen {
 public:
  explicit CaseGen(unsigned s) : rng_(s) {}
  Case next() {
    const double r = uni(0.5, 20.0);
    Pose2 a{uni(-500.0, 500.0), uni(-500.0, 500.0), uni(-kPi, kPi)};
    Pose2 b;
    const int kind = static_cast<int>(uni(0.0, 10.0));
    switch (kind) {
      case 0:
        b = a;
        break;   // identical
      case 1: {  // pure straight, forward or backward
        const double d = std::exp(uni(std::log(1e-6), std::log(1000.0))) * (coin() ? 1 : -1);
        b = driveRef(a, 0, d, r);
        break;
      }
      case 2: {  // pure arc of either steer and gear, up to 1.2 pi
        const double ds = uni(-1.2 * kPi, 1.2 * kPi) * r;
        b = driveRef(a, coin() ? 1 : -1, ds, r);
        break;
      }
      case 3: {  // directly behind a, heading unchanged or slightly off
        const double d = uni(0.0, 4.0 * r);
        b = driveRef(a, 0, -d, r);
        if (coin()) b.yaw = normalizeAngle(b.yaw + uni(-1e-6, 1e-6));
        break;
      }
      case 4: {  // tiny distances
        const double d = std::exp(uni(std::log(1e-9), std::log(1e-2)));
        const double dir = uni(-kPi, kPi);
        b = {a.x + d * std::cos(dir), a.y + d * std::sin(dir),
             normalizeAngle(a.yaw + uni(-kPi, kPi))};
        if (coin()) b.yaw = a.yaw;
        break;
      }
      case 5: {  // about 1 km away
        const double dir = uni(-kPi, kPi);
        const double d = uni(900.0, 1100.0);
        b = {a.x + d * std::cos(dir), a.y + d * std::sin(dir), uni(-kPi, kPi)};
        break;
      }
      case 6: {  // same position, turned in place
        b = a;
        b.yaw = normalizeAngle(a.yaw + uni(-kPi, kPi));
        break;
      }
      default: {  // general: within a few radii (where CCC, CCCC and CCSC words win)
        const double d = uni(0.0, 6.0 * r);
        const double dir = uni(-kPi, kPi);
        b = {a.x + d * std::cos(dir), a.y + d * std::sin(dir), uni(-kPi, kPi)};
        break;
      }
    }
    return {a, b, r};
  }
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool coin() { return uni(0.0, 1.0) < 0.5; }

 private:
  std::mt19937_64 rng_;
};

/// Tolerance for comparing shortest lengths of poses that differ by rounding (a rigid transform
/// or poseAt moves coordinates of a few 100 m by ~1e-13 m). The RS distance is only Hoelder-1/2
/// continuous near a == b (a sideways offset e needs a path of length ~ sqrt(e r)), so the
/// honest bound is 1e-9 relative plus a few sqrt(r * 1e-13).
double holderTol(const CurvePath& p, double r) {
  return 1e-9 * std::max(1.0, p.length()) + 4.0 * std::sqrt(r * 1e-13);
}

/// Structural checks shared by every returned path.
void expectWellFormed(const CurvePath& p, const Case& c, const char* what) {
  ASSERT_TRUE(std::isfinite(p.length())) << what;
  for (std::size_t i = 0; i < p.pieces.size(); ++i) {
    EXPECT_GT(p.pieces[i].length, 0.0) << what << " piece " << i;
    if (i > 0) {
      EXPECT_TRUE(p.pieces[i].steer != p.pieces[i - 1].steer ||
                  p.pieces[i].gear != p.pieces[i - 1].gear)
          << what << " pieces " << i - 1 << "," << i << " should have been merged" << describe(c);
    }
  }
  EXPECT_EQ(p.radius, c.r);
  EXPECT_EQ(p.start.x, c.a.x);
  EXPECT_EQ(p.start.y, c.a.y);
}

/// Independent re-integration of the pieces with driveRef.
Pose2 endRef(const CurvePath& p) {
  Pose2 q = p.start;
  for (const PathPiece& pc : p.pieces)
    q = driveRef(q, static_cast<int>(pc.steer), sign(pc.gear) * pc.length, p.radius);
  return q;
}

std::string word(const CurvePath& p) {
  std::string w;
  for (const PathPiece& pc : p.pieces) {
    w += pc.steer == Steer::Left ? 'L' : pc.steer == Steer::Right ? 'R' : 'S';
    w += pc.gear == Gear::Forward ? '+' : '-';
  }
  return w;
}

TEST(ReedsShepp, EndPoseExactOnRandomPairs) {
  CaseGen gen(seed());
  const int n = caseCount(12000);
  double worst = 0.0, worst_ref = 0.0;
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    const auto p = shortestReedsShepp(c.a, c.b, c.r);
    ASSERT_TRUE(p.has_value()) << i;
    expectWellFormed(*p, c, "rs");
    const double e = poseError(p->poseAt(p->length()), c.b);
    worst = std::max(worst, e);
    worst_ref = std::max(worst_ref, poseError(endRef(*p), c.b));
    ASSERT_LE(e, kEndTol) << "case " << i << " r=" << c.r << " a=(" << c.a.x << "," << c.a.y << ","
                          << c.a.yaw << ") b=(" << c.b.x << "," << c.b.y << "," << c.b.yaw << ") "
                          << word(*p);
  }
  EXPECT_LE(worst_ref, 1e-8);  // the independent integration agrees (looser: it subtracts centres)
  RecordProperty("worst_end_error", std::to_string(worst));
}

TEST(Dubins, EndPoseExactAndSingleGearOnRandomPairs) {
  CaseGen gen(seed() + 1);
  const int n = caseCount(10000);
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    for (const Gear g : {Gear::Forward, Gear::Backward}) {
      const auto p = shortestDubins(c.a, c.b, c.r, g);
      ASSERT_TRUE(p.has_value());
      expectWellFormed(*p, c, "dubins");
      EXPECT_EQ(p->cusps(), 0);
      for (const PathPiece& pc : p->pieces) ASSERT_EQ(pc.gear, g) << i;
      ASSERT_LE(poseError(p->poseAt(p->length()), c.b), kEndTol) << "case " << i << " " << word(*p);
    }
  }
}

TEST(ReedsShepp, IdenticalPosesGiveEmptyPath) {
  const Pose2 a{3.0, -4.0, 1.0};
  const auto p = shortestReedsShepp(a, a, 5.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->pieces.empty());
  EXPECT_EQ(p->length(), 0.0);
  EXPECT_EQ(p->cusps(), 0);
  EXPECT_TRUE(p->toSegments(0.5).empty());
  EXPECT_LE(poseError(p->poseAt(1.0), a), 0.0);
  const auto d = shortestDubins(a, a, 5.0);
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->pieces.empty());
}

TEST(ReedsShepp, ExactKnownValues) {
  const double r = 4.0;
  const Pose2 a{1.0, 2.0, 0.3};
  // Straight ahead and straight behind: one piece of length d.
  for (const double d : {1e-6, 0.5, 7.0, 1000.0}) {
    for (const Gear g : {Gear::Forward, Gear::Backward}) {
      const Pose2 b = driveRef(a, 0, sign(g) * d, r);
      const auto p = shortestReedsShepp(a, b, r);
      ASSERT_TRUE(p.has_value());
      ASSERT_EQ(p->pieces.size(), 1u) << d << " " << word(*p);
      EXPECT_EQ(p->pieces[0].steer, Steer::Straight);
      EXPECT_EQ(p->pieces[0].gear, g);
      EXPECT_NEAR(p->length(), d, 1e-9 * std::max(1.0, d));
    }
  }
  // Quarter circle, every steer and gear: pi r / 2 in one piece.
  for (const int k : {1, -1}) {
    for (const Gear g : {Gear::Forward, Gear::Backward}) {
      const Pose2 b = driveRef(a, k, sign(g) * kPi * r / 2.0, r);
      const auto p = shortestReedsShepp(a, b, r);
      ASSERT_TRUE(p.has_value());
      ASSERT_EQ(p->pieces.size(), 1u) << word(*p);
      EXPECT_EQ(static_cast<int>(p->pieces[0].steer), k);
      EXPECT_EQ(p->pieces[0].gear, g);
      EXPECT_NEAR(p->length(), kPi * r / 2.0, 1e-9);
    }
  }
  // A short arc then a straight (L+S+): no shorter path exists.
  {
    Pose2 m = driveRef(a, 1, 0.4 * r, r);
    const Pose2 b = driveRef(m, 0, 3.0 * r, r);
    const auto p = shortestReedsShepp(a, b, r);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(word(*p), "L+S+");
    EXPECT_NEAR(p->length(), 3.4 * r, 1e-9);
  }
  // Parallel offset by 2r sideways, same heading, far ahead: L+S+R+ with two equal arcs is the
  // Dubins answer; RS is never longer.
  {
    const auto p = shortestReedsShepp({0, 0, 0}, {100.0, 2.0 * r, 0.0}, r);
    const auto d = shortestDubins({0, 0, 0}, {100.0, 2.0 * r, 0.0}, r);
    ASSERT_TRUE(p && d);
    EXPECT_LE(p->length(), d->length() + 1e-9);
  }
}

TEST(ReedsShepp, InvalidInputGivesNullopt) {
  const Pose2 a{0, 0, 0}, b{5, 1, 0.5};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double r : {0.0, -1.0, nan, inf}) {
    EXPECT_FALSE(shortestReedsShepp(a, b, r).has_value()) << r;
    EXPECT_FALSE(shortestDubins(a, b, r).has_value()) << r;
    EXPECT_FALSE(shortestDubins(a, b, r, Gear::Backward).has_value()) << r;
  }
  for (const Pose2& bad :
       {Pose2{nan, 0, 0}, Pose2{0, inf, 0}, Pose2{0, 0, nan}, Pose2{-inf, 0, 0}}) {
    EXPECT_FALSE(shortestReedsShepp(a, bad, 2.0).has_value());
    EXPECT_FALSE(shortestReedsShepp(bad, b, 2.0).has_value());
    EXPECT_FALSE(shortestDubins(bad, b, 2.0).has_value());
    EXPECT_FALSE(shortestDubins(a, bad, 2.0, Gear::Backward).has_value());
  }
}

TEST(ReedsShepp, NotLongerThanDubinsNotShorterThanEuclid) {
  CaseGen gen(seed() + 2);
  const int n = caseCount(6000);
  int strictly_shorter = 0;
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    const auto rs = shortestReedsShepp(c.a, c.b, c.r);
    const auto df = shortestDubins(c.a, c.b, c.r, Gear::Forward);
    const auto db = shortestDubins(c.a, c.b, c.r, Gear::Backward);
    ASSERT_TRUE(rs && df && db);
    const double tol = 1e-9 * std::max(1.0, df->length());
    ASSERT_LE(rs->length(), std::min(df->length(), db->length()) + tol)
        << i << " " << word(*rs) << describe(c);
    ASSERT_GE(rs->length(), std::hypot(c.b.x - c.a.x, c.b.y - c.a.y) - 1e-9) << i;
    // Dubins forward a->b is Dubins backward b->a driven the other way.
    const auto rev = shortestDubins(c.b, c.a, c.r, Gear::Backward);
    ASSERT_TRUE(rev);
    EXPECT_NEAR(rev->length(), df->length(), tol) << i;
    if (rs->length() < std::min(df->length(), db->length()) - 1e-6) ++strictly_shorter;
  }
  EXPECT_GT(strictly_shorter, n / 4);  // cusps pay off often near the start: the test has teeth
}

TEST(ReedsShepp, DistanceIsSymmetric) {
  CaseGen gen(seed() + 3);
  const int n = caseCount(6000);
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    const auto ab = shortestReedsShepp(c.a, c.b, c.r);
    const auto ba = shortestReedsShepp(c.b, c.a, c.r);
    ASSERT_TRUE(ab && ba);
    ASSERT_NEAR(ab->length(), ba->length(), 1e-9 * std::max(1.0, ab->length()))
        << i << " " << word(*ab) << " vs " << word(*ba) << describe(c);
  }
}

TEST(ReedsShepp, InvariantUnderRigidTransform) {
  CaseGen gen(seed() + 4);
  const int n = caseCount(4000);
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    const double rot = gen.uni(-kPi, kPi), tx = gen.uni(-300, 300), ty = gen.uni(-300, 300);
    auto move = [&](const Pose2& p) {
      return Pose2{std::cos(rot) * p.x - std::sin(rot) * p.y + tx,
                   std::sin(rot) * p.x + std::cos(rot) * p.y + ty, normalizeAngle(p.yaw + rot)};
    };
    const auto p = shortestReedsShepp(c.a, c.b, c.r);
    const auto q = shortestReedsShepp(move(c.a), move(c.b), c.r);
    ASSERT_TRUE(p && q);
    ASSERT_NEAR(p->length(), q->length(), holderTol(*p, c.r)) << i << describe(c);
    // Scaling everything by s scales the length by s.
    const double s = 2.5;
    const auto big = shortestReedsShepp({c.a.x * s, c.a.y * s, c.a.yaw},
                                        {c.b.x * s, c.b.y * s, c.b.yaw}, c.r * s);
    ASSERT_TRUE(big);
    ASSERT_NEAR(big->length(), s * p->length(), s * holderTol(*p, c.r)) << i << describe(c);
  }
}

/// Sub-paths of shortest paths are shortest: d(a, P(s)) == s for every s, and the triangle
/// inequality d(a, c) <= d(a, b) + d(b, c) holds (the concatenation is a valid path). A family
/// that is missing or wrong for some configuration breaks one of these.
TEST(ReedsShepp, SubpathsOfShortestPathsAreShortest) {
  CaseGen gen(seed() + 5);
  const int n = caseCount(3000);
  for (int i = 0; i < n; ++i) {
    const Case c = gen.next();
    const auto p = shortestReedsShepp(c.a, c.b, c.r);
    ASSERT_TRUE(p);
    if (p->length() == 0.0) continue;
    const double s = gen.uni(0.0, p->length());
    const Pose2 m = p->poseAt(s);
    const auto head = shortestReedsShepp(c.a, m, c.r);
    const auto tail = shortestReedsShepp(m, c.b, c.r);
    ASSERT_TRUE(head && tail);
    const double tol = holderTol(*p, c.r);
    ASSERT_NEAR(head->length(), s, tol)
        << i << " " << word(*p) << " at s=" << s << " head " << word(*head) << describe(c);
    ASSERT_NEAR(tail->length(), p->length() - s, tol)
        << i << " " << word(*p) << " tail " << word(*tail);
    // Triangle inequality through an unrelated third pose.
    const Case d = gen.next();
    const auto ac = shortestReedsShepp(c.a, d.b, c.r);
    const auto bc = shortestReedsShepp(c.b, d.b, c.r);
    ASSERT_TRUE(ac && bc);
    ASSERT_LE(ac->length(), p->length() + bc->length() + 1e-9 * std::max(1.0, ac->length())) << i;
  }
}

/// Brute-force check of optimality: drive a random word (1 to 6 pieces, random steer, gear
/// and lengths, cusps anywhere) from a and take its end as b. That word is a drivable path from
/// a to b, so the shortest Reeds-Shepp path can be no longer; a forward-only word bounds the
/// forward Dubins path the same way. A missing or wrong family shows up as a violation.
TEST(ReedsShepp, NoRandomWordIsShorter) {
  CaseGen gen(seed() + 6);
  const int n = caseCount(20000);
  int improved = 0;
  for (int i = 0; i < n; ++i) {
    const double r = gen.uni(0.5, 20.0);
    const Pose2 a{gen.uni(-100, 100), gen.uni(-100, 100), gen.uni(-kPi, kPi)};
    const bool forward_only = gen.uni(0, 1) < 0.25;
    const int pieces = 1 + static_cast<int>(gen.uni(0, 6));
    // Short words are the discriminating ones (long ones are beaten easily).
    const double scale = gen.uni(0, 1) < 0.5 ? 0.3 : 1.5;
    Pose2 b = a;
    double len = 0.0;
    std::string w;
    for (int k = 0; k < pieces; ++k) {
      const int steer = static_cast<int>(gen.uni(0, 3)) - 1;
      const double l = steer == 0 ? gen.uni(0, 3.0 * scale) * r : gen.uni(0, kPi * scale) * r;
      const int g = forward_only || gen.coin() ? 1 : -1;
      b = driveRef(b, steer, g * l, r);
      len += l;
      w += steer == 1 ? 'L' : steer == -1 ? 'R' : 'S';
      w += g > 0 ? '+' : '-';
    }
    const Case c{a, b, r};
    const auto p = shortestReedsShepp(a, b, r);
    ASSERT_TRUE(p);
    CurvePath ref;
    ref.pieces = {{Steer::Straight, Gear::Forward, len}};
    ASSERT_LE(p->length(), len + holderTol(ref, r))
        << i << " random " << w << " beats " << word(*p) << describe(c);
    if (p->length() < len - 1e-6) ++improved;
    if (forward_only) {
      const auto d = shortestDubins(a, b, r);
      ASSERT_TRUE(d);
      ASSERT_LE(d->length(), len + holderTol(ref, r))
          << i << " random " << w << " beats Dubins " << word(*d) << describe(c);
    }
  }
  EXPECT_GT(improved, n / 2);
}

TEST(Dubins, AllSixWordsOccurAndBackwardIsTimeReversal) {
  CaseGen gen(seed() + 7);
  std::set<std::string> words;
  for (int i = 0; i < 4000; ++i) {
    const Case c = gen.next();
    const auto p = shortestDubins(c.a, c.b, c.r);
    ASSERT_TRUE(p);
    std::string w;
    for (const PathPiece& pc : p->pieces)
      w += pc.steer == Steer::Left ? 'L' : pc.steer == Steer::Right ? 'R' : 'S';
    if (w.size() == 3) words.insert(w);
  }
  for (const char* w : {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"}) EXPECT_TRUE(words.count(w)) << w;
  // Known: a U-turn to a pose 2r to the left facing back is one left half circle forward.
  const auto u = shortestDubins({0, 0, 0}, {0, 6.0, kPi}, 3.0);
  ASSERT_TRUE(u);
  EXPECT_NEAR(u->length(), 3.0 * kPi, 1e-9);
  EXPECT_EQ(word(*u), "L+");
  // Backward to a pose straight behind: one straight piece backward; forward needs a loop.
  const auto back = shortestDubins({0, 0, 0}, {-5.0, 0, 0}, 1.0, Gear::Backward);
  ASSERT_TRUE(back);
  EXPECT_EQ(word(*back), "S-");
  EXPECT_NEAR(back->length(), 5.0, 1e-12);
  const auto fwd = shortestDubins({0, 0, 0}, {-5.0, 0, 0}, 1.0, Gear::Forward);
  ASSERT_TRUE(fwd);
  EXPECT_GT(fwd->length(), 5.0 + 2.0 * kPi - 1e-9);
}

TEST(ReedsShepp, GearAtAndCusps) {
  // A hand-built path with two cusps, so that the accessors are checked against known values.
  CurvePath p;
  p.start = {0, 0, 0};
  p.radius = 2.0;
  p.pieces = {{Steer::Left, Gear::Forward, 1.0},
              {Steer::Right, Gear::Backward, 2.0},
              {Steer::Straight, Gear::Backward, 0.5},
              {Steer::Left, Gear::Forward, 1.5}};
  EXPECT_DOUBLE_EQ(p.length(), 5.0);
  EXPECT_EQ(p.cusps(), 2);
  EXPECT_EQ(p.gearAt(-1.0), Gear::Forward);
  EXPECT_EQ(p.gearAt(0.5), Gear::Forward);
  EXPECT_EQ(p.gearAt(1.0), Gear::Forward);  // at the cusp: the earlier piece
  EXPECT_EQ(p.gearAt(1.0 + 1e-9), Gear::Backward);
  EXPECT_EQ(p.gearAt(3.4), Gear::Backward);
  EXPECT_EQ(p.gearAt(3.5), Gear::Backward);
  EXPECT_EQ(p.gearAt(4.0), Gear::Forward);
  EXPECT_EQ(p.gearAt(99.0), Gear::Forward);
  // Heading convention: backward Right increases yaw, backward Left decreases it.
  const Pose2 q = p.poseAt(1.0);
  EXPECT_NEAR(q.yaw, 0.5, 1e-15);                    // L+ 1 m on r = 2
  EXPECT_NEAR(p.poseAt(3.0).yaw, 0.5 + 1.0, 1e-15);  // R- 2 m: +1 rad
  CurvePath lb;
  lb.radius = 1.0;
  lb.pieces = {{Steer::Left, Gear::Backward, kPi / 2}};
  const Pose2 e = lb.poseAt(kPi / 2);
  EXPECT_NEAR(e.x, -1.0, 1e-15);
  EXPECT_NEAR(e.y, 1.0, 1e-15);
  EXPECT_NEAR(e.yaw, -kPi / 2, 1e-15);
  // poseAt clamps.
  EXPECT_LE(poseError(p.poseAt(-3.0), p.start), 0.0);
  EXPECT_LE(poseError(p.poseAt(100.0), p.poseAt(5.0)), 0.0);
  EXPECT_LE(poseError(p.poseAt(std::numeric_limits<double>::quiet_NaN()), p.start), 0.0);
}

TEST(ReedsShepp, PoseAtIsContinuousAndCurvatureBounded) {
  CaseGen gen(seed() + 8);
  for (int i = 0; i < 300; ++i) {
    const Case c = gen.next();
    const auto p = shortestReedsShepp(c.a, c.b, c.r);
    ASSERT_TRUE(p);
    const double L = p->length();
    if (L == 0.0 || L > 200.0) continue;
    const double h = std::min(0.01, L / 50);
    Pose2 prev = p->poseAt(0.0);
    for (double s = h; s <= L; s += h) {
      const Pose2 q = p->poseAt(s);
      const double step = std::hypot(q.x - prev.x, q.y - prev.y);
      ASSERT_LE(step, h * (1 + 1e-9) + 1e-12) << i;  // unit speed
      ASSERT_LE(std::abs(normalizeAngle(q.yaw - prev.yaw)), h / c.r * (1 + 1e-9) + 1e-12) << i;
      // The machine moves along its heading (forward) or against it (backward); an interval
      // that contains a cusp is skipped (it goes out and back).
      if (step > 1e-9 && p->gearAt(s - h) == p->gearAt(s)) {
        const double along =
            ((q.x - prev.x) * std::cos(prev.yaw) + (q.y - prev.y) * std::sin(prev.yaw)) / step;
        ASSERT_GT(std::abs(along), 0.99) << i << " s=" << s << " " << word(*p) << describe(c);
        ASSERT_EQ(along > 0 ? Gear::Forward : Gear::Backward, p->gearAt(s - 0.5 * h)) << i;
      }
      prev = q;
    }
  }
}

TEST(ReedsShepp, ToSegmentsSplitsAtCuspsWithSpacingAndExactEnd) {
  CaseGen gen(seed() + 9);
  int with_cusps = 0;
  for (int i = 0; i < 2000; ++i) {
    const Case c = gen.next();
    const auto p = shortestReedsShepp(c.a, c.b, c.r);
    ASSERT_TRUE(p);
    const double spacing = gen.uni(0.05, 2.0) * c.r;
    const auto segs = p->toSegments(spacing);
    if (p->pieces.empty()) {
      EXPECT_TRUE(segs.empty());
      continue;
    }
    ASSERT_EQ(static_cast<int>(segs.size()), p->cusps() + 1) << i;
    if (p->cusps() > 0) ++with_cusps;
    // Segments alternate gear and follow the pieces' gears.
    std::size_t piece = 0;
    double s0 = 0.0;
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const PathSegment& sg = segs[k];
      ASSERT_GE(sg.waypoints.size(), 2u);
      ASSERT_EQ(sg.direction, p->pieces[piece].gear);
      if (k > 0) {
        ASSERT_NE(sg.direction, segs[k - 1].direction);
        // The cusp pose is shared exactly.
        EXPECT_EQ(sg.waypoints.front().x, segs[k - 1].waypoints.back().x);
        EXPECT_EQ(sg.waypoints.front().y, segs[k - 1].waypoints.back().y);
        EXPECT_EQ(sg.waypoints.front().yaw, segs[k - 1].waypoints.back().yaw);
      }
      for (std::size_t w = 1; w < sg.waypoints.size(); ++w) {
        const Pose2& u = sg.waypoints[w - 1];
        const Pose2& v = sg.waypoints[w];
        // Chord <= arc <= spacing.
        ASSERT_LE(std::hypot(v.x - u.x, v.y - u.y), spacing * (1 + 1e-12)) << i;
        ASSERT_GT(std::hypot(v.x - u.x, v.y - u.y) + std::abs(normalizeAngle(v.yaw - u.yaw)), 0.0)
            << i;
      }
      // Every piece boundary of this segment is a waypoint.
      while (piece < p->pieces.size() && p->pieces[piece].gear == sg.direction) {
        s0 += p->pieces[piece].length;
        const Pose2 boundary = p->poseAt(s0);
        double nearest = std::numeric_limits<double>::infinity();
        for (const Pose2& w : sg.waypoints) nearest = std::min(nearest, poseError(w, boundary));
        EXPECT_LE(nearest, 1e-12) << i;
        ++piece;
      }
    }
    ASSERT_EQ(piece, p->pieces.size());
    const Pose2 last = segs.back().waypoints.back();
    EXPECT_LE(poseError(last, c.b), kEndTol) << i;
    const Pose2 end = p->poseAt(p->length());
    EXPECT_EQ(last.x, end.x);
    EXPECT_EQ(last.y, end.y);
    EXPECT_EQ(last.yaw, end.yaw);
    const Pose2 first = segs.front().waypoints.front();
    EXPECT_LE(poseError(first, c.a), 0.0);
  }
  EXPECT_GT(with_cusps, 100);
}

TEST(ReedsShepp, ToSegmentsWithoutSpacingGivesBoundariesAndTinySpacingIsBounded) {
  const auto p = shortestReedsShepp({0, 0, 0}, {-1.0, 1.5, 2.0}, 2.0);
  ASSERT_TRUE(p);
  std::size_t boundary_points = 0;
  for (const auto& s : p->toSegments(0.0)) boundary_points += s.waypoints.size();
  EXPECT_EQ(boundary_points, p->pieces.size() + 1 + static_cast<std::size_t>(p->cusps()));
  EXPECT_EQ(p->toSegments(std::numeric_limits<double>::quiet_NaN()).size(),
            static_cast<std::size_t>(p->cusps() + 1));
  std::size_t n = 0;
  for (const auto& s : p->toSegments(1e-300)) n += s.waypoints.size();
  EXPECT_LE(n, 100'000u + 2 * p->pieces.size());
  EXPECT_GE(n, 99'000u);  // raised to length / 1e5, not to boundaries only
}

}  // namespace
}  // namespace sitenav
