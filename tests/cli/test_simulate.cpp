// `sitenav simulate` end to end: exit codes, result.json keys, picture, bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

int runCli(const std::string& args, const fs::path& err_file = {}) {
  std::string cmd = "\"" + sitenav::test::cliPath() + "\" " + args + " > /dev/null";
  cmd += err_file.empty() ? " 2> /dev/null" : " 2> \"" + err_file.string() + "\"";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    dir_ = fs::temp_directory_path() / ("sitenav_cli_simulate_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(SimulateCli, ReachesAndWritesResultAndPicture) {
  const auto scen = sitenav::test::sourceDir() / "scenarios" / "paper" / "fig13_parallel.yaml";
  const auto out = dir_ / "result.json";
  const auto png = dir_ / "run.png";
  ASSERT_EQ(runCli("simulate \"" + scen.string() + "\" -o \"" + out.string() + "\" --image \"" +
                   png.string() + "\""),
            0);
  const auto j = nlohmann::json::parse(slurp(out));
  for (const char* k : {"status", "final_position_error_m", "final_heading_error_deg",
                        "rms_lateral_error_m", "max_lateral_error_m", "min_clearance_m",
                        "duration_s", "distance_m", "planning_time_ms", "trace"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "reached");
  EXPECT_LE(j["final_position_error_m"].get<double>(), 0.10);
  ASSERT_GT(j["trace"].size(), 10u);
  EXPECT_EQ(j["trace"][0].size(), 6u);
  EXPECT_GT(fs::file_size(png), 1000u);
}

// Changing-site runs that once failed (scenarios/regression, issue 16): each reaches without
// touching anything.
TEST_F(SimulateCli, ChangingSiteRegressionsReach) {
  for (const char* name :
       {"mover_crossing_23_white1_ekf.yaml", "mover_along_116_correlated_ekf.yaml"}) {
    SCOPED_TRACE(name);
    const auto scen = sitenav::test::sourceDir() / "scenarios" / "regression" / name;
    const auto out = dir_ / "result.json";
    EXPECT_EQ(runCli("simulate \"" + scen.string() + "\" -o \"" + out.string() + "\""), 0);
    const auto j = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(j["status"], "reached");
    EXPECT_GT(j["min_clearance_m"].get<double>(), 0.0);
  }
}

TEST_F(SimulateCli, NoPathExitsOne) {
  {
    std::ofstream m(dir_ / "walled.grid");
    m << "sitenav-grid\nmap\n";
    for (int j = 0; j < 40; ++j) {
      std::string row(80, '.');
      row[0] = row[79] = '#';
      if (j == 0 || j == 39) row.assign(80, '#');
      row[40] = '#';  // a wall across the whole yard
      m << row << '\n';
    }
    std::ofstream s(dir_ / "s.yaml");
    s << "map: walled.grid\nstart: {x: 15, y: 20, yaw_deg: 0}\ngoal: {x: 65, y: 20, yaw_deg: 0}\n";
  }
  const auto out = dir_ / "r.json";
  EXPECT_EQ(runCli("simulate \"" + (dir_ / "s.yaml").string() + "\" -o \"" + out.string() + "\""),
            1);
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["status"], "no_path");
}

TEST_F(SimulateCli, BadInputExitsTwoNamingTheProblem) {
  const auto err = dir_ / "err.txt";
  EXPECT_EQ(runCli("simulate \"" + (dir_ / "nope.yaml").string() + "\"", err), 2);
  EXPECT_NE(slurp(err).find("nope.yaml"), std::string::npos);
  {
    std::ofstream s(dir_ / "bad.yaml");
    s << "map: x.grid\nstart: {x: 1, y: 1, yaw_deg: 0}\ngoal: {x: 2, y: 2, yaw_deg: 0}\n"
         "localization: {mode: simple, gps_sigma_m: -2}\n";
  }
  EXPECT_EQ(runCli("simulate \"" + (dir_ / "bad.yaml").string() + "\"", err), 2);
  EXPECT_NE(slurp(err).find("gps_sigma_m"), std::string::npos) << slurp(err);
  {
    std::ofstream s(dir_ / "nomap.yaml");
    s << "map: missing.grid\nstart: {x: 1, y: 1, yaw_deg: 0}\ngoal: {x: 2, y: 2, yaw_deg: 0}\n";
  }
  EXPECT_EQ(runCli("simulate \"" + (dir_ / "nomap.yaml").string() + "\"", err), 2);
  EXPECT_NE(slurp(err).find("missing.grid"), std::string::npos) << slurp(err);
  EXPECT_EQ(runCli("simulate"), 2);
  EXPECT_EQ(runCli("simulate x.yaml --runs 0"), 2);
}
