// Hybrid A* fallback (planning/hybrid_search.hpp): its contract on its own, and the Planner's
// use of it where the block lattice cannot represent the manoeuvre.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sitenav/planning/hybrid_search.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"

using namespace sitenav;

namespace {

void fillRect(GridMap& m, double x0, double y0, double x1, double y1) {
  const Cell a = m.worldToCell(x0, y0), b = m.worldToCell(x1, y1);
  for (int j = std::min(a.j, b.j); j <= std::max(a.j, b.j); ++j)
    for (int i = std::min(a.i, b.i); i <= std::max(a.i, b.i); ++i) m.set(i, j, true);
}

// A square pen with walls `wall` thick from (x0, x0) to (x1, x1), open on its east side for y
// in (gap_lo, gap_hi).
void pen(GridMap& m, double x0, double x1, double wall, double gap_lo, double gap_hi) {
  fillRect(m, x0, x0, x1, x0 + wall);
  fillRect(m, x0, x1 - wall, x1, x1);
  fillRect(m, x0, x0, x0 + wall, x1);
  fillRect(m, x1 - wall, x0, x1, gap_lo);
  fillRect(m, x1 - wall, gap_hi, x1, x1);
}

CurveRules thorRules(const VehicleParams& v) {
  CurveRules r;
  r.radius = 1.1 * v.minTurningRadius();
  r.clearance_m = 0.3;
  return r;
}

double poseGap(const Pose2& a, const Pose2& b) {
  return std::max(std::hypot(a.x - b.x, a.y - b.y), std::abs(normalizeAngle(a.yaw - b.yaw)));
}

// The returned chain is what the header promises: exact start and goal, consecutive curves
// joined at the anchors, every curve clear, costs adding up.
void expectValidChain(const HybridSearchResult& r, const FootprintChecker& checker,
                      const CurveRules& rules, const Pose2& start, const Pose2& goal) {
  ASSERT_TRUE(r) << r.message;
  ASSERT_EQ(r.anchors.size(), r.curves.size() + 1);
  EXPECT_LT(poseGap(r.anchors.front().pose, start), 1e-12);
  EXPECT_LT(poseGap(r.anchors.back().pose, goal), 1e-12);
  double cost = 0.0;
  int gear = 0;
  for (std::size_t k = 0; k < r.curves.size(); ++k) {
    const CurvePath& c = r.curves[k];
    EXPECT_LT(poseGap(c.start, r.anchors[k].pose), 1e-9) << k;
    EXPECT_LT(poseGap(c.poseAt(c.length()), r.anchors[k + 1].pose), 1e-6) << k;
    EXPECT_TRUE(curveIsClear(c, checker, rules)) << k;
    cost += curveCost(c, gear, rules);
    gear = sign(c.pieces.back().gear);
    EXPECT_NEAR(r.anchors[k + 1].cost, cost, 1e-6 * (1.0 + cost)) << k;
    EXPECT_EQ(r.anchors[k + 1].gear, gear) << k;
  }
  EXPECT_NEAR(r.cost, cost, 1e-6 * (1.0 + cost));
}

// A corridor 13 m wide with a dead end: Thor (9 m long, R_min 4.85 m) must turn round in it.
GridMap deadEndCorridor() {
  GridMap m(80, 40, 0.5);
  fillRect(m, 0.0, 0.0, 40.0, 6.99);   // south wall
  fillRect(m, 0.0, 20.0, 40.0, 20.0);  // north wall from y = 20
  fillRect(m, 0.0, 0.0, 0.49, 20.0);   // closed west end
  return m;
}

}  // namespace

// Thor turning round where it stands in the dead-end corridor.
class DeadEndCorridor : public ::testing::Test {
 protected:
  const VehicleParams v;
  const GridMap m = deadEndCorridor();
  const FootprintChecker checker{m, v};
  const AxleCells axle{checker};
  const CurveRules rules = thorRules(v);
  const Pose2 start{12.0, 13.5, kPi}, goal{12.0, 13.5, 0.0};  // same place, facing the other way
};

