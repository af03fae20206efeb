// Golden closed-loop targets (issue 5) on every paper scenario of Figs. 11-14 and on seeded
// random sites, exact localization: reached, final error <= 0.10 m / 1 deg, RMS lateral error
// <= 0.15 m, max <= 0.5 m, no contact on the true footprint, no NaN, monotone trace.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "sitenav/io/map_io.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/simulation/simulator.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

void expectGolden(const SimResult& r, const std::string& what) {
  EXPECT_EQ(r.status, SimStatus::Reached) << what << ": " << r.message;
  EXPECT_LE(r.final_position_error_m, 0.10) << what;
  EXPECT_LE(r.final_heading_error_deg, 1.0) << what;
  EXPECT_LE(r.rms_lateral_error_m, 0.15) << what;
  EXPECT_LE(r.max_lateral_error_m, 0.5) << what;
  EXPECT_GT(r.min_clearance_m, 0.0) << what;
  ASSERT_FALSE(r.trace.empty()) << what;
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    const TraceRow& t = r.trace[i];
    ASSERT_TRUE(std::isfinite(t.t) && std::isfinite(t.x) && std::isfinite(t.y) &&
                std::isfinite(t.yaw) && std::isfinite(t.v) && std::isfinite(t.steer))
        << what << " row " << i;
    if (i > 0) {
      ASSERT_GT(t.t, r.trace[i - 1].t) << what << " row " << i;
    }
  }
  for (double v : {r.final_position_error_m, r.final_heading_error_deg, r.rms_lateral_error_m,
                   r.max_lateral_error_m, r.min_clearance_m, r.duration_s, r.distance_m})
    EXPECT_TRUE(std::isfinite(v)) << what;
}

struct PaperCase {
  const char* file;
  int min_segments;  ///< what the paper's figure shows (1 = forward only)
};

class PaperScenario : public ::testing::TestWithParam<PaperCase> {};

}  // namespace

TEST_P(PaperScenario, ReachesTheTargetOnTheMark) {
  const auto path = (test::sourceDir() / "scenarios" / "paper" / GetParam().file).string();
  const io::Scenario sc = io::loadScenario(path);
  ASSERT_EQ(sc.simulation.localization, LocalizationMode::Exact);
  const PreparedRun prepared = io::prepareScenario(sc);
  const PlanResult& plan = prepared.plan;
  ASSERT_TRUE(plan) << toString(plan.status) << ": " << plan.message;
  const SimulationProblem& p = prepared.problem;
  const SimResult r = simulate(p, sc.simulation);
  expectGolden(r, GetParam().file);
  EXPECT_GE(r.segments_driven, GetParam().min_segments);
  EXPECT_EQ(r.segments_driven, static_cast<int>(plan.trajectory.segments().size()));
}

INSTANTIATE_TEST_SUITE_P(Figures, PaperScenario,
                         ::testing::Values(PaperCase{"fig11_forward_open.yaml", 1},
                                           PaperCase{"fig12a_around_obstacle.yaml", 1},
                                           PaperCase{"fig12b_passages.yaml", 1},
                                           PaperCase{"fig13_parallel.yaml", 2},
                                           PaperCase{"fig14_parallel_rotated.yaml", 1}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(RandomSites, GoldenTargetsOnSeededSites) {
  int driven = 0;
  for (std::uint64_t seed : {3u, 7u}) {
    SiteGeneratorConfig gc;
    gc.size_m = 160.0;
    gc.seed = seed;
    const GridMap site = generateSite(gc);
    const VehicleParams veh;
    auto pm = std::make_shared<const PlanningMap>(site, veh);
    const Planner planner(pm);
    auto checker = std::make_shared<const FootprintChecker>(site, veh);
    for (const auto& [s, g] : generateQueries(*pm, 4, 20.0, 120.0, seed)) {
      const PlanResult plan = planner.plan(s, g);
      if (!plan) continue;  // planning failures are the planner's tests' business
      SimulationProblem p;
      p.checker = checker;
      p.trajectory = plan.trajectory;
      p.start = s;
      p.goal = g;
      expectGolden(simulate(p, SimulationConfig{}), "site seed " + std::to_string(seed));
      ++driven;
    }
  }
  EXPECT_GE(driven, 3) << "too few plannable queries to say anything";
}
