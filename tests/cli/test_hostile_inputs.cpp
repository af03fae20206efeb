// The CLI's contract under broken and absurd input (docs/FORMATS.md, "Limits and ranges"): every
// case runs the real `sitenav` under a memory limit (ulimit -v) and a time limit and must end
// with the right exit code (0 ok, 1 the job failed, 2 bad input) and, for bad input, one line on
// stderr naming the file and key or the option. Exit 3 (internal error) never happens.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

struct CliOutcome {
  int code = -1;
  std::string out, err;
  double seconds = 0.0;
};

/// One case of the table: files it needs (name -> text; "@sparse:N:" + text writes text and
/// then extends the file to N bytes), the arguments (`$D` = the case folder), the exit code, and
/// fragments stderr must hold (exit 2) or stdout must hold (exit 0/1).
struct Case {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;
  std::string args;
  int code;
  std::vector<std::string> fragments;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name << ": " << c.args; }

// 1 m cells, 60 x 30 m yard fenced by its own border, a 6 x 6 m pile at x 40..46, y 12..18.
std::string yard() {
  std::string g = "sitenav-grid\nresolution 1\norigin 0 0\nmap\n";
  for (int j = 29; j >= 0; --j) {
    for (int i = 0; i < 60; ++i) {
      const bool border = i == 0 || j == 0 || i == 59 || j == 29;
      const bool pile = i >= 40 && i < 46 && j >= 12 && j < 18;
      g += border || pile ? '#' : '.';
    }
    g += '\n';
  }
  return g;
}

// A corridor 13 m wide with a dead end (0.5 m cells): Thor has to turn round in it, which the
// block lattice cannot represent; the hybrid search can.
std::string deadEnd() {
  std::string g = "sitenav-grid\nresolution 0.5\norigin 0 0\nmap\n";
  for (int j = 39; j >= 0; --j) {
    for (int i = 0; i < 80; ++i) {
      const double x = (i + 0.5) * 0.5, y = (j + 0.5) * 0.5;
      const bool wall = (x <= 40.0 && y <= 7.0) || (x <= 40.0 && y >= 20.0) || x <= 0.5;
      g += wall ? '#' : '.';
    }
    g += '\n';
  }
  return g;
}

std::string pgm(int w, int h, unsigned char v) {
  return "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" +
         std::string(static_cast<std::size_t>(w * h), static_cast<char>(v));
}

