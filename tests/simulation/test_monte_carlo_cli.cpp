// `sitenav simulate --runs N`: bad noise parameters answer exit 2 naming the key; the Monte
// Carlo JSON has runs + summary and is identical with 1 and 2 threads. Small N only.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/test_data.hpp"

namespace {

namespace fs = std::filesystem;

struct Cli {
  int exit_code = -1;
  std::string err;
};

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    dir_ = fs::temp_directory_path() /
           ("sitenav_mc_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// A copy of the Fig. 15 set-up with the given localization line.
  std::string scenario(const std::string& localization, const std::string& name = "s.yaml") {
    const fs::path map = sitenav::test::sourceDir() / "scenarios/paper/maps/fig13_parallel.grid";
    const fs::path p = dir_ / name;
    std::ofstream(p) << "map: " << map.string() << "\n"
                     << "start: { x: 25.0, y: 20.0, yaw_deg: 0 }\n"
                     << "goal:  { x: 25.0, y: 25.0, yaw_deg: 0 }\n"
                     << "controller: { max_lateral_error: 30.0 }\n"
                     << "localization: " << localization << "\n"
                     << "simulation: { dt_s: 0.01, max_time_s: 200, seed: 3 }\n";
    return p.string();
  }
  Cli run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    std::string cmd = "'";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on a + chain
    cmd += sitenav::test::cliPath();
    cmd += "' simulate ";
    cmd += args;
    cmd += " >/dev/null 2>'";
    cmd += err.string();
    cmd += "'";
    const int st = std::system(cmd.c_str());
    Cli c;
    c.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    c.err = ss.str();
    return c;
  }
  fs::path dir_;
};

TEST_F(SimulateCli, NegativeSigmaIsExit2) {
  const Cli c = run(scenario("{ mode: ekf, gps_sigma_m: -1.0 }") + " --runs 3");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("gps_sigma_m"), std::string::npos) << c.err;
}

TEST_F(SimulateCli, ZeroRateIsExit2) {
  const Cli c = run(scenario("{ mode: simple, gps_rate_hz: 0 }"));
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("gps_rate_hz"), std::string::npos) << c.err;
}

TEST_F(SimulateCli, NegativeYawSigmaIsExit2) {
  const Cli c = run(scenario("{ mode: ekf, imu_yaw_sigma_deg: -0.25 }") + " --runs 2");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("imu_yaw_sigma_deg"), std::string::npos) << c.err;
}

TEST_F(SimulateCli, RunsJsonIdenticalWithOneAndTwoThreads) {
  const std::string s = scenario("{ mode: ekf, gps_sigma_m: 2.0, imu_yaw_sigma_deg: 0.25 }");
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.json").string();
  const Cli ca = run(s + " --runs 4 --seed 9 --threads 1 -o " + a);
  const Cli cb = run(s + " --runs 4 --seed 9 --threads 2 -o " + b);
  ASSERT_NE(ca.exit_code, 2) << ca.err;
  EXPECT_EQ(ca.exit_code, cb.exit_code);
  EXPECT_TRUE(ca.err.find('\r') == std::string::npos) << "progress only on a terminal";
  nlohmann::json ja, jb;
  std::ifstream(a) >> ja;
  std::ifstream(b) >> jb;
  ASSERT_EQ(ja["runs"].size(), 4u);
  // Everything but the wall-clock planning time must agree.
  for (auto* j : {&ja, &jb})
    for (auto& r : (*j)["runs"]) r.erase("planning_time_ms");
  EXPECT_EQ(ja["runs"], jb["runs"]);
  EXPECT_EQ(ja["summary"], jb["summary"]);
  for (const char* key :
       {"success_rate", "final_position_error_m", "final_heading_error_deg", "rms_lateral_error_m",
        "max_lateral_error_m", "min_clearance_m", "contacts"})
    EXPECT_TRUE(ja["summary"].contains(key)) << key;
  for (const char* key :
       {"status", "final_position_error_m", "final_heading_error_deg", "rms_lateral_error_m",
        "max_lateral_error_m", "min_clearance_m", "duration_s", "distance_m", "seed"})
    EXPECT_TRUE(ja["runs"][0].contains(key)) << key;
  EXPECT_FALSE(ja["runs"][0].contains("trace"));
  EXPECT_NE(ja["runs"][0]["seed"], ja["runs"][1]["seed"]);
}

}  // namespace
