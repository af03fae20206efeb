// The full pipeline: lattice plan -> drivable B-splines -> verification -> repair.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "sitenav/grid/demo_site.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

GridMap openField(int w, int h) {
  GridMap m(w, h, 1.0);
  for (int i = 0; i < w; ++i) m.set(i, 0, true), m.set(i, h - 1, true);
  for (int j = 0; j < h; ++j) m.set(0, j, true), m.set(w - 1, j, true);
  return m;
}

void fillRect(GridMap& m, int x0, int y0, int x1, int y1) {
  for (int j = y0; j < y1; ++j)
    for (int i = x0; i < x1; ++i) m.set(i, j, true);
}

// Every promise of an ok plan: exact end poses, no contact, curvature within the limit,
// segments alternate in gear and join where the machine stops.
void expectValidPlan(const PlanResult& r, const Planner& p, const Pose2& start, const Pose2& goal) {
  ASSERT_TRUE(r) << toString(r.status) << ": " << r.message;
  const auto& segs = r.trajectory.segments();
  ASSERT_FALSE(segs.empty());
  const auto smp = r.trajectory.sample(0.25);
  ASSERT_FALSE(smp.empty());
  EXPECT_LE((smp.front().pose.position() - start.position()).norm(), 1e-9);
  EXPECT_LE(std::abs(normalizeAngle(smp.front().pose.yaw - start.yaw)), 1e-6);
  EXPECT_LE((smp.back().pose.position() - goal.position()).norm(), 1e-9);
  EXPECT_LE(std::abs(normalizeAngle(smp.back().pose.yaw - goal.yaw)), 1e-6);
  for (std::size_t i = 1; i < segs.size(); ++i) {
    EXPECT_NE(segs[i].direction, segs[i - 1].direction);
    const Vec2 a = segs[i - 1].curve.point(segs[i - 1].curve.uMax());
    const Vec2 b = segs[i].curve.point(segs[i].curve.uMin());
    EXPECT_LE((a - b).norm(), 1e-9);
  }
  const double kmax = p.map().vehicle().maxCurvature();
  EXPECT_LE(r.trajectory.maxAbsCurvature(0.02), kmax);
  EXPECT_LE(r.stats.max_abs_curvature, kmax);
  // Independent re-check at a finer spacing.
  TrajectoryCheckOptions o;
  o.spacing = 0.05;
  const TrajectoryCheck c = p.checker().check(r.trajectory, o);
  EXPECT_GT(c.min_clearance_m, 0.0);
  EXPECT_LE(c.max_abs_curvature, kmax);
  EXPECT_GT(r.stats.min_clearance_m, p.requiredClearance());
  EXPECT_NEAR(r.stats.length_m, r.trajectory.length(), 1e-9);
  EXPECT_EQ(r.stats.direction_changes, static_cast<int>(segs.size()) - 1);
}

std::shared_ptr<const PlanningMap> prepare(GridMap m) {
  return std::make_shared<const PlanningMap>(std::move(m), VehicleParams{});
}

// The paper's method alone: splines of the lattice waypoints and their repairs, no curves.
TrajectoryConfig paperOnly() {
  TrajectoryConfig t;
  t.curve_shortcut = false;
  return t;
}

}  // namespace

// The paper's method alone takes the trivial path (Fig. 6); the full planner's direct curve is
// the same 40 m straight, found before any search.
TEST(Planner, Fig11ForwardInTheOpenIsTrivial) {
  const auto map = prepare(openField(100, 60));
  const Pose2 s{20, 30, 0}, g{60, 30, 0};
  const Planner paper(map, {}, paperOnly());
  const PlanResult r = paper.plan(s, g);
  expectValidPlan(r, paper, s, g);
  EXPECT_TRUE(r.stats.trivial);
  EXPECT_EQ(r.stats.expansions, 0u);
  EXPECT_EQ(r.stats.repairs, 0);
  EXPECT_NEAR(r.stats.length_m, 40.0, 1e-6);
  const Planner full(map);
  const PlanResult c = full.plan(s, g);
  expectValidPlan(c, full, s, g);
  EXPECT_EQ(c.strategy, PlanStrategy::AnalyticShot) << c.message;
  EXPECT_EQ(c.stats.expansions, 0u);
  EXPECT_NEAR(c.stats.length_m, 40.0, 1e-6);
}

