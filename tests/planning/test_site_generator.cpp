// The seeded construction-site generator and query generator (used by benchmarks and peers).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/route_search.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/render/canvas.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav {
namespace {

TEST(SiteGenerator, DeterministicFencedAndPlausible) {
  SiteGeneratorConfig c;
  c.size_m = 300.0;
  c.seed = 7;
  const GridMap a = generateSite(c);
  const GridMap b = generateSite(c);
  EXPECT_EQ(a, b) << "same seed, same site";
  c.seed = 8;
  EXPECT_NE(generateSite(c), a) << "another seed, another site";
  ASSERT_EQ(a.width(), 300);
  ASSERT_EQ(a.height(), 300);
  for (int k = 0; k < 300; ++k) {
    EXPECT_TRUE(a.occupied(k, 0));
    EXPECT_TRUE(a.occupied(k, 299));
    EXPECT_TRUE(a.occupied(0, k));
    EXPECT_TRUE(a.occupied(299, k));
  }
  const double share = static_cast<double>(a.occupiedCount()) / static_cast<double>(a.cellCount());
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.45);
  c.resolution = 0.5;
  EXPECT_EQ(generateSite(c).width(), 600);
  c.size_m = -1.0;
  EXPECT_THROW(generateSite(c), std::invalid_argument);
}

TEST(SiteGenerator, FreeSpaceIsConnectedForTheMachine) {
  // The roads keep the yard connected after growing by the machine's half width: the largest
  // free region of the grown block map holds nearly all free blocks.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SiteGeneratorConfig c;
    c.size_m = 400.0;
    c.seed = seed;
    const PlanningMap pm(generateSite(c), VehicleParams{});
    const GridMap& b = pm.blocks();
    std::size_t free_blocks = 0;
    Cell any{-1, -1};
    for (int j = 0; j < b.height(); ++j)
      for (int i = 0; i < b.width(); ++i)
        if (!b.occupied(i, j)) {
          ++free_blocks;
          if (any.i < 0 && i > b.width() / 3 && j > b.height() / 3) any = {i, j};
        }
    ASSERT_GE(any.i, 0);
    RouteSearch rs(b);
    std::vector<float> field;
    rs.distanceField(any, field);
    std::size_t reached = 0;
    for (float f : field) reached += f < RouteSearch::kUnreachable ? 1 : 0;
    EXPECT_GT(static_cast<double>(reached), 0.85 * static_cast<double>(free_blocks))
        << "seed " << seed;
  }
}

TEST(SiteGenerator, QueriesAreFreeReachableAndInRange) {
  SiteGeneratorConfig c;
  c.size_m = 400.0;
  c.seed = 11;
  const PlanningMap pm(generateSite(c), VehicleParams{});
  const auto q = generateQueries(pm, 40, 100.0, 300.0, 5);
  ASSERT_EQ(q.size(), 40u);
  EXPECT_EQ(generateQueries(pm, 40, 100.0, 300.0, 5).front().first.x, q.front().first.x);
  int ok = 0;
  for (const auto& [s, g] : q) {
    const double d = (g.position() - s.position()).norm();
    EXPECT_GE(d, 100.0 - 1e-9);
    EXPECT_LE(d, 300.0 + 1e-9);
    EXPECT_TRUE(footprintFree(pm, s));
    EXPECT_TRUE(footprintFree(pm, g));
    EXPECT_FALSE(pm.grown().occupiedAt(s.position()));
    const auto r = planLattice(pm, {}, s, g);
    ok += r.status == PlanStatus::Ok ? 1 : 0;
  }
  EXPECT_GE(ok, 36) << "most generated queries are plannable";
  // Optional picture for eyeballing: SITENAV_SITE_PICTURE=/tmp/site.png
  if (const char* out = std::getenv("SITENAV_SITE_PICTURE"); out && *out) {
    render::Canvas cv(out, render::View::of(pm.original()));
    cv.drawMap(pm.original(), &pm.grown(), &pm.blocks());
    for (const auto& [s, g] : q) {
      const auto r = planLattice(pm, {}, s, g);
      for (const auto& seg : r.segments) {
        std::vector<Vec2> pts;
        for (const auto& w : seg.waypoints) pts.push_back(w.position());
        cv.drawPolyline(pts, seg.direction == Gear::Forward ? render::colors::kForward
                                                            : render::colors::kBackward);
      }
      cv.drawPose(s, pm.vehicle(), render::colors::kStart);
      cv.drawPose(g, pm.vehicle(), render::colors::kTarget);
    }
    cv.drawScaleBar();
    cv.finish();
  }
}

TEST(SiteGenerator, FootprintCheckSeesObstaclesUnderTheMachine) {
  GridMap m(40, 40, 1.0);
  m.set(25, 20, true);
  const PlanningMap pm(m, VehicleParams{}, PlannerConfig{});
  EXPECT_FALSE(footprintFree(pm, Pose2{20.5, 20.5, 0.0}));  // 4.5 m ahead of the rear axle
  EXPECT_TRUE(footprintFree(pm, Pose2{20.5, 24.5, 0.0}));   // 4 m to the side
  EXPECT_FALSE(footprintFree(pm, Pose2{25.5, 17.0, kPi / 2}));
  EXPECT_FALSE(footprintFree(pm, Pose2{1.0, 20.0, 0.0})) << "rear beyond the map edge";
}

// The held-out manoeuvre families: deterministic, end poses clear by 0.5 m (not yards), and
// solvable by the planner (the families are meant to be feasible).
TEST(ManoeuvreGenerator, FamiliesAreDeterministicClearAndPlannable) {
  for (ManoeuvreFamily f :
       {ManoeuvreFamily::ParallelMove, ManoeuvreFamily::Bay, ManoeuvreFamily::DeadEnd}) {
    int ok = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const Manoeuvre m = generateManoeuvre(f, seed);
      const Manoeuvre again = generateManoeuvre(f, seed);
      ASSERT_EQ(m.map.data(), again.map.data());
      EXPECT_EQ(m.start.x, again.start.x);
      const FootprintChecker checker(m.map, VehicleParams{});
      EXPECT_GE(checker.clearance(m.start), 0.5) << toString(f) << " " << seed;
      EXPECT_GE(checker.clearance(m.goal), 0.5) << toString(f) << " " << seed;
      const auto pm = std::make_shared<const PlanningMap>(m.map, VehicleParams{});
      PlannerConfig c;
      c.time_budget_s = 5.0;
      ok += Planner(pm, c).plan(m.start, m.goal) ? 1 : 0;
    }
    EXPECT_GE(ok, 10) << toString(f);
  }
  const Manoeuvre y = generateManoeuvre(ManoeuvreFamily::Yard, 3);
  EXPECT_GE(y.map.width(), 250);
  EXPECT_LE(y.map.width(), 1000);
  EXPECT_GT((y.start.position() - y.goal.position()).norm(), 29.0);
}

}  // namespace
}  // namespace sitenav
