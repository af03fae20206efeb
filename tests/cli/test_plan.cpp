// `sitenav plan` end to end: plan.json keys (docs/FORMATS.md), exit codes 0/1/2, pictures, bad
// input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

class PlanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    dir_ = fs::temp_directory_path() /
           ("sitenav_cli_plan_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // 80 x 50 cells of 1 m: a fenced yard with a block of material at x 50..57, y 10..25.
    std::string g = "sitenav-grid\nresolution 1\norigin 0 0\nmap\n";
    for (int j = 49; j >= 0; --j) {
      for (int i = 0; i < 80; ++i) {
        const bool fence = i == 0 || j == 0 || i == 79 || j == 49;
        const bool pile = i >= 50 && i < 58 && j >= 10 && j < 25;
        g += fence || pile ? '#' : '.';
      }
      g += '\n';
    }
    write("site.grid", g);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  CliRun run(const std::string& args) {
    const auto r = sitenav::test::runCliIn(dir_.string(), "plan " + args);
    return {r.code, r.out, r.err};
  }
  fs::path dir_;
};

}  // namespace

TEST_F(PlanCli, WritesEveryPlanJsonKey) {
  const CliRun r = run("--map " + path("site.grid") + " --start 15,15,0 --goal 65,35,90 -o " +
                       path("plan.json") + " --image " + path("plan.png"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("status ok"), std::string::npos);
  EXPECT_GT(fs::file_size(path("plan.png")), 1000u);
  const auto j = nlohmann::json::parse(slurp(path("plan.json")));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_TRUE(j.at("message").is_string());
  ASSERT_GE(j.at("segments").size(), 1u);
  for (const auto& s : j.at("segments")) {
    EXPECT_TRUE(s.at("direction") == "forward" || s.at("direction") == "backward");
    ASSERT_GE(s.at("waypoints").size(), 2u);
    EXPECT_EQ(s.at("waypoints")[0].size(), 3u);
    const auto& b = s.at("bspline");
    EXPECT_EQ(b.at("degree"), 3);
    EXPECT_EQ(b.at("knots").size(), b.at("control_points").size() + 4);
    EXPECT_EQ(b.at("control_points")[0].size(), 2u);
    // 2n+2 control points for the n+1 waypoints the spline interpolates.
    EXPECT_EQ(b.at("control_points").size(), 2 * s.at("spline_waypoints").size());
  }
  const auto& smp = j.at("samples");
  ASSERT_GT(smp.size(), 10u);
  double prev_s = -1;
  for (const auto& p : smp) {
    for (const char* k : {"s", "x", "y", "yaw", "curvature", "direction", "segment"})
      ASSERT_TRUE(p.contains(k)) << k;
    EXPECT_TRUE(p.at("direction") == 1 || p.at("direction") == -1);
    if (prev_s >= 0) {
      EXPECT_LE(p.at("s").get<double>() - prev_s, 0.25 + 1e-9);
    }
    prev_s = p.at("s").get<double>();
  }
  EXPECT_NEAR(smp.front().at("x").get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(smp.back().at("x").get<double>(), 65.0, 1e-9);
  EXPECT_NEAR(smp.back().at("y").get<double>(), 35.0, 1e-9);
  const auto& st = j.at("stats");
  for (const char* k : {"planning_time_ms", "expansions", "length_m", "direction_changes",
                        "max_abs_curvature", "min_clearance_m", "trivial"})
    ASSERT_TRUE(st.contains(k)) << k;
  EXPECT_LE(st.at("max_abs_curvature").get<double>(), std::tan(30.0 * M_PI / 180) / 2.8);
  EXPECT_GT(st.at("min_clearance_m").get<double>(), 0.0);
  EXPECT_FALSE(st.at("trivial").get<bool>());
}

// A straight drive in the open: the direct curve (one straight) before any search, the same
// 30 m the paper's trivial path (Fig. 6) drove.
TEST_F(PlanCli, SvgPictureAndStraightPlan) {
  const CliRun r = run("--map " + path("site.grid") + " --start 10,40,0 --goal 40,40,0 --image " +
                       path("plan.svg") + " -o " + path("p.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(path("plan.svg")).find("<svg"), std::string::npos);
  const auto st = nlohmann::json::parse(slurp(path("p.json"))).at("stats");
  EXPECT_EQ(st.at("strategy").get<std::string>(), "analytic_shot");
  EXPECT_NEAR(st.at("length_m").get<double>(), 30.0, 1e-6);
  EXPECT_EQ(st.at("direction_changes").get<int>(), 0);
  EXPECT_EQ(st.at("expansions").get<int>(), 0);
}

TEST_F(PlanCli, PlanningFailureIsExit1) {
  const CliRun r =
      run("--map " + path("site.grid") + " --start 15,15,0 --goal 53,15,0 -o " + path("f.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("status goal_occupied"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(path("f.json")));
  EXPECT_EQ(j.at("status"), "goal_occupied");
  EXPECT_TRUE(j.at("segments").empty());
}

TEST_F(PlanCli, BadInputIsExit2WithOneLine) {
  const std::string m = "--map " + path("site.grid");
  auto expect2 = [&](const std::string& args, const std::string& needle) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  expect2(m + " --start 1,2 --goal 40,40,0", "--start");
  expect2(m + " --start 10,40,0 --goal 40,x,0", "--goal");
  expect2("--start 10,40,0 --goal 40,40,0", "--map");
  expect2("--map " + path("missing.grid") + " --start 10,40,0 --goal 40,40,0", "missing.grid");
  expect2(m + " --start 10,40,0 --goal 40,40,0 --bogus 1", "bogus");
  const std::string v =
      write("bad_vehicle.yaml", "defaults: thor\nwheelbase: 2.8\nmax_steering_deg: -5\n");
  expect2(m + " --start 10,40,0 --goal 40,40,0 --vehicle " + v, "max_steering_deg");
  const std::string v2 = write("unknown_vehicle.yaml", "wheel_base: 2.8\n");
  expect2(m + " --start 10,40,0 --goal 40,40,0 --vehicle " + v2, "wheel_base");
  const std::string c = write("bad_config.yaml", "turn_cost: -1\n");
  expect2(m + " --start 10,40,0 --goal 40,40,0 --config " + c, "turn_cost");
  expect2(m + " --start 10,40,0 --goal 40,40,0 --image " + path("x.bmp"), "x.bmp");
}

TEST_F(PlanCli, HelpIsExit0) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--goal"), std::string::npos);
}

// `--queries Q.csv --csv OUT.csv`: one row per query in input order, the header of the contract,
// exit 0 whatever the statuses; each row as the same query planned alone.
TEST_F(PlanCli, BatchQueriesCsvContract) {
  const std::string q = write("q.csv",
                              "sx,sy,syaw_deg,gx,gy,gyaw_deg\n"
                              "15,15,0,65,35,90\n"
                              "15,15,0,53,15,0\n"     // in the pile
                              "20,30,90,20,30,90\n"   // already there
                              "15,15,0,200,15,0\n");  // off the map
  const CliRun r =
      run("--map " + path("site.grid") + " --queries " + q + " --csv " + path("out.csv"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::istringstream csv(slurp(path("out.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("index,status,reason,length_m,planning_time_ms,strategy", 0), 0u) << line;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].rfind("0,ok,none,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1,goal_occupied,goal_cell_occupied,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("2,ok,none,0.000,", 0), 0u) << rows[2];
  EXPECT_NE(rows[2].find(",already_there,"), std::string::npos) << rows[2];
  EXPECT_EQ(rows[3].rfind("3,invalid_input,outside_map,", 0), 0u) << rows[3];
  // The first row's length is the single query's.
  const CliRun one =
      run("--map " + path("site.grid") + " --start 15,15,0 --goal 65,35,90 -o " + path("one.json"));
  ASSERT_EQ(one.code, 0);
  const auto j = nlohmann::json::parse(slurp(path("one.json")));
  char len[32];
  std::snprintf(len, sizeof len, ",%.3f,", j.at("stats").at("length_m").get<double>());
  EXPECT_NE(rows[0].find(std::string("ok,none") + len), std::string::npos)
      << rows[0] << " vs " << len;
  EXPECT_EQ(j.at("reason"), "none");
  EXPECT_TRUE(j.at("stats").at("strategy").is_string());
  // Bad input names the file and the line; --csv without --queries, and mixing, are refused.
  const std::string bad = write("bad.csv", "sx,sy,syaw_deg,gx,gy,gyaw_deg\n1,2,3,4,5\n");
  const CliRun b =
      run("--map " + path("site.grid") + " --queries " + bad + " --csv " + path("o.csv"));
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("bad.csv: line 2"), std::string::npos) << b.err;
  EXPECT_EQ(
      run("--map " + path("site.grid") + " --start 1,1,0 --goal 2,2,0 --csv " + path("o.csv")).code,
      2);
  EXPECT_EQ(run("--map " + path("site.grid") + " --queries " + q + " --csv " + path("o.csv") +
                " --start 1,1,0")
                .code,
            2);
}