TEST(Planner, Fig12aAroundAnObstacleForwardOnly) {
  GridMap m = openField(200, 120);
  fillRect(m, 80, 35, 120, 85);
  const Planner p(prepare(m));
  const Pose2 s{20, 60, 0}, g{180, 60, 0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_EQ(r.stats.direction_changes, 0);
  EXPECT_EQ(r.trajectory.segments()[0].direction, Gear::Forward);
}

TEST(Planner, Fig12bDemoSiteLongDrive) {
  const Planner p(prepare(demoSite()));
  for (const DemoTask& t : demoTasks()) {
    const PlanResult r = p.plan(t.start, t.goal);
    expectValidPlan(r, p, t.start, t.goal);
    std::printf("%s: %s  %.1f m, %d changes, k %.3f, clearance %.2f, repairs %d, %.1f ms\n", t.name,
                r.message.c_str(), r.stats.length_m, r.stats.direction_changes,
                r.stats.max_abs_curvature, r.stats.min_clearance_m, r.stats.repairs,
                r.stats.planning_time_ms);
  }
}

TEST(Planner, Fig13ParallelMoveWithObstacleInFront) {
  GridMap m = openField(100, 100);
  fillRect(m, 62, 35, 66, 75);  // a wall 6 m ahead of the machine's front
  const Planner p(prepare(m), PlannerConfig{}, paperOnly());
  const Pose2 s{50, 50, 0}, g{50, 55, 0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_GE(r.stats.direction_changes, 1);
  // With curves the planner may prefer another manoeuvre, never a costlier one.
  const Planner pc(p.mapPtr());
  const PlanResult c = pc.plan(s, g);
  expectValidPlan(c, pc, s, g);
  EXPECT_GT(c.stats.curves, 0);
  EXPECT_LE(c.stats.path_cost, r.stats.path_cost + p.map().blockLength());
}

TEST(Planner, Fig14ParallelRotated180HasBackwardSegments) {
  // 15 m to the side: at 5 m the lattice's reversing 45-degree steps are not drivable by Thor
  // with the default block size and the planner reports infeasible (docs/TRAJECTORY.md).
  GridMap m = openField(100, 100);
  fillRect(m, 62, 30, 66, 80);
  const Planner p(prepare(m), PlannerConfig{}, paperOnly());
  const Pose2 s{50, 50, 0}, g{50, 65, kPi};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  bool backward = false;
  for (const auto& seg : r.trajectory.segments()) backward |= seg.direction == Gear::Backward;
  EXPECT_TRUE(backward);
}

// Beyond the paper: a tight parallel move is one Reeds-Shepp curve (the analytic shot), drivable
// by construction and shorter than any lattice path.
TEST(Planner, ParallelMoveIsOneAnalyticCurve) {
  const Planner p(prepare(openField(100, 100)));
  const Pose2 s{50, 50, 0}, g{50, 55, 0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_TRUE(r.stats.analytic_shot) << r.message;
  EXPECT_GE(r.stats.curves, 1);  // the shot (and the straight final approach when it fits the cost)
  EXPECT_LE(r.stats.curves, 2);
  // The curves may cost up to the slack (one block) more than the lattice path they replace.
  const LatticePlanResult l = planLattice(p.map(), p.config(), s, g);
  ASSERT_TRUE(l);
  EXPECT_LE(r.stats.path_cost, l.stats.cost + l.stats.approach_cost + p.map().blockLength() + 1e-9)
      << r.message;
}

// The lattice refuses a start whose cell is inside the grown obstacles although the machine's
// real footprint stands clear; the analytic shot still drives out.
TEST(Planner, StartInsideGrownObstaclesButFootprintClear) {
  GridMap m = openField(100, 100);
  fillRect(m, 1, 1, 99, 48);  // a wall whose top edge is y = 48
  PlannerConfig wide;
  wide.safety_margin = 1.0;  // growth 3 cells: the start cell (row 50) is grown
  const Planner p(std::make_shared<const PlanningMap>(m, VehicleParams{}, wide), wide);
  const Pose2 s{30, 50.9, 0}, g{70, 58, 0};  // footprint 1.625 m above the wall
  EXPECT_EQ(planLattice(p.map(), p.config(), s, g).status, PlanStatus::StartOccupied);
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_EQ(r.strategy, PlanStrategy::AnalyticShot) << r.message;
  EXPECT_EQ(Planner(p.mapPtr(), wide, paperOnly()).plan(s, g).status, PlanStatus::StartOccupied);
}

// The shortcut replaces lattice detours: on seeded sites it solves at least as many queries as
// the paper's splines with their repairs, with shorter paths.
TEST(Planner, CurveShortcutSolvesMoreWithShorterPaths) {
  int ok_curves = 0, ok_paper = 0, both = 0;
  double ratio_sum = 0.0;
  const TrajectoryConfig paper = paperOnly();
  for (std::uint64_t seed = 3; seed <= 4; ++seed) {
    SiteGeneratorConfig sc;
    sc.size_m = 250.0;
    sc.seed = seed;
    const auto map = prepare(generateSite(sc));
    const Planner pc(map), pp(map, PlannerConfig{}, paper);
    for (const auto& [s, g] : generateQueries(*map, 6, 30.0, 200.0, seed * 13)) {
      const PlanResult rc = pc.plan(s, g), rp = pp.plan(s, g);
      ok_curves += rc ? 1 : 0;
      ok_paper += rp ? 1 : 0;
      if (rc) expectValidPlan(rc, pc, s, g);
      if (rc && rp) {
        ++both;
        ratio_sum += rc.stats.length_m / rp.stats.length_m;
      }
    }
  }
  std::printf("ok with curves %d, paper %d; mean length ratio %.3f over %d\n", ok_curves, ok_paper,
              both ? ratio_sum / both : 0.0, both);
  EXPECT_GE(ok_curves, ok_paper);
  ASSERT_GT(both, 3);
  EXPECT_LT(ratio_sum / both, 0.99);
}

TEST(Planner, TypedFailures) {
  GridMap m = openField(100, 60);
  fillRect(m, 70, 20, 80, 40);
  const Planner p(prepare(m));
  EXPECT_EQ(p.plan({75, 30, 0}, {20, 30, 0}).status, PlanStatus::StartOccupied);
  EXPECT_EQ(p.plan({20, 30, 0}, {75, 30, 0}).status, PlanStatus::GoalOccupied);
  // The target's own cell is free but the machine's body would stand in the block.
  const PlanResult r = p.plan({20, 30, 0}, {65, 30, 0});
  EXPECT_FALSE(r);
  EXPECT_FALSE(r.message.empty());
  QueryOptions tiny;
  PlannerConfig cfg;
  cfg.max_expansions = 1;
  // (with curves an open field is one analytic shot whatever the lattice's budget)
  const Planner pb(prepare(openField(100, 60)), cfg, paperOnly());
  EXPECT_EQ(pb.plan({20, 30, 0}, {50, 40, kPi / 2}).status, PlanStatus::BudgetExhausted);
}

TEST(Planner, AClosedWallIsProvenUnreachableBeforeTheSlowStrategies) {
  // A wall across the field with a gap narrower than the machine (2.55 m): no strategy can pass.
  GridMap m = openField(100, 60);
  fillRect(m, 50, 0, 52, 29);
  fillRect(m, 50, 31, 52, 60);  // a 2-cell gap: rows 29 and 30
  const Planner p(prepare(m));
  const PlanResult r = p.plan({20, 30, 0}, {80, 30, 0});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_EQ(r.reason, PlanReason::Unreachable);
  EXPECT_NE(r.message.find("2-D reachability"), std::string::npos) << r.message;
  EXPECT_FALSE(p.space().mayConnect({20, 30, 0}, {80, 30, 0}, 0.0));
  // A gap of 4 m is not disproved (whether the machine can turn through it is the searches' job).
  GridMap wide = openField(100, 60);
  fillRect(wide, 50, 0, 52, 28);
  fillRect(wide, 50, 32, 52, 60);  // rows 28..31
  EXPECT_TRUE(Planner(prepare(wide)).space().mayConnect({20, 30, 0}, {80, 30, 0}, 0.0));
  // Clearance counts: 4 m less the machine's width leaves 0.72 m each side.
  EXPECT_FALSE(Planner(prepare(wide)).space().mayConnect({20, 30, 0}, {80, 30, 0}, 1.5));
}

TEST(Planner, SeededRandomSitesKeepEveryPromise) {
  // Rates are written to docs/TRAJECTORY.md (the slow test runs more).
  std::map<PlanStatus, int> count;
  int ok = 0, repaired = 0, smoothed = 0, n = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    SiteGeneratorConfig sc;
    sc.size_m = 250.0;
    sc.seed = seed;
    const auto map = prepare(generateSite(sc));
    const Planner p(map);
    for (const auto& [s, g] : generateQueries(*map, 5, 30.0, 200.0, seed * 7)) {
      const PlanResult r = p.plan(s, g);
      ++count[r.status];
      ++n;
      if (r) {
        ++ok;
        repaired += r.stats.repairs > 0;
        smoothed += r.stats.smoothed_segments > 0;
        expectValidPlan(r, p, s, g);
        EXPECT_TRUE(p.space().mayConnect(s, g, p.requiredClearance()));  // sound
      } else {
        std::printf("seed %llu (%.1f,%.1f,%.0f)->(%.1f,%.1f,%.0f): %s: %s\n",
                    static_cast<unsigned long long>(seed), s.x, s.y, rad2deg(s.yaw), g.x, g.y,
                    rad2deg(g.yaw), toString(r.status), r.message.c_str());
      }
    }
  }
  std::printf("queries %d ok %d (smoothed %d, repaired %d) infeasible %d no_path %d\n", n, ok,
              smoothed, repaired, count[PlanStatus::Infeasible], count[PlanStatus::NoPath]);
  EXPECT_GE(n, 8);
  EXPECT_GE(ok, n / 2);
}

// Golden: the paper's situations on the committed scenario maps (scenarios/paper/maps), the
// pictures in docs/img/plan_fig*.png are made from the same inputs with `sitenav plan`.
TEST(Planner, GoldenPaperScenarios) {
  struct Case {
    const char* map;
    Pose2 start, goal;
  };
  const Case cases[] = {
      {"fig11_open.grid", {12, 20, 0}, {60, 20, 0}},
      {"fig12a_obstacle.grid", {15, 40, 0}, {125, 40, 0}},
      {"fig12b_passages.grid", {15, 80, 0}, {160, 50, 0}},
      {"fig13_parallel.grid", {25, 20, 0}, {25, 25, 0}},
      {"fig14_parallel_rotated.grid", {25, 20, 0}, {25, 25, kPi}},
  };
  const auto dir = test::sourceDir() / "scenarios" / "paper" / "maps";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.map);
    const Planner p(prepare(loadMap((dir / c.map).string())), PlannerConfig{}, paperOnly());
    const PlanResult r = p.plan(c.start, c.goal);
    expectValidPlan(r, p, c.start, c.goal);
    const Planner pc(p.mapPtr());
    const PlanResult rc = pc.plan(c.start, c.goal);
    expectValidPlan(rc, pc, c.start, c.goal);
    EXPECT_LE(rc.stats.path_cost, r.stats.path_cost + p.map().blockLength());
    const std::string m = c.map;
    if (m.starts_with("fig11")) {
      EXPECT_TRUE(r.stats.trivial);
      EXPECT_NEAR(r.stats.length_m, 48.0, 1e-6);
    }
    if (m.starts_with("fig12")) {
      EXPECT_EQ(r.stats.direction_changes, 0);  // long drives: forward only
      EXPECT_LT(r.stats.length_m, 1.25 * (c.goal.position() - c.start.position()).norm());
    }
    if (m.starts_with("fig13")) {
      EXPECT_GE(r.stats.direction_changes, 1);
    }
    if (m.starts_with("fig14")) {
      EXPECT_LE(std::abs(normalizeAngle(r.trajectory.sample(1.0).back().pose.yaw - kPi)), 1e-6);
    }
  }
}

