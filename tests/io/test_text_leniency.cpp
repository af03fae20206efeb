// The same leniency in every text format (issue 27, docs/FORMATS.md "Limits and ranges"): a
// leading UTF-8 byte order mark is accepted by each of them (an Excel or Notepad export), and
// spaces around the fields of a comma-separated list are accepted in a CSV line as on the
// command line, never inside a number.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"
#include "sitenav/io/query_csv.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "support/temp_files.hpp"

using namespace sitenav;
using test::expectInputError;
using test::TempDir;

namespace {

const std::string kBom = "\xEF\xBB\xBF";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(TextLeniency, EveryTextFormatTakesAByteOrderMark) {
  TempDir d;
  const std::string grid = "sitenav-grid\nresolution 0.5\nmap\n#..\n...\n";
  EXPECT_EQ(parseAsciiGrid(kBom + grid, "g.grid"), parseAsciiGrid(grid, "g.grid"));
  EXPECT_EQ(loadMap(d.file("b.grid", kBom + grid)), loadMap(d.file("p.grid", grid)));
  const std::string map = "type octile\nheight 2\nwidth 3\nmap\n@..\n...\n";
  EXPECT_EQ(parseMovingAiMap(kBom + map, "m.map"), parseMovingAiMap(map, "m.map"));
  const std::string scen = "version 1\n0\tm.map\t3\t2\t0\t1\t2\t1\t2\n";
  EXPECT_EQ(parseScen(kBom + scen, "s.scen").size(), 1u);
  const std::string csv = "sx,sy,syaw_deg,gx,gy,gyaw_deg\n1,2,3,4,5,6\r\n";
  const auto q = io::parseQueryCsv(kBom + csv, "q.csv");
  ASSERT_EQ(q.size(), 1u);
  EXPECT_DOUBLE_EQ(q[0].goal.y, 5.0);
  const VehicleParams v = parseVehicleFile(kBom + "defaults: thor\nwidth: 3.0\n", "v.yaml");
  EXPECT_DOUBLE_EQ(v.width, 3.0);
  PlannerConfig c;
  TrajectoryConfig t;
  parsePlannerSettings(kBom + "turn_cost: 2.5\n", "p.yaml", c, t);
  EXPECT_DOUBLE_EQ(c.turn_cost, 2.5);
  // A ROS map YAML and a scenario, from files.
  saveRosMap(parseAsciiGrid(grid, "g.grid"), d.path("ros.yaml"));
  const std::string ros = slurp(d.path("ros.yaml"));
  EXPECT_EQ(loadMap(d.file("ros_bom.yaml", kBom + ros)), loadMap(d.path("ros.yaml")));
  const std::string sc =
      "map: b.grid\nstart: {x: 1, y: 0.5, yaw_deg: 0}\n"
      "goal: {x: 1.2, y: 0.5, yaw_deg: 0}\n";
  EXPECT_EQ(io::loadScenario(d.file("s.yaml", kBom + sc)).map_path, d.path("b.grid"));
  // Only at the very start: a mark inside a line is an ordinary (bad) character.
  expectInputError([&] { io::parseQueryCsv(csv + kBom + "1,2,3,4,5,6\n", "q.csv"); },
                   {"q.csv", "line 3", "sx"});
}

TEST(TextLeniency, SpacesAroundFieldsNotInsideNumbers) {
  const auto q = io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n 8, 8 ,0,\t9,9, 90\n", "q.csv");
  ASSERT_EQ(q.size(), 1u);
  EXPECT_DOUBLE_EQ(q[0].start.x, 8.0);
  EXPECT_DOUBLE_EQ(q[0].goal.x, 9.0);
  expectInputError(
      [] { io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n8 .5,8,0,9,9,90\n", "q.csv"); },
      {"q.csv", "line 2", "'sx' is not a plain decimal number: '8 .5'"});
}

}  // namespace