TEST_F(DeadEndCorridor, HybridSearchTurnsRound) {
  const HybridSearchResult r = hybridSearch(checker, axle, rules, start, goal);
  expectValidChain(r, checker, rules, start, goal);
  EXPECT_GT(r.expansions, 0u);
}

TEST(HybridSearch, RandomQueriesGiveValidChains) {
  std::mt19937_64 rng(11);
  const VehicleParams v;
  const CurveRules rules = thorRules(v);
  int solved = 0;
  for (int trial = 0; trial < 12; ++trial) {
    GridMap m(120, 120, 0.5);
    std::uniform_real_distribution<double> p(8.0, 52.0), yaw(-kPi, kPi), ext(1.0, 4.0);
    for (int b = 0; b < 10; ++b) {
      const double x = p(rng), y = p(rng);
      fillRect(m, x, y, x + ext(rng), y + ext(rng));
    }
    const FootprintChecker checker(m, v);
    const AxleCells axle(checker);
    Pose2 s{p(rng), p(rng), yaw(rng)}, g{p(rng), p(rng), yaw(rng)};
    if (checker.clearance(s) <= rules.clearance_m || checker.clearance(g) <= rules.clearance_m)
      continue;
    HybridSearchConfig cfg;
    cfg.max_time_s = 20.0;  // sanitizer builds are slow; the expansion budget still bounds it
    const HybridSearchResult r = hybridSearch(checker, axle, rules, s, g, cfg);
    if (r.status == PlanStatus::NoPath) continue;  // a random scene may enclose a pose
    expectValidChain(r, checker, rules, s, g);
    ++solved;
  }
  EXPECT_GE(solved, 6);
}

TEST(HybridSearch, ForcedArrivalGearIsKept) {
  const VehicleParams v;
  const GridMap m(100, 100, 0.5);
  const FootprintChecker checker(m, v);
  const AxleCells axle(checker);
  const CurveRules rules = thorRules(v);
  const Pose2 s{15.0, 25.0, 0.0}, g{35.0, 25.0, 0.0};  // straight ahead: forward unless forced
  HybridSearchConfig cfg;
  cfg.arrival = Gear::Backward;
  const HybridSearchResult r = hybridSearch(checker, axle, rules, s, g, cfg);
  expectValidChain(r, checker, rules, s, g);
  EXPECT_EQ(r.anchors.back().gear, -1);
  cfg.arrival = Gear::Forward;
  const HybridSearchResult f = hybridSearch(checker, axle, rules, s, g, cfg);
  expectValidChain(f, checker, rules, s, g);
  EXPECT_EQ(f.anchors.back().gear, 1);
  EXPECT_LT(f.cost, r.cost);
}

// A pen around the goal whose only gap (1.5 m) is narrower than the machine: the 2-D route of
// the rear axle on the conservatively grown map already proves that there is no path.
TEST(HybridSearch, GoalBehindANarrowGapIsNoPath) {
  const VehicleParams v;
  GridMap m(80, 80, 0.5);
  pen(m, 20.0, 34.0, 0.49, 26.0, 27.5);  // walls of one cell; the gap: y in (26.5, 27.5)
  const FootprintChecker checker(m, v);
  const AxleCells axle(checker);
  const Pose2 s{8.0, 8.0, 0.0}, g{27.0, 27.0, 0.0};
  const HybridSearchResult r = hybridSearch(checker, axle, thorRules(v), s, g);
  EXPECT_EQ(r.status, PlanStatus::NoPath) << r.message;
  EXPECT_TRUE(r.anchors.empty());
  EXPECT_EQ(r.expansions, 0u);
}