// Rates for docs/TRAJECTORY.md (run by hand: --gtest_also_run_disabled_tests
// --gtest_filter='*Rates*'): 6 seeded 250 m sites x 25 queries 30-200 m apart.
// SITENAV_PAPER_ONLY=1 measures the paper's method alone (curve_shortcut off).
TEST(Planner, DISABLED_RepairAndInfeasibleRates) {
  const bool paper_only = std::getenv("SITENAV_PAPER_ONLY") != nullptr;
  std::printf("%s\n", paper_only ? "paper's method only" : "defaults (curves on)");
  std::map<PlanStatus, int> count;
  std::map<std::string, int> by_strategy;
  int n = 0, ok = 0, paper = 0, smoothed_only = 0, replanned = 0, coarse = 0, shot = 0, cut = 0,
      hybrid = 0;
  std::vector<double> times;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SiteGeneratorConfig sc;
    sc.size_m = 250.0;
    sc.seed = seed;
    const auto map = prepare(generateSite(sc));
    const Planner p(map, PlannerConfig{}, paper_only ? paperOnly() : TrajectoryConfig{});
    for (const auto& [s, g] : generateQueries(*map, 25, 30.0, 200.0, seed * 101)) {
      const PlanResult r = p.plan(s, g);
      ++n;
      ++count[r.status];
      times.push_back(r.stats.planning_time_ms);
      if (!r) {
        std::printf("  seed %llu (%.1f,%.1f,%.0f)->(%.1f,%.1f,%.0f): %s: %s\n",
                    static_cast<unsigned long long>(seed), s.x, s.y, rad2deg(s.yaw), g.x, g.y,
                    rad2deg(g.yaw), toString(r.status), r.message.c_str());
        continue;
      }
      ++ok;
      ++by_strategy[toString(r.strategy)];
      expectValidPlan(r, p, s, g);
      if (r.stats.hybrid_search)
        ++hybrid;
      else if (r.stats.analytic_shot)
        ++shot;
      else if (r.stats.curves > 0)
        ++cut;
      else if (r.stats.block_size_cells != map->blockSize())
        ++coarse;
      else if (r.stats.repairs > 0)
        ++replanned;
      else if (r.stats.smoothed_segments > 0)
        ++smoothed_only;
      else
        ++paper;
    }
  }
  std::sort(times.begin(), times.end());
  std::printf(
      "queries %d: ok %d (analytic shot %d, lattice shortcut by curves %d, hybrid search %d, "
      "paper splines as they are %d, smoothed %d, re-planned %d, coarser blocks %d); "
      "infeasible %d, no_path %d, budget %d, other %d\n",
      n, ok, shot, cut, hybrid, paper, smoothed_only, replanned, coarse,
      count[PlanStatus::Infeasible], count[PlanStatus::NoPath], count[PlanStatus::BudgetExhausted],
      n - ok - count[PlanStatus::Infeasible] - count[PlanStatus::NoPath] -
          count[PlanStatus::BudgetExhausted]);
  std::printf("by strategy:");
  for (const auto& [name, k] : by_strategy) std::printf(" %s %d", name.c_str(), k);
  std::printf("\ntime ms: median %.1f p95 %.1f max %.1f\n", times[times.size() / 2],
              times[times.size() * 95 / 100], times.back());
}

