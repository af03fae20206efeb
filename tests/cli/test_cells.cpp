// `--cells`: poses in map cells, x = column, y = row counted from the top (MovingAI), the cell's
// centre; bad values exit 2 naming the option.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

using sitenav::test::runCli;

namespace {

class CellsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    // 80 x 50 cells of 1 m; a wall in the text rows 5..6 from the top between columns 30 and 60.
    map_ = dir_.file("site.grid", sitenav::test::fencedGrid(80, 50, [](int c, int r) {
                       return r >= 5 && r <= 6 && c >= 30 && c < 60;
                     }));
  }
  sitenav::test::TempDir dir_;
  std::string map_;
};

TEST_F(CellsCli, PlanPosesAreCellCentresCountedFromTheTop) {
  const std::string json = dir_.path("plan.json");
  const auto r =
      runCli(dir_, "plan --map " + map_ + " --cells --start 10,30,0 --goal 30,30,0 -o " + json);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(sitenav::test::slurp(json));
  const auto& s = j.at("samples");
  ASSERT_FALSE(s.empty());
  // Column 10 -> x 10.5; row 30 from the top of 50 rows -> grid row 19 -> y 19.5.
  EXPECT_DOUBLE_EQ(s.front().at("x").get<double>(), 10.5);
  EXPECT_DOUBLE_EQ(s.front().at("y").get<double>(), 19.5);
  EXPECT_DOUBLE_EQ(s.back().at("x").get<double>(), 30.5);
  EXPECT_DOUBLE_EQ(s.back().at("y").get<double>(), 19.5);
}

TEST_F(CellsCli, RouteInCellsEqualsRouteInMetres) {
  // Text row 4 is just above the wall (rows 5-6), world y = 50 - 4 - 0.5 = 45.5.
  const auto cells = runCli(dir_, "route --map " + map_ + " --cells --from 25,4 --to 65,4");
  const auto metres = runCli(dir_, "route --map " + map_ + " --from 25.5,45.5 --to 65.5,45.5");
  ASSERT_EQ(cells.code, 0) << cells.err;
  ASSERT_EQ(metres.code, 0) << metres.err;
  EXPECT_EQ(cells.out, metres.out);
  EXPECT_NE(cells.out.find("length 40.000000 m"), std::string::npos) << cells.out;
  // Counted from the bottom instead, row 4 would be y 4.5, below the wall: the same straight line.
  // From the top, a route from row 4 to row 8 must go round the wall.
  const auto round = runCli(dir_, "route --map " + map_ + " --cells --from 45,4 --to 45,8");
  ASSERT_EQ(round.code, 0) << round.err;
  EXPECT_EQ(round.out.find("length 4.000000 m"), std::string::npos) << round.out;
}

TEST_F(CellsCli, BadCellsExitTwoNamingTheOption) {
  struct Case {
    std::string args, option, words;
  };
  const Case cases[] = {
      {"plan --map " + map_ + " --cells --start 10.5,30,0 --goal 30,30,0", "--start",
       "whole cell numbers"},
      {"plan --map " + map_ + " --cells --start 10,30,0 --goal 80,30,0", "--goal",
       "outside the map"},
      {"plan --map " + map_ + " --cells --start 10,-1,0 --goal 30,30,0", "--start",
       "outside the map"},
      {"plan --map " + map_ + " --cells --start 10,30 --goal 30,30,0", "--start", "x,y,yaw_deg"},
      {"route --map " + map_ + " --cells --from 1,50 --to 3,3", "--from", "rows 0..49"},
      {"route --map " + map_ + " --cells --from 1,1 --to 3,x", "--to", "not a plain decimal"},
      {"route --map " + map_ + " --cells --scen x.scen", "--cells", ".scen"},
  };
  for (const Case& c : cases) {
    const auto r = runCli(dir_, c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << "\n" << r.err;
  }
}

}  // namespace