// On a large map the route field runs on coarse cells (k x k map cells, here k = 6): a coarse
// cell is free when one of its map cells is, so the coarse graph connects at least what the map
// does, and a pen with thick walls is still proven closed before any expansion.
TEST(HybridSearch, CoarseRouteFieldStillProvesAClosedPen) {
  const VehicleParams v;
  GridMap m(1400, 1400, 0.5);
  pen(m, 300.0, 340.0, 5.0, 319.0, 320.5);  // the gap: y in (319.5, 320.5), 1 m
  const FootprintChecker checker(m, v);
  const AxleCells axle(checker);
  const CurveRules rules = thorRules(v);
  const HybridSearchResult r =
      hybridSearch(checker, axle, rules, {100.0, 100.0, 0.0}, {320.0, 320.0, 0.0});
  EXPECT_EQ(r.status, PlanStatus::NoPath) << r.message;
  EXPECT_EQ(r.expansions, 0u);
  // Outside the pen the same map plans: the coarse field guides, it does not block.
  const HybridSearchResult ok =
      hybridSearch(checker, axle, rules, {100.0, 100.0, 0.0}, {360.0, 320.0, kPi / 2});
  expectValidChain(ok, checker, rules, {100.0, 100.0, 0.0}, {360.0, 320.0, kPi / 2});
}

// Weighted A* (the default heuristic_weight 2.5) against the admissible search (1): both give a
// valid chain on the dead-end turn; the weighted one expands fewer states.
TEST_F(DeadEndCorridor, WeightedSearchExpandsFewerStates) {
  HybridSearchConfig admissible;
  admissible.heuristic_weight = 1.0;
  const HybridSearchResult a = hybridSearch(checker, axle, rules, start, goal, admissible);
  const HybridSearchResult w = hybridSearch(checker, axle, rules, start, goal);
  expectValidChain(a, checker, rules, start, goal);
  expectValidChain(w, checker, rules, start, goal);
  EXPECT_LT(w.expansions, a.expansions);
}

// Approach shots (approach_max_m): the bays between containers (tuning seeds 1-10) are reached
// straight along the goal's line; with them the search expands fewer states in all, every
// chain stays valid, and some plans end on such a straight from a pose with room to turn.
TEST(HybridSearch, ApproachShotsReachBaysWithFewerExpansions) {
  const VehicleParams v;
  CurveRules rules = thorRules(v);
  rules.end_relief_m = 0.05;  // as the planner's curves: each curve's demand relieved at its ends
  rules.end_taper_m = 1.0;
  HybridSearchConfig off;
  off.approach_max_m = 0.0;
  std::size_t with = 0, without = 0;
  int along = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Manoeuvre m = generateManoeuvre(ManoeuvreFamily::Bay, seed);
    const FootprintChecker checker(m.map, v);
    const AxleCells axle(checker);
    const HybridSearchResult a = hybridSearch(checker, axle, rules, m.start, m.goal);
    const HybridSearchResult b = hybridSearch(checker, axle, rules, m.start, m.goal, off);
    expectValidChain(a, checker, rules, m.start, m.goal);
    expectValidChain(b, checker, rules, m.start, m.goal);
    with += a.expansions;
    without += b.expansions;
    const CurvePath& last = a.curves.back();
    const double d = last.length();
    if (last.pieces.size() == 1 && last.pieces[0].steer == Steer::Straight && d >= 4.0) {
      ++along;
      EXPECT_GE(checker.clearance(last.start, 2.0), rules.clearance_m + 1.0)
          << seed;  // room to turn
    }
  }
  EXPECT_LT(2 * with, without);
  EXPECT_GE(along, 3);
}

// A wall one cell thick on a large map (coarse route field of 3 x 3 cells, in which the wall
// vanishes): the goal lies just above it, the start below. The route on the map's own cells
// near the goal leads the search round the wall's end instead of flooding the wrong side of it
// (89 expansions; 20 377 with the coarse field alone, 2026-12-20).
TEST(HybridSearch, FineRouteFieldLeadsRoundAThinWall) {
  const VehicleParams v;
  GridMap m(600, 600, 1.0);
  fillRect(m, 100.0, 300.0, 160.0, 300.5);  // the thin wall, y in [300, 301)
  fillRect(m, 100.0, 308.0, 160.0, 310.0);  // the corridor's far side
  const FootprintChecker checker(m, v);
  const AxleCells axle(checker);
  const CurveRules rules = thorRules(v);
  const Pose2 s{140.0, 290.0, kPi}, g{120.0, 304.5, kPi};
  const HybridSearchResult r = hybridSearch(checker, axle, rules, s, g);
  expectValidChain(r, checker, rules, s, g);
  EXPECT_LT(r.expansions, 2000u) << r.message;
}