// --- the strategies: each gives a plan the strategies before it in its list could not --------

namespace {

PlannerConfig only(std::vector<StrategyKind> kinds) {
  PlannerConfig c;
  c.strategies = std::move(kinds);
  return c;
}

// The lattice alone fails on (s, g); the lattice followed by `kind` gives a valid plan, from it.
void expectOnlyWith(const std::shared_ptr<const PlanningMap>& map, const Pose2& s, const Pose2& g,
                    StrategyKind kind, PlanStrategy expected) {
  const PlanResult lattice_only = Planner(map, only({StrategyKind::Lattice})).plan(s, g);
  EXPECT_FALSE(lattice_only) << toString(kind);
  const Planner p(map, only({StrategyKind::Lattice, kind}));
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_EQ(r.strategy, expected) << r.message;
}

}  // namespace

// A block between the ends stops every short direct curve: on a map coarse against the machine
// (Thor at 1 m) the lattice is the first search, and the plan is its.
TEST(Strategies, LatticeFirst) {
  GridMap m = openField(100, 60);
  fillRect(m, 40, 10, 50, 50);
  const Planner p(prepare(std::move(m)));
  const Pose2 s{20.0, 30.0, 0.0}, g{75.0, 30.0, 0.0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_EQ(r.strategy, PlanStrategy::LatticeCurves) << r.message;
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].strategy, PlanStrategy::AnalyticShot);
  EXPECT_NE(r.attempts[0].status, PlanStatus::Ok);
  EXPECT_EQ(r.attempts[1].strategy, PlanStrategy::Lattice);
}

