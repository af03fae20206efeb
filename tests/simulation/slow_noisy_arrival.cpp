// Issue 6's last target, in closed loop on the paper's long drive (Fig. 12b set-up) with the EKF
// and 1 m white GPS at 10 Hz: the final position error with 20 deg IMU yaw noise stays within
// 20 % of the 0.25 deg case, and the settle hold makes both better than driving straight to the
// target. A base seed other than the scenarios' (docs/EXPERIMENTS.md uses those), 60 runs each;
// the bounds carry the sampling noise of 60 runs (p95 of 60 is the 3rd largest).
#include <gtest/gtest.h>

#include <cstdio>

#include "sitenav/io/scenario_io.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

MonteCarloSummary longDrive(const char* scenario, bool settle) {
  io::Scenario sc =
      io::loadScenario((test::sourceDir() / "scenarios" / "paper" / scenario).string());
  sc.controller.settle = settle;
  const PreparedRun p = io::prepareScenario(sc);
  EXPECT_TRUE(static_cast<bool>(p.plan)) << scenario;
  MonteCarloConfig mc;
  mc.runs = 60;
  mc.seed = 2027;
  mc.threads = 2;
  SimulationConfig base = sc.simulation;
  base.record_trace = false;
  return runMonteCarlo(p.problem, base, mc).summary;
}

}  // namespace

TEST(NoisyArrival, YawNoiseOf20DegreesCostsLessThan20Percent) {
  const MonteCarloSummary a = longDrive("fig16_passages_gps1_ekf.yaml", true);
  const MonteCarloSummary b = longDrive("fig19_passages_gps1_yaw20_ekf.yaml", true);
  std::printf("0.25 deg: p50 %.3f p95 %.3f; 20 deg: p50 %.3f p95 %.3f\n",
              a.final_position_error_m.p50, a.final_position_error_m.p95,
              b.final_position_error_m.p50, b.final_position_error_m.p95);
  EXPECT_EQ(a.reached, a.runs);
  EXPECT_EQ(b.reached, b.runs);
  EXPECT_EQ(a.contacts + b.contacts, 0);
  EXPECT_LE(b.final_position_error_m.p50, 1.2 * a.final_position_error_m.p50);
  EXPECT_LE(b.final_position_error_m.p95, 1.2 * a.final_position_error_m.p95);
  EXPECT_LT(a.final_position_error_m.p95, 0.12);
  EXPECT_LT(b.final_position_error_m.p95, 0.12);
  // Without the hold the 20 deg case is clearly worse (the filter's lateral lag at 1.4 m/s).
  const MonteCarloSummary b0 = longDrive("fig19_passages_gps1_yaw20_ekf.yaml", false);
  EXPECT_GT(b0.final_position_error_m.p95, 1.3 * b.final_position_error_m.p95);
}
