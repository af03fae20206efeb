// `sitenav simulate` end to end: exit codes, result.json keys, picture, bad input.
#include <gtest/gtest.h>
#include <unistd.h>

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

// Changing-site runs that once failed (scenarios/regression, issues 16 and 24), with the movers'
// plans unknown (as the files say) and published: never a contact of any kind, standing or
// driving; reached where the plans are published, reached or blocked (naming the mover) where
// they are not. The issue-24 yards are driven for every start_t of the truck, 3 to 36 s.
namespace {
std::string withPlanKnown(std::string text) {
  // Every mover's `loop:` key (block or flow style) gets `plan_known: true` beside it.
  for (const char* value : {"true", "false"})
    for (const bool flow : {true, false}) {
      const std::string loop = std::string("loop: ") + value + (flow ? "," : "\n");
      const std::string known =
          flow ? loop + " plan_known: true," : loop + "    plan_known: true\n";
      for (std::size_t at = text.find(loop); at != std::string::npos;
           at = text.find(loop, at + known.size()))
        text.replace(at, loop.size(), known);
    }
  return text;
}
}  // namespace

TEST_F(SimulateCli, ChangingSiteRegressionsNeverTouchAnything) {
  struct Case {
    const char* file;
    std::vector<int> start_t;  ///< truck start times to drive (empty: the file's own)
    bool known_reaches;        ///< with published plans the run must reach
  };
  std::vector<int> every3;
  for (int t = 3; t <= 36; t += 3) every3.push_back(t);
  const Case cases[] = {{"mover_crossing_23_white1_ekf.yaml", {}, true},
                        {"mover_along_116_correlated_ekf.yaml", {}, true},
                        {"corner_99012_correlated_ekf.yaml", {}, true},
                        {"fast_90108_exact.yaml", {}, true},
                        {"pair_90097_exact.yaml", {}, true},
                        {"pair_100429_white1_ekf.yaml", {}, true},
                        {"why24_full_lane.yaml", every3, true},
                        {"why24_short_lane.yaml", every3, false}};
  const auto dir = sitenav::test::sourceDir() / "scenarios" / "regression";
  for (const Case& c : cases) {
    const std::string text = slurp(dir / c.file);
    std::vector<int> times = c.start_t.empty() ? std::vector<int>{-1} : c.start_t;
    for (const int st : times)
      for (const bool known : {false, true}) {
        std::string scen = text;
        if (st >= 0) {
          const std::string from = "start_t: 3,";
          scen.replace(scen.find(from), from.size(), "start_t: " + std::to_string(st) + ",");
        }
        if (known) scen = withPlanKnown(scen);
        // Beside the original: the map path is relative to the scenario.
        const auto file = dir / ("tmp_" + std::to_string(::getpid()) + "_" + c.file);
        std::ofstream(file) << scen;
        const auto out = dir_ / "result.json";
        const int code = runCli("simulate \"" + file.string() + "\" -o \"" + out.string() + "\"");
        fs::remove(file);
        const auto j = nlohmann::json::parse(slurp(out));
        const std::string what = std::string(c.file) + " start_t " + std::to_string(st) +
                                 (known ? " known: " : " unknown: ") +
                                 j["message"].get<std::string>();
        EXPECT_TRUE(j["collision"].is_null()) << what;
        EXPECT_EQ(j["mover_contacts"], 0) << what;
        EXPECT_GT(j["min_clearance_m"].get<double>(), 0.0) << what;
        if (!j["closest_mover_approach"].is_null())
          EXPECT_GT(j["closest_mover_approach"]["distance_m"].get<double>(), 0.0) << what;
        const std::string status = j["status"];
        if (known && c.known_reaches) {
          EXPECT_EQ(status, "reached") << what;
          EXPECT_EQ(code, 0) << what;
        } else {
          EXPECT_TRUE(status == "reached" || status == "blocked") << what;
          if (status == "blocked") EXPECT_TRUE(j["blocked_by_mover"].is_number()) << what;
        }
      }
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