// The cheapest complete proof first: a query one curve solves gets it before any search (no
// lattice, no expansions), within the direct curve's share of the deadline.
TEST(Strategies, TheDirectCurveComesBeforeAnySearch) {
  const Planner p(prepare(openField(100, 60)));
  const Pose2 s{20.0, 20.0, 0.0}, g{70.0, 24.0, 0.0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_EQ(r.strategy, PlanStrategy::AnalyticShot) << r.message;
  EXPECT_TRUE(r.stats.analytic_shot);
  EXPECT_EQ(r.stats.expansions, 0u);
  ASSERT_EQ(r.attempts.size(), 1u);
  EXPECT_EQ(r.attempts[0].strategy, PlanStrategy::AnalyticShot);
  EXPECT_LE(r.attempts[0].share_ms, 0.05 * 1e3 * p.config().time_budget_s);
  // The lattice's own plan is no shorter than the direct curve by more than its slack.
  const PlanResult lat = Planner(p.mapPtr(), only({StrategyKind::Lattice})).plan(s, g);
  ASSERT_TRUE(lat) << lat.message;
  EXPECT_LE(r.stats.path_cost, lat.stats.path_cost + p.map().blockLength() + 1e-9);
  // Without the analytic shot among the allowed strategies no direct curve is tried.
  ASSERT_FALSE(lat.attempts.empty());
  EXPECT_EQ(lat.attempts[0].strategy, PlanStrategy::Lattice);
}

// A direct curve that would have to loop round what blocks the short ones is no sensible
// answer: a wall across the way leaves only long curves, and the searches plan round it.
TEST(Strategies, ABlockedDirectCurveLeavesItToTheSearches) {
  GridMap m = openField(120, 80);
  fillRect(m, 55, 1, 60, 65);  // a wall with a gap at the top
  const Planner p(prepare(std::move(m)));
  const Pose2 s{30.0, 20.0, 0.0}, g{90.0, 20.0, 0.0};
  const PlanResult r = p.plan(s, g);
  expectValidPlan(r, p, s, g);
  EXPECT_NE(r.strategy, PlanStrategy::AnalyticShot) << r.message;
  ASSERT_GE(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].strategy, PlanStrategy::AnalyticShot);
  EXPECT_NE(r.attempts[0].status, PlanStatus::Ok);
}

