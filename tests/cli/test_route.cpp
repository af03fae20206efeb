// `sitenav route` end to end: exit codes 0/1/2, outputs, one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

class RouteCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    dir_ = fs::temp_directory_path() /
           ("sitenav_cli_route_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // 6 x 3 cells of 0.5 m, origin (10, 20); a wall at column 3 with a gap in the top row.
    write("m.grid", "sitenav-grid\nresolution 0.5\norigin 10 20\nmap\n......\n...#..\n...#..\n");
    write("closed.grid", "sitenav-grid\nmap\n..#..\n..#..\n");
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
    const auto r = sitenav::test::runCliIn(dir_.string(), "route " + args);
    return {r.code, r.out, r.err};
  }
  static int lines(const std::string& s) {
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  }
  fs::path dir_;
};

}  // namespace

TEST_F(RouteCli, PrintsLengthInMetres) {
  const CliRun r = run("--map " + path("m.grid") + " --from 10.25,20.25 --to 12.75,20.25");
  ASSERT_EQ(r.code, 0) << r.err;
  // Cells (0,0) -> (5,0) through the gap at (3,2): 2 diagonals and 1 straight up to the gap, then
  // 1 straight (no corner cutting past the wall), 1 straight and 1 diagonal down: 3 + 3 sqrt 2
  // cells.
  double len = 0;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "length %lf m", &len), 1) << r.out;
  EXPECT_NEAR(len, 0.5 * (3.0 + 3.0 * 1.4142135623730951), 1e-5) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(RouteCli, UnreachableExitsOne) {
  const CliRun r = run("--map " + path("closed.grid") + " --from 0.5,0.5 --to 4.5,0.5");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unreachable"), std::string::npos) << r.err;
  EXPECT_EQ(run("--map " + path("m.grid") + " --from 11.75,20.25 --to 10.25,20.25").code,
            1);  // start in the wall
}

TEST_F(RouteCli, GrowthClosesTheGap) {
  EXPECT_EQ(run("--map " + path("m.grid") + " --from 10.25,20.25 --to 12.75,20.25 --growth 1").code,
            1);
}

TEST_F(RouteCli, BadOptionsExitTwoWithOneLine) {
  const std::string map = " --map " + path("m.grid");
  struct Case {
    std::string args, fragment;
  };
  const Case cases[] = {
      {map + " --from 1,x --to 1,1", "--from"},
      {map + " --from 1,1 --to 1,2,3", "--to"},
      {map + " --from 1 --to 1,1", "--from"},
      {map + " --from 0,0 --to 11,21", "outside"},
      {map + " --from 10.25,20.25 --to 10.75,20.25 --growth -1", "--growth"},
      {map + " --from 10.25,20.25", "--to"},
      {" --map " + path("nope.grid") + " --from 1,1 --to 2,2", "nope.grid"},
      {" --map " + write("bad.grid", "sitenav-grid\nmap\n.x\n") + " --from 0.5,0.5 --to 0.5,0.5",
       "bad.grid"},
      {" --from 1,1 --to 2,2", "--map"},
      {map + " --from 10.25,20.25 --to 10.75,20.25 --image " + path("x.bmp"), "x.bmp"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << "\n" << r.err;
  }
}

TEST_F(RouteCli, DrawsPngAndSvg) {
  for (const char* name : {"r.png", "r.svg"}) {
    const CliRun r = run("--map " + path("m.grid") +
                         " --from 10.25,20.25 --to 12.75,20.25 --image " + path(name));
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(path(name)));
    EXPECT_GT(fs::file_size(path(name)), 100u);
  }
  EXPECT_EQ(slurp(path("r.png")).substr(1, 3), "PNG");
  EXPECT_NE(slurp(path("r.svg")).find("<svg"), std::string::npos);
}

TEST_F(RouteCli, ScenarioBatchAndCsv) {
  const std::string map = write("s.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n");
  const std::string scen = write("s.scen",
                                 "version 1\n"
                                 "0\ts.map\t4\t3\t0\t0\t3\t2\t5\n"
                                 "0\ts.map\t4\t3\t0\t1\t3\t1\t5.00000001\n"
                                 "0\ts.map\t4\t3\t0\t0\t0\t0\t0\n");
  const CliRun r = run("--map " + map + " --scen " + scen + " --csv " + path("o.csv"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("matched 3 of 3"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress output when stderr is not a terminal
  const std::string csv = slurp(path("o.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,startx,starty,goalx,goaly,length,expansions,time_us");
  EXPECT_EQ(lines(csv), 4);
  EXPECT_NE(csv.find("\n1,0,1,3,1,5.000000"), std::string::npos) << csv;

  const std::string wrong = write("w.scen", "version 1\n0\ts.map\t4\t3\t0\t0\t3\t2\t4\n");
  const CliRun w = run("--map " + map + " --scen " + wrong);
  EXPECT_EQ(w.code, 1);
  EXPECT_NE(w.out.find("matched 0 of 1"), std::string::npos) << w.out;

  const CliRun bad = run("--map " + map + " --scen " +
                         write("b.scen", "version 1\n0\ts.map\t4\t3\t0\t0\t3\tq\t4\n"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(lines(bad.err), 1);
  EXPECT_NE(bad.err.find("line 2"), std::string::npos) << bad.err;

  const CliRun size = run("--map " + map + " --scen " +
                          write("z.scen", "version 1\n0\ts.map\t5\t3\t0\t0\t3\t2\t4\n"));
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("differs"), std::string::npos) << size.err;
}