TEST_F(DeadEndCorridor, HybridSearchBudgetsAndCancelStopIt) {
  HybridSearchConfig cfg;
  cfg.max_expansions = 20;
  const HybridSearchResult b = hybridSearch(checker, axle, rules, start, goal, cfg);
  EXPECT_EQ(b.status, PlanStatus::BudgetExhausted) << b.message;
  int calls = 0;
  const HybridSearchResult c =
      hybridSearch(checker, axle, rules, start, goal, {}, [&calls] { return ++calls > 0; });
  EXPECT_EQ(c.status, PlanStatus::BudgetExhausted) << c.message;
  EXPECT_EQ(calls, 1);
}

// Too coarse a search exhausts its states in the dead-end corridor (its steps are too long to
// turn round in it); the refinements repeat it finer and find the way.
TEST_F(DeadEndCorridor, HybridSearchRefinesWhenTheCoarseSearchRunsOutOfStates) {
  HybridSearchConfig coarse;
  coarse.cell_m = 3.0;
  coarse.step_m = 6.0;
  coarse.refinements = 0;
  const HybridSearchResult once = hybridSearch(checker, axle, rules, start, goal, coarse);
  ASSERT_EQ(once.status, PlanStatus::NoPath) << once.message;
  EXPECT_GT(once.expansions, 0u);
  coarse.refinements = 3;
  const HybridSearchResult refined = hybridSearch(checker, axle, rules, start, goal, coarse);
  expectValidChain(refined, checker, rules, start, goal);
  EXPECT_NE(refined.message.find("refined"), std::string::npos) << refined.message;
  EXPECT_GT(refined.expansions, once.expansions);
}

TEST(HybridSearch, RejectsBadInput) {
  const VehicleParams v;
  const GridMap m(40, 40, 0.5);
  const FootprintChecker checker(m, v);
  const AxleCells axle(checker);
  const CurveRules rules = thorRules(v);
  const Pose2 ok{10.0, 10.0, 0.0};
  EXPECT_EQ(hybridSearch(checker, axle, rules, {NAN, 1.0, 0.0}, ok).status,
            PlanStatus::InvalidInput);
  HybridSearchConfig bad;
  bad.headings = 2;
  EXPECT_EQ(hybridSearch(checker, axle, rules, ok, ok, bad).status, PlanStatus::InvalidInput);
  bad = {};
  bad.cell_m = -1.0;
  EXPECT_EQ(hybridSearch(checker, axle, rules, ok, ok, bad).status, PlanStatus::InvalidInput);
  bad = {};
  bad.refinement_factor = 1.0;
  EXPECT_EQ(hybridSearch(checker, axle, rules, ok, ok, bad).status, PlanStatus::InvalidInput);
}

// The Planner falls back to the hybrid search where the lattice has no way: turning round in a
// dead-end corridor narrower than the lattice's 45-degree turns need, and the plan is verified.
TEST(HybridSearch, PlannerFallsBackToItAndVerifies) {
  const VehicleParams v;
  auto pm = std::make_shared<const PlanningMap>(deadEndCorridor(), v);
  // This test is about the fallback, not the deadline: a budget that a sanitizer build on a
  // loaded machine cannot exhaust (the default second did, once).
  SearchConfig sc;
  sc.time_budget_s = 60.0;
  const Planner planner(pm, sc);
  const Pose2 start{12.0, 13.5, kPi}, goal{12.0, 13.5, 0.0};
  const PlanResult r = planner.plan(start, goal);
  ASSERT_TRUE(r) << r.message;
  EXPECT_TRUE(r.check.ok());
  EXPECT_GT(r.stats.min_clearance_m, planner.requiredClearance());
  EXPECT_GE(r.stats.direction_changes, 1);
  const std::vector<TrajectorySample> samples = r.trajectory.sample(0.1);
  ASSERT_FALSE(samples.empty());
  EXPECT_LT(poseGap(samples.front().pose, start), 1e-6);
  EXPECT_LT(poseGap(samples.back().pose, goal), 1e-6);
  TrajectoryConfig off;
  off.hybrid_fallback = false;
  const Planner without(pm, sc, off);
  const PlanResult w = without.plan(start, goal);
  if (!w) {
    EXPECT_TRUE(r.stats.hybrid_search);
  }
}