// A wall with an 8 m gap: the grown gap is narrower than one 4 m block wherever it lies, so the
// site's blocks close it; the 2 m blocks of the finer map pass it.
TEST(Strategies, FinerBlocksPassAGapTheSiteBlocksClose) {
  GridMap m = openField(100, 90);
  fillRect(m, 40, 1, 42, 41);   // x 40..41, y 1..40
  fillRect(m, 40, 49, 42, 89);  // x 40..41, y 49..88
  expectOnlyWith(prepare(std::move(m)), {20.0, 20.0, 0.0}, {70.0, 70.0, 0.0},
                 StrategyKind::FinerBlocks, PlanStrategy::FinerBlocks);
}

// The paper's method alone (no curves): the first generated query whose lattice spline cannot be
// made drivable on the site's blocks, and is on a coarser block map.
TEST(Strategies, CoarserBlocksGiveGentlerTurns) {
  bool found = false;
  for (std::uint64_t seed = 1; seed <= 6 && !found; ++seed) {
    SiteGeneratorConfig sc;
    sc.size_m = 250.0;
    sc.seed = seed;
    const auto map = prepare(generateSite(sc));
    const Planner with(map, only({StrategyKind::Lattice, StrategyKind::CoarserBlocks}),
                       paperOnly());
    const Planner without(map, only({StrategyKind::Lattice}), paperOnly());
    for (const auto& [s, g] : generateQueries(*map, 25, 30.0, 200.0, seed * 101)) {
      const PlanResult r = with.plan(s, g);
      if (r.strategy != PlanStrategy::CoarserBlocks) continue;
      expectValidPlan(r, with, s, g);
      const PlanResult w = without.plan(s, g);
      EXPECT_EQ(w.status, PlanStatus::Infeasible) << w.message;
      EXPECT_EQ(w.reason, PlanReason::NoDrivableTrajectory);
      found = true;
      break;
    }
  }
  EXPECT_TRUE(found) << "no query needed the coarser block maps";
}