std::string rosYaml(const std::string& image, const std::string& resolution) {
  return "image: " + image + "\nresolution: " + resolution +
         "\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

const char* kSmallRobot =
    "wheelbase: 0.3\nmax_steering_deg: 35\nlength_front: 0.4\nlength_rear: 0.1\nwidth: 0.4\n"
    "max_speed_forward: 0.5\nmax_speed_backward: 0.3\nmax_acceleration: 0.5\n"
    "max_steering_rate_deg: 90\nsteering_dead_time: 0.05\nsteering_time_constant: 0.1\n"
    "speed_time_constant: 0.2\n";

std::string scenario(const std::string& extra) {
  return "map: yard.grid\nstart: { x: 10, y: 8, yaw_deg: 0 }\ngoal: { x: 25, y: 8, yaw_deg: 0 }\n" +
         extra;
}

std::vector<Case> table() {
  const auto Y = std::pair{std::string("yard.grid"), yard()};
  const std::string plan = "plan --map $D/yard.grid ";
  std::vector<Case> t = {
      // --- maps ---
      {"resolution_1e300",
       {{"m.pgm", pgm(100, 100, 254)},
        {"m.yaml", rosYaml("m.pgm", "1e300")},
        {"v.yaml", kSmallRobot}},
       "plan --map $D/m.yaml --vehicle $D/v.yaml --start 1,1,0 --goal 3,3,0",
       2,
       {"m.yaml", "resolution"}},
      {"resolution_1e8",
       {{"m.pgm", pgm(100, 100, 254)},
        {"m.yaml", rosYaml("m.pgm", "1e8")},
        {"v.yaml", kSmallRobot}},
       "plan --map $D/m.yaml --vehicle $D/v.yaml --start 1,1,0 --goal 3,3,0",
       2,
       {"m.yaml", "resolution"}},
      {"resolution_1em300",
       {{"m.pgm", pgm(100, 100, 254)}, {"m.yaml", rosYaml("m.pgm", "1e-300")}},
       "plan --map $D/m.yaml --start 1,1,0 --goal 3,3,0",
       2,
       {"m.yaml", "resolution"}},
      {"grid_is_dev_zero",
       {{"@link:/dev/zero", "z.grid"}},
       "plan --map $D/z.grid --start 1,1,0 --goal 2,2,0",
       2,
       {"z.grid", "not a regular file"}},
      {"map_is_dev_zero",
       {{"@link:/dev/zero", "z.map"}},
       "plan --map $D/z.map --start 1,1,0 --goal 2,2,0",
       2,
       {"z.map", "not a regular file"}},
      {"yaml_image_dev_zero",
       {{"m.yaml", rosYaml("/dev/zero", "0.05")}},
       "plan --map $D/m.yaml --start 1,1,0 --goal 2,2,0",
       2,
       {"m.yaml", "/dev/zero", "not a regular file"}},
      {"pgm_with_1GB_trailer",
       {{"m.pgm", "@sparse:1073741824:" + pgm(100, 100, 254)},
        {"m.yaml", rosYaml("m.pgm", "0.05")},
        {"v.yaml", kSmallRobot}},
       "plan --map $D/m.yaml --vehicle $D/v.yaml --start 1,2.5,0 --goal 3.5,2.5,0",
       0,
       {"status ok"}},
      {"pgm_negative_width",
       {{"m.pgm", "P5 -5 10\n255\n\x01\x02"}, {"m.yaml", rosYaml("m.pgm", "0.05")}},
       "plan --map $D/m.yaml --start 1,1,0 --goal 2,2,0",
       2,
       {"m.pgm", "bad width '-5'"}},
      {"grid_line_of_300k_cells",
       {{"wide.grid", "sitenav-grid\nmap\n" + std::string(300000, '.') + "\n"}},
       "plan --map $D/wide.grid --start 1,0.5,0 --goal 2,0.5,0",
       2,
       {"wide.grid", "cells per side"}},
      {"map_directory",
       {{"@dir", "adir.grid"}},
       "plan --map $D/adir.grid --start 1,1,0 --goal 2,2,0",
       2,
       {"adir.grid", "directory"}},
      // --- vehicle and planner files ---
      {"vehicle_dead_time_1e6",
       {Y,
        {"v.yaml", "defaults: thor\nsteering_dead_time: 1e6\n"},
        {"s.yaml", scenario("vehicle: v.yaml\nsimulation: { dt_s: 0.0001 }\n")}},
       "simulate $D/s.yaml",
       2,
       {"v.yaml", "steering_dead_time"}},
      {"vehicle_empty",
       {Y, {"v.yaml", ""}},
       plan + "--start 10,8,0 --goal 25,8,0 --vehicle $D/v.yaml",
       2,
       {"v.yaml", "missing required key"}},
      {"vehicle_without_wheelbase",
       {Y, {"v.yaml", std::string(kSmallRobot).substr(15)}},
       plan + "--start 10,8,0 --goal 25,8,0 --vehicle $D/v.yaml",
       2,
       {"v.yaml", "wheelbase"}},
      {"waypoint_spacing_1em9",
       {Y, {"c.yaml", "trajectory: { curve_waypoint_spacing_m: 1e-9 }\n"}},
       plan + "--start 10,8,0 --goal 25,8,0 --config $D/c.yaml",
       2,
       {"c.yaml", "trajectory.curve_waypoint_spacing_m"}},
      {"config_duplicate_key",
       {Y, {"c.yaml", "turn_cost: 1\nturn_cost: 2\n"}},
       plan + "--start 10,8,0 --goal 25,8,0 --config $D/c.yaml",
       2,
       {"c.yaml", "duplicate key 'turn_cost'"}},
      {"config_alias_bomb",
       {Y,
        {"c.yaml",
         "a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\n"
         "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\n"
         "e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]\n"
         "g: &g [*f,*f,*f,*f,*f,*f,*f,*f,*f,*f]\nh: [*g,*g,*g,*g,*g,*g,*g,*g,*g,*g]\n"}},
       plan + "--start 10,8,0 --goal 25,8,0 --config $D/c.yaml",
       2,
       {"c.yaml", "aliases"}},
      // --- scenarios ---
      {"scenario_two_maps",
       {Y, {"s.yaml", "map: yard.grid\n" + scenario("")}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml", "duplicate key 'map'"}},
      {"scenario_map_42",
       {{"s.yaml",
         "map: 42\nstart: { x: 1, y: 1, yaw_deg: 0 }\ngoal: { x: 2, y: 2, yaw_deg: 0 }\n"}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml", "map: ", "42"}},
      {"scenario_directory", {{"@dir", "adir"}}, "simulate $D/adir", 2, {"adir", "directory"}},
      {"scenario_yaw_1e308",
       {Y,
        {"s.yaml",
         "map: yard.grid\nstart: { x: 10, y: 8, yaw_deg: 1e308 }\n"
         "goal: { x: 25, y: 8, yaw_deg: 0 }\n"}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml", "start.yaw_deg"}},
      {"scenario_hex_number",
       {Y, {"s.yaml", scenario("simulation: { max_time_s: 0x10 }\n")}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml", "simulation.max_time_s"}},
      {"scenario_too_many_steps",
       {Y, {"s.yaml", scenario("simulation: { dt_s: 0.0001, max_time_s: 100000 }\n")}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml", "max_time_s"}},
      // --- options ---
      {"seed_negative",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --seed -1",
       2,
       {"--seed"}},
      {"seed_too_large",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --seed 99999999999999999999999",
       2,
       {"--seed"}},
      {"runs_zero",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --runs 0",
       2,
       {"--runs", ">= 1"}},
      {"threads_negative",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --threads -1",
       2,
       {"--threads"}},
      {"image_with_runs_draws_all",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --runs 3 --image $D/runs.png",
       0,
       {"3 runs"}},
      {"image_bad_extension",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --image $D/x.bmp",
       2,
       {"--image"}},
      {"unknown_subcommand", {}, "navigate", 2, {"unknown subcommand 'navigate'"}},
      {"version", {}, "--version", 0, {"sitenav "}},
      {"misspelt_option",
       {Y},
       plan + "--star 10,8,0 --goal 25,8,0",
       2,
       {"unknown option '--star'"}},
      {"required_option", {Y}, plan + "--goal 25,8,0", 2, {"--start", "required"}},
      {"yaw_1e308",
       {Y},
       plan + "--start 10,8,1e308 --goal 25,8,0",
       2,
       {"--start", "yaw out of range"}},
      {"hex_pose", {Y}, plan + "--start 0x14,8,0 --goal 25,8,0", 2, {"--start", "plain decimal"}},
      {"denormal_pose_is_a_number",
       {Y},
       plan + "--start 10,8,1e-320 --goal 25,8,0",
       0,
       {"status ok"}},
      {"inf_pose", {Y}, plan + "--start inf,8,0 --goal 25,8,0", 2, {"--start"}},
      {"growth_negative",
       {Y},
       "route --map $D/yard.grid --from 2,2 --to 5,5 --growth -1",
       2,
       {"--growth"}},
      {"route_point_1e400", {Y}, "route --map $D/yard.grid --from 1e400,2 --to 5,5", 2, {"--from"}},
      {"time_budget_zero",
       {Y},
       plan + "--start 10,8,0 --goal 25,8,0 --time-budget 0",
       2,
       {"--time-budget"}},
      {"time_budget_text",
       {Y},
       plan + "--start 10,8,0 --goal 25,8,0 --time-budget soon",
       2,
       {"--time-budget"}},
      {"unknown_strategy",
       {Y, {"c.yaml", "strategies: [lattice, dijkstra]\n"}},
       plan + "--start 10,8,0 --goal 25,8,0 --config $D/c.yaml",
       2,
       {"c.yaml", "strategies", "'dijkstra'"}},
      {"repeated_strategy",
       {Y, {"c.yaml", "strategies: [lattice, lattice]\n"}},
       plan + "--start 10,8,0 --goal 25,8,0 --config $D/c.yaml",
       2,
       {"c.yaml", "strategies"}},
      // --- planning outcomes ---
      {"start_equals_goal",
       {Y},
       plan + "--start 20,8,0 --goal 20,8,0",
       0,
       {"status ok", "length 0.00 m"}},
      {"goal_in_an_obstacle",
       {Y},
       plan + "--start 10,8,0 --goal 42,15,0",
       1,
       {"status goal_occupied", "reason goal_cell_occupied"}},
      {"goal_footprint_does_not_fit",
       {Y},
       plan + "--start 10,8,0 --goal 36,15,0",
       1,
       {"status goal_occupied", "reason goal_footprint_blocked"}},
      {"fallback_out_of_time",
       {{"d.grid", deadEnd()},
        {"c.yaml",
         "trajectory: { fallback_block_divisors: [], fallback_block_increments: [],"
         " hybrid: { max_time_s: 0.000001 } }\n"}},
       "plan --map $D/d.grid --config $D/c.yaml --start 12,13.5,180 --goal 12,13.5,0",
       1,
       {"status budget_exhausted", "reason budget"}},
      // --- messages that say what to fix (issue 27) ---
      {"start_off_the_map",
       {Y},
       plan + "--start 70,8,0 --goal 25,8,0",
       2,
       {"--start: (70, 8) lies outside the map", "yard.grid", "x in [0, 60] m, y in [0, 30] m"}},
      {"goal_off_the_map",
       {Y},
       plan + "--start 10,8,0 --goal 25,-1,0",
       2,
       {"--goal: (25, -1) lies outside the map"}},
      {"scenario_start_off_the_map",
       {Y,
        {"s.yaml",
         "map: yard.grid\nstart: { x: 10, y: 31, yaw_deg: 0 }\ngoal: { x: 25, y: 8, yaw_deg: 0 "
         "}\n"}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml: start: (10, 31) lies outside the map", "yard.grid"}},
      {"scenario_goal_off_the_map",
       {Y,
        {"s.yaml",
         "map: yard.grid\nstart: { x: 10, y: 8, yaw_deg: 0 }\ngoal: { x: -5, y: 8, yaw_deg: 0 "
         "}\n"}},
       "simulate $D/s.yaml",
       2,
       {"s.yaml: goal: (-5, 8) lies outside the map"}},
      {"route_from_off_the_map",
       {Y},
       "route --map $D/yard.grid --from 500,2 --to 10,10",
       2,
       {"--from: (500, 2) lies outside the map"}},
      {"wheelbase_1em300",
       {Y, {"v.yaml", "defaults: thor\nwheelbase: 1e-300\n"}},
       plan + "--vehicle $D/v.yaml --start 10,8,0 --goal 25,8,0",
       2,
       {"v.yaml: wheelbase: must be in [0.05, 20], got '1e-300'"}},
      {"start_spaces_around_fields",
       {Y},
       plan + "--start '10, 8, 0' --goal ' 25 ,8,0'",
       0,
       {"status ok"}},
      {"start_space_inside_a_number",
       {Y},
       plan + "--start '1 0,8,0' --goal 25,8,0",
       2,
       {"--start", "'1 0' is not a plain decimal number"}},
      {"time_budget_1em9",
       {Y},
       plan + "--start 10,8,0 --goal 25,20,90 --time-budget 1e-9",
       1,
       {"status budget_exhausted", "reason deadline",
        "the query's time budget of 1e-09 s ran out before a plan was found"}},
      {"vehicle_with_bom",
       {Y,
        {"v.yaml",
         "\xEF\xBB\xBF"
         "defaults: thor\n"},
        {"q.csv",
         "\xEF\xBB\xBF"
         "sx,sy,syaw_deg,gx,gy,gyaw_deg\n10,8,0,25,8,0\n"}},
       plan + "--vehicle $D/v.yaml --queries $D/q.csv --csv $D/o.csv",
       0,
       {"1 queries: 1 ok"}},
      {"mcap_with_runs",
       {Y, {"s.yaml", scenario("")}},
       "simulate $D/s.yaml --runs 3 --mcap $D/r.mcap",
       2,
       {"--mcap", "one run"}},
      {"mcap_unwritable",
       {Y},
       plan + "--start 10,8,0 --goal 25,8,0 --mcap $D/nodir/p.mcap",
       2,
       {"nodir/p.mcap", "cannot write"}},
      {"mcap_with_queries",
       {Y, {"q.csv", "sx,sy,syaw_deg,gx,gy,gyaw_deg\n10,8,0,25,8,0\n"}},
       plan + "--queries $D/q.csv --csv $D/o.csv --mcap $D/p.mcap",
       2,
       {"--queries", "--mcap"}},
      // --- batch queries ---
      {"queries_bad_number",
       {Y, {"q.csv", "sx,sy,syaw_deg,gx,gy,gyaw_deg\n10,8,0,25,8,0\n10,8,0,25,x,0\n"}},
       "plan --map $D/yard.grid --queries $D/q.csv --csv $D/o.csv",
       2,
       {"q.csv", "line 3", "gy"}},
      {"queries_bad_header",
       {Y, {"q.csv", "x,y\n1,2\n"}},
       "plan --map $D/yard.grid --queries $D/q.csv --csv $D/o.csv",
       2,
       {"q.csv", "line 1", "header"}},
      {"queries_without_csv",
       {Y, {"q.csv", "sx,sy,syaw_deg,gx,gy,gyaw_deg\n"}},
       "plan --map $D/yard.grid --queries $D/q.csv",
       2,
       {"--csv"}},
      {"queries_dev_zero",
       {Y, {"@link:/dev/zero", "q.csv"}},
       "plan --map $D/yard.grid --queries $D/q.csv --csv $D/o.csv",
       2,
       {"q.csv", "not a regular file"}},
  };
  return t;
}

class HostileInputs : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    dir_ = fs::temp_directory_path() /
           ("sitenav_hostile_" + std::to_string(::getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  void writeFiles(const Case& c) {
    for (const auto& [name, text] : c.files) {
      if (name.rfind("@link:", 0) == 0) {
        fs::create_symlink(name.substr(6), dir_ / text);
      } else if (name == "@dir") {
        fs::create_directories(dir_ / text);
      } else if (text.rfind("@sparse:", 0) == 0) {
        const std::size_t colon = text.find(':', 8);
        const auto size = std::stoull(text.substr(8, colon - 8));
        std::ofstream(dir_ / name, std::ios::binary) << text.substr(colon + 1);
        fs::resize_file(dir_ / name, size);  // a hole: no disk used
      } else {
        std::ofstream(dir_ / name, std::ios::binary) << text;
      }
    }
  }
  CliOutcome run(std::string args) {
    for (std::size_t p; (p = args.find("$D")) != std::string::npos;)
      args.replace(p, 2, dir_.string());
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    // 1 GB of address space: far above what any of these inputs may need, far below what an
    // unbounded read of /dev/zero or a 1 GB trailer would take.
    const std::string cmd = "ulimit -v 1000000; exec timeout 20 '" + sitenav::test::cliPath() +
                            "' " + args + " >'" + out + "' 2>'" + err + "'";
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.c_str());
    CliOutcome r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream o(out), e(err);
    std::stringstream so, se;
    so << o.rdbuf();
    se << e.rdbuf();
    r.out = so.str();
    r.err = se.str();
    return r;
  }
  fs::path dir_;
};

TEST_P(HostileInputs, ExitCodeAndOneNamingLine) {
  const Case& c = GetParam();
  writeFiles(c);
  const CliOutcome r = run(c.args);
  ASSERT_NE(r.code, 124) << c.args << ": timed out";
  ASSERT_EQ(r.code, c.code) << c.args << "\nstdout: " << r.out << "\nstderr: " << r.err;
  const std::string& text = c.code == 2 ? r.err : r.out;
  for (const auto& f : c.fragments)
    EXPECT_NE(text.find(f), std::string::npos) << c.args << ": missing '" << f << "' in " << text;
  if (c.code == 2) {
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const char ch : r.err)
      EXPECT_TRUE(ch == '\n' || (ch >= 32 && ch < 127)) << "unprintable byte in: " << r.err;
  }
  std::printf("%-32s exit %d in %.3f s\n", c.name.c_str(), r.code, r.seconds);
  if (c.name == "image_with_runs_draws_all") {
    EXPECT_GT(fs::file_size(dir_ / "runs.png"), 1000u);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, HostileInputs, ::testing::ValuesIn(table()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
