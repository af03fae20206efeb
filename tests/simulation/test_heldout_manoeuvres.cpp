// Issue 13 in closed loop on generated manoeuvres (planning/site_generator.hpp), seeds of their
// own (not those of docs/EXPERIMENTS.md): on the mark with exact localization, and never a
// contact under correlated GNSS error (sigma 1 m, tau 60 s) with the EKF.
#include <gtest/gtest.h>

#include <cstdio>

#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

io::Scenario scenarioFor(const Manoeuvre& m, const std::string& localization,
                         const std::string& extra = "") {
  char text[512];
  std::snprintf(text, sizeof text,
                "map: generated.grid\nstart: { x: %.17g, y: %.17g, yaw_deg: %.17g }\n"
                "goal: { x: %.17g, y: %.17g, yaw_deg: %.17g }\nlocalization: %s\n"
                "simulation: { max_time_s: 900, seed: 5 }\n",
                m.start.x, m.start.y, rad2deg(m.start.yaw), m.goal.x, m.goal.y, rad2deg(m.goal.yaw),
                localization.c_str());
  return io::parseScenario(text + extra, "heldout.yaml", ".");
}

std::vector<SimResult> drive(ManoeuvreFamily f, std::uint64_t seed, const std::string& loc,
                             int runs, const std::string& extra = "") {
  const Manoeuvre m = generateManoeuvre(f, seed);
  const io::Scenario sc = scenarioFor(m, loc, extra);
  const PreparedRun p = io::prepareScenario(sc, m.map);
  EXPECT_TRUE(static_cast<bool>(p.plan)) << toString(f) << " " << seed << ": " << p.plan.message;
  if (!p.plan) return {};
  MonteCarloConfig mc;
  mc.runs = runs;
  mc.seed = seed;
  mc.threads = 2;
  SimulationConfig base = sc.simulation;
  base.record_trace = false;
  return runMonteCarlo(p.problem, base, mc).runs;
}

}  // namespace

TEST(HeldoutManoeuvres, ExactLocalizationEndsOnTheMark) {
  for (ManoeuvreFamily f :
       {ManoeuvreFamily::ParallelMove, ManoeuvreFamily::Bay, ManoeuvreFamily::DeadEnd}) {
    for (std::uint64_t seed = 501; seed <= 508; ++seed) {
      for (const SimResult& r : drive(f, seed, "{ mode: exact }", 1)) {
        EXPECT_EQ(r.status, SimStatus::Reached) << toString(f) << " " << seed << ": " << r.message;
        EXPECT_LE(r.final_position_error_m, 0.10) << toString(f) << " " << seed;
        EXPECT_LE(r.final_heading_error_deg, 1.0) << toString(f) << " " << seed;
        EXPECT_GT(r.min_clearance_m, 0.0) << toString(f) << " " << seed;
      }
    }
  }
}

TEST(HeldoutManoeuvres, TheSmallRobotFollowsItsTightTurns) {
  // The 0.5 m robot (0.43 m turning radius) with the follower's defaults, which are Thor's: a
  // 2.5 m look-ahead cut its turns (closed loop, seeds 10001-10010: bay 10009 hit a container,
  // dead_end 10001, 10002 and 10005 looped off the plan to the lateral abort). The look-ahead is
  // now at most the turning radius (forMachine).
  const std::string robot =
      "vehicle: " + (sitenav::test::sourceDir() / "vehicles" / "small_robot.yaml").string() + "\n";
  const std::pair<ManoeuvreFamily, std::uint64_t> cases[] = {{ManoeuvreFamily::Bay, 10009},
                                                             {ManoeuvreFamily::DeadEnd, 10001},
                                                             {ManoeuvreFamily::DeadEnd, 10002},
                                                             {ManoeuvreFamily::DeadEnd, 10005}};
  for (const auto& [f, seed] : cases)
    for (const SimResult& r : drive(f, seed, "{ mode: exact }", 1, robot)) {
      EXPECT_EQ(r.status, SimStatus::Reached) << toString(f) << " " << seed << ": " << r.message;
      EXPECT_GT(r.min_clearance_m, 0.0) << toString(f) << " " << seed;
      EXPECT_LE(r.max_lateral_error_m, 0.25) << toString(f) << " " << seed;
    }
}

static void expectNeverTouches(const std::string& mode) {
  int reached = 0, uncertain = 0, total = 0;
  long samples = 0, inside = 0;
  const std::string loc = "{ mode: " + mode + ", gps_sigma_m: 1.0, gps_correlation_time_s: 60 }";
  for (ManoeuvreFamily f :
       {ManoeuvreFamily::ParallelMove, ManoeuvreFamily::Bay, ManoeuvreFamily::DeadEnd}) {
    for (std::uint64_t seed = 601; seed <= 603; ++seed) {
      for (const SimResult& r : drive(f, seed, loc, 6)) {
        ++total;
        EXPECT_GT(r.min_clearance_m, 0.0) << toString(f) << " " << seed;
        EXPECT_TRUE(r.status == SimStatus::Reached || r.status == SimStatus::StoppedUncertain)
            << toString(f) << " " << seed << ": " << toString(r.status);
        if (r.status == SimStatus::Reached) {
          ++reached;
          // Reached means the machine's own estimate was within the acceptance bound.
          EXPECT_LE((r.final_estimate.position() - r.final_pose.position()).norm(), 5.0);
        }
        if (r.status == SimStatus::StoppedUncertain) {
          ++uncertain;
          EXPECT_EQ(r.abort_reason, AbortReason::Localization);
        }
        samples += r.consistency_samples;
        inside += r.consistency_inside;
      }
    }
  }
  EXPECT_EQ(reached + uncertain, total);
  EXPECT_GT(total, 0);
  // The filter's sigma is honest over the runs (the issue's >= 90 %); a single run of a
  // correlated error may spend long stretches outside 2 sigma.
  ASSERT_GT(samples, 0);
  std::printf("%s: %d runs: %d reached, %d stopped uncertain; true error within 2 sigma %.1f %%\n",
              mode.c_str(), total, reached, uncertain,
              100.0 * static_cast<double>(inside) / static_cast<double>(samples));
  EXPECT_GE(static_cast<double>(inside) / static_cast<double>(samples), 0.9);
}

TEST(HeldoutManoeuvres, CorrelatedGnssNeverTouches) { expectNeverTouches("ekf"); }

// The paper's localizer (the latest fix as it is, its sigma grown by the distance driven since):
// never stopped_short either; what it cannot resolve it reports as stopped_uncertain.
TEST(HeldoutManoeuvres, CorrelatedGnssNeverTouchesWithTheSimpleLocalizer) {
  expectNeverTouches("simple");
}