// A start 3 m from a wall: its cell is in the grown obstacles (the lattice refuses it), while the
// real footprint keeps its clearance and one curve drives away.
TEST(Strategies, AnalyticShotLeavesAStartInTheGrownObstacles) {
  expectOnlyWith(prepare(openField(80, 40)), {20.0, 3.0, 0.0}, {50.0, 10.0, 0.0},
                 StrategyKind::AnalyticShot, PlanStrategy::AnalyticShot);
}

// A target across a 14 m corridor: both alternate goals (8 m in front and behind) lie in the
// walls, so the lattice cannot arrive with the target's heading; it arrives along the corridor
// and curves turn the machine onto the target.
TEST(Strategies, RotatedHeadingArrivesAlongTheCorridor) {
  GridMap m = openField(100, 34);
  fillRect(m, 0, 0, 100, 10);   // y 0..9
  fillRect(m, 0, 24, 100, 34);  // y 24..33
  expectOnlyWith(prepare(std::move(m)), {15.0, 17.0, 0.0}, {60.0, 17.0, kPi / 2},
                 StrategyKind::RotatedHeading, PlanStrategy::RotatedHeading);
}

// The first search from the query's findings: the same site at 1 m and at 0.25 m with a target
// 0.45 m beside a wall and the direct curve blocked. At 1 m (4-cell blocks) the lattice searches
// first; at 0.25 m (16-cell blocks, a map fine against the machine) the tight target puts the
// hybrid search first. Both plan.
TEST(Strategies, AFineMapWithATightEndSearchesWithTheHybridSearchFirst) {
  for (const double res : {1.0, 0.25}) {
    GridMap m(static_cast<int>(100 / res), static_cast<int>(60 / res), res);
    const auto wall = [&](double x0, double y0, double x1, double y1) {
      for (int j = 0; j < m.height(); ++j)
        for (int i = 0; i < m.width(); ++i) {
          const Vec2 c = m.cellCenter(i, j);
          if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) m.set(i, j, true);
        }
    };
    wall(0, 0, 100, 1), wall(0, 59, 100, 60), wall(0, 0, 1, 60), wall(99, 0, 100, 60);
    wall(45, 0, 48, 40);  // the direct curves cross it
    const VehicleParams v;
    const Pose2 s{20.0, 20.0, 0.0}, g{75.0, 10.0, 0.0};
    wall(60, 0, 95, 10.0 - 0.5 * v.width - v.safety_margin_m - 0.45);  // beside the target
    const Planner p(std::make_shared<const PlanningMap>(std::move(m), v));
    const PlanResult r = p.plan(s, g);
    expectValidPlan(r, p, s, g);
    ASSERT_GE(r.attempts.size(), 2u) << res << ": " << r.message;
    EXPECT_NE(r.attempts[0].status, PlanStatus::Ok) << res;
    EXPECT_EQ(r.attempts[1].strategy,
              res < 0.5 ? PlanStrategy::HybridSearch : PlanStrategy::Lattice)
        << res << ": " << r.message;
  }
}

TEST(Strategies, NamesRoundTrip) {
  for (StrategyKind k : PlannerConfig{}.strategies)
    EXPECT_EQ(strategyKindFromString(toString(k)), k);
  EXPECT_FALSE(strategyKindFromString("dijkstra"));
  EXPECT_EQ(PlannerConfig{}.strategies.front(), StrategyKind::Lattice);
}