// A target footprint that clears the requirement by less than the trajectory proof's finest
// margin (Planner::fineMargin, about 2 mm for Thor) cannot be proven reachable: it is decided as
// blocked at once, not after a search as no_drivable_trajectory (held-out yard 16033, query 1:
// 0.2520 m against 0.25 m, 61 ms, then infeasible). A millimetre more than the margin plans.
TEST(PlannerEnds, TargetWithinTheProofsMarginIsBlocked) {
  GridMap m(80, 60, 0.5);
  fillRect(m, 18.0, 20.0, 20.0, 22.0);  // a pile whose lower edge is at y = 20
  auto pm = std::make_shared<const PlanningMap>(std::move(m), VehicleParams{});
  const Planner planner(pm);
  const double margin = planner.fineMargin();
  ASSERT_GT(margin, 0.0005);
  ASSERT_LT(margin, 0.005);
  const double hw = 0.5 * VehicleParams{}.width, required = planner.requiredClearance();
  const Pose2 start{8.0, 8.0, 0.0};
  const Pose2 tight{17.0, 20.0 - hw - required - 0.5 * margin,
                    0.0};  // the pile beside its left side
  ASSERT_NEAR(planner.checker().clearance(tight), required + 0.5 * margin, 1e-9);
  const PlanResult r = planner.plan(start, tight);
  EXPECT_EQ(r.status, PlanStatus::GoalOccupied) << r.message;
  EXPECT_EQ(r.reason, PlanReason::GoalFootprintBlocked);
  EXPECT_EQ(r.stats.expansions, 0u);
  EXPECT_NE(r.message.find("to prove it clear"), std::string::npos) << r.message;
  const PlanResult back = planner.plan(tight, start);
  EXPECT_EQ(back.reason, PlanReason::StartFootprintTooClose) << back.message;
  const Pose2 roomy{17.0, 20.0 - hw - required - margin - 0.001, 0.0};
  const PlanResult ok = planner.plan(start, roomy);
  EXPECT_TRUE(ok) << ok.message;
}

// The checks before any search decide a query at once, with a typed reason.
TEST(PlannerEnds, DecidedBeforeAnySearch) {
  GridMap m(80, 40, 0.5);
  fillRect(m, 20.0, 5.0, 24.0, 9.0);  // a pile
  auto pm = std::make_shared<const PlanningMap>(std::move(m), VehicleParams{});
  const Planner planner(pm);
  const Pose2 free_pose{8.0, 14.0, 0.0};
  const PlanResult in_pile = planner.plan(free_pose, Pose2{22.0, 7.0, 0.0});
  EXPECT_EQ(in_pile.status, PlanStatus::GoalOccupied);
  EXPECT_EQ(in_pile.reason, PlanReason::GoalCellOccupied);
  EXPECT_EQ(in_pile.stats.expansions, 0u);
  const PlanResult touching =
      planner.plan(free_pose, Pose2{17.0, 7.0, 0.0});  // footprint in the pile
  EXPECT_EQ(touching.status, PlanStatus::GoalOccupied) << touching.message;
  EXPECT_EQ(touching.reason, PlanReason::GoalFootprintBlocked);
  EXPECT_EQ(touching.stats.expansions, 0u);
  const PlanResult start_touching = planner.plan(Pose2{17.0, 7.0, 0.0}, free_pose);
  EXPECT_EQ(start_touching.status, PlanStatus::StartOccupied);
  EXPECT_EQ(start_touching.reason, PlanReason::StartFootprintTooClose);
  EXPECT_EQ(planner.plan(free_pose, Pose2{100.0, 7.0, 0.0}).reason, PlanReason::OutsideMap);
  EXPECT_EQ(planner.plan(free_pose, Pose2{NAN, 7.0, 0.0}).reason, PlanReason::InvalidPose);
  // The start is the target: a zero-length ok plan, nothing to drive.
  const PlanResult same = planner.plan(free_pose, free_pose);
  ASSERT_TRUE(same) << same.message;
  EXPECT_TRUE(same.trajectory.empty());
  EXPECT_EQ(same.stats.length_m, 0.0);
  EXPECT_EQ(same.strategy, PlanStrategy::AlreadyThere);
  EXPECT_GT(same.stats.min_clearance_m, 0.25);
  // A millimetre away is a real query.
  const PlanResult near = planner.plan(free_pose, Pose2{8.001, 14.0, 0.0});
  EXPECT_NE(near.strategy, PlanStrategy::AlreadyThere);
  EXPECT_STREQ(toString(PlanReason::GoalFootprintBlocked), "goal_footprint_blocked");
  EXPECT_STREQ(toString(PlanStrategy::LatticeCurves), "lattice_curves");
}

// A failure after a search stopped on its budget proves nothing: budget_exhausted, not no_path.
TEST(PlannerEnds, FallbackOutOfTimeIsBudgetExhausted) {
  auto pm = std::make_shared<const PlanningMap>(deadEndCorridor(), VehicleParams{});
  TrajectoryConfig tc;
  tc.fallback_block_divisors.clear();
  tc.fallback_block_increments.clear();
  tc.hybrid.max_time_s = 1e-6;
  const Planner planner(pm, {}, tc);
  const Pose2 start{12.0, 13.5, kPi}, goal{12.0, 13.5, 0.0};
  const PlanResult r = planner.plan(start, goal);
  ASSERT_FALSE(r) << r.message;
  EXPECT_EQ(r.status, PlanStatus::BudgetExhausted) << r.message;
  EXPECT_EQ(r.reason, PlanReason::Budget);
  // With its budget the hybrid search turns the machine round.
  const PlanResult full = Planner(pm).plan(start, goal);
  ASSERT_TRUE(full) << full.message;
  EXPECT_EQ(full.strategy, PlanStrategy::HybridSearch);
}

// The curve shortcut always finds a chain over the hybrid search's anchors: the anchors' own
// primitives are one. (A greedy shortcut that reached an anchor in the other gear could leave
// the rest unreachable within its cost: held-out dead end 1027 failed so before the gear-keeping
// retry.)
TEST(HybridSearch, ShortcutOverItsAnchorsAlwaysExists) {
  const VehicleParams v;
  int searched = 0;
  for (std::uint64_t seed : {1027ull, 1ull, 2ull, 3ull, 4ull, 5ull}) {
    const Manoeuvre m = generateManoeuvre(ManoeuvreFamily::DeadEnd, seed);
    const FootprintChecker checker(m.map, v);
    const AxleCells axle(checker);
    CurveRules rules = thorRules(v);
    rules.end_relief_m = 0.05;
    rules.end_taper_m = 1.0;
    const HybridSearchResult hs = hybridSearch(checker, axle, rules, m.start, m.goal);
    if (!hs) continue;
    ++searched;
    const auto chain = shortcutAnchors(hs.anchors, checker, rules, 1e-6 * (1.0 + hs.cost));
    ASSERT_TRUE(chain.has_value()) << "seed " << seed;
    EXPECT_LE(chainCost(*chain, rules), hs.cost * (1.0 + 1e-6) + 1e-6 * hs.anchors.size()) << seed;
  }
  EXPECT_GE(searched, 4);
  const Manoeuvre m = generateManoeuvre(ManoeuvreFamily::DeadEnd, 1027);
  const PlanResult r = Planner(std::make_shared<const PlanningMap>(m.map, v)).plan(m.start, m.goal);
  EXPECT_TRUE(r) << r.message;
}
