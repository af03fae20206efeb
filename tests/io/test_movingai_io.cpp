#include <gtest/gtest.h>

#include <filesystem>

#include "sitenav/io/error.hpp"
#include "sitenav/io/movingai.hpp"
#include "support/temp_files.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using namespace sitenav;

namespace {

using test::expectInputError;
using test::TempDir;
}  // namespace

TEST(MovingAiMap, ParsesTerrainAndFlips) {
  const GridMap m = parseMovingAiMap("type octile\nheight 2\nwidth 4\nmap\n.GS@\nOTW.\n", "t.map");
  ASSERT_EQ(m.width(), 4);
  ASSERT_EQ(m.height(), 2);
  EXPECT_DOUBLE_EQ(m.resolution(), 1.0);
  // file row 0 (top) -> grid row 1
  EXPECT_FALSE(m.occupied(0, 1));
  EXPECT_FALSE(m.occupied(1, 1));
  EXPECT_FALSE(m.occupied(2, 1));
  EXPECT_TRUE(m.occupied(3, 1));
  EXPECT_TRUE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(2, 0));
  EXPECT_FALSE(m.occupied(3, 0));
  EXPECT_EQ(movingAiCell(m, 3, 0), (Cell{3, 1}));
  // width before height and CRLF are fine too
  const GridMap m2 =
      parseMovingAiMap("type octile\r\nwidth 1\r\nheight 1\r\nmap\r\n@\r\n", "t.map");
  EXPECT_TRUE(m2.occupied(0, 0));
}

TEST(MovingAiMap, BadInput) {
  expectInputError([] { parseMovingAiMap("", "b.map"); }, {"b.map", "missing the 'map'"});
  expectInputError([] { parseMovingAiMap("height 1\nwidth 1\nmap\n.\n", "b.map"); },
                   {"missing 'type'"});
  expectInputError([] { parseMovingAiMap("type octile\nwidth 1\nmap\n.\n", "b.map"); },
                   {"missing 'height'"});
  expectInputError([] { parseMovingAiMap("type octile\nheight 1\nmap\n.\n", "b.map"); },
                   {"missing 'width'"});
  expectInputError([] { parseMovingAiMap("type octile\nheight x\nwidth 1\nmap\n.\n", "b.map"); },
                   {"line 2", "height"});
  expectInputError([] { parseMovingAiMap("type octile\nheight -3\nwidth 1\nmap\n.\n", "b.map"); },
                   {"line 2"});
  expectInputError(
      [] { parseMovingAiMap("type octile\nheight 1\nheight 1\nwidth 1\nmap\n.\n", "b.map"); },
      {"duplicate"});
  expectInputError([] { parseMovingAiMap("type octile\nsize 1\nmap\n.\n", "b.map"); },
                   {"unknown header key"});
  expectInputError(
      [] { parseMovingAiMap("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", "b.map"); },
      {"truncated", "2 rows", "3"});
  expectInputError(
      [] { parseMovingAiMap("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", "b.map"); },
      {"line 6", "more rows"});
  expectInputError(
      [] { parseMovingAiMap("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "b.map"); },
      {"line 6", "width 2"});
  expectInputError([] { parseMovingAiMap("type octile\nheight 1\nwidth 2\nmap\n.?\n", "b.map"); },
                   {"line 5", "column 2", "terrain"});
  expectInputError(
      [] { parseMovingAiMap("type octile\nheight 100000\nwidth 100000\nmap\n", "b.map"); },
      {"exceeds the limit"});
}

TEST(Scen, Parses) {
  const auto s = parseScen(
      "version 1\n0\tm.map\t4\t2\t0\t1\t3\t0\t3.41421356\n\n1\tm.map\t4\t2\t1\t1\t2\t1\t1\n",
      "s.scen");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].map, "m.map");
  EXPECT_EQ(s[0].map_width, 4);
  EXPECT_EQ(s[0].start_y, 1);
  EXPECT_EQ(s[0].goal_x, 3);
  EXPECT_NEAR(s[0].optimal_length, 3.41421356, 1e-12);
  EXPECT_EQ(s[0].line, 2u);
  EXPECT_EQ(s[1].bucket, 1);
  EXPECT_EQ(s[1].line, 4u);
  EXPECT_EQ(parseScen("version 1.0\n", "e.scen").size(), 0u);
}

TEST(Scen, BadLines) {
  expectInputError([] { parseScen("", "b.scen"); }, {"b.scen", "version"});
  expectInputError([] { parseScen("0\tm.map\t4\t2\t0\t1\t3\t0\t3\n", "b.scen"); },
                   {"line 1", "version 1"});
  expectInputError([] { parseScen("version 1\n0\tm.map\t4\t2\t0\t1\t3\t0\n", "b.scen"); },
                   {"line 2", "9 fields"});
  expectInputError([] { parseScen("version 1\n0\tm.map\t4\t2\t0\tx\t3\t0\t1\n", "b.scen"); },
                   {"line 2", "starty", "'x'"});
  expectInputError(
      [] {
        parseScen("version 1\n0\tm.map\t4\t2\t0\t1\t3\t0\t1\n0\tm.map\t4\t2\t0\t1\t3\t0\tnan\n",
                  "b.scen");
      },
      {"line 3", "optimal_length"});
  expectInputError([] { parseScen("version 1\n0\tm.map\t4\t2\t0\t1\t4\t0\t1\n", "b.scen"); },
                   {"line 2", "outside"});
  expectInputError([] { parseScen("version 1\n0\tm.map\t4\t2\t-1\t1\t3\t0\t1\n", "b.scen"); },
                   {"line 2", "startx"});
  expectInputError([] { loadScen("/nonexistent/x.scen"); }, {"x.scen", "cannot open"});
}

TEST(MovingAiData, AllMapsAndScenariosLoad) {
  const fs::path dir = test::dataDir() / "movingai";
  if (test::dataDir().empty() || !fs::is_directory(dir))
    GTEST_SKIP() << "no ../shared/data/movingai";
  int maps = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".map") continue;
    SCOPED_TRACE(entry.path().string());
    const GridMap m = loadMap(entry.path().string());
    const auto scen = loadScen(entry.path().string() + ".scen");
    ASSERT_FALSE(scen.empty());
    EXPECT_EQ(scen[0].map_width, m.width());
    EXPECT_EQ(scen[0].map_height, m.height());
    for (const auto& s : scen) {
      EXPECT_FALSE(m.occupied(movingAiCell(m, s.start_x, s.start_y)));
      EXPECT_FALSE(m.occupied(movingAiCell(m, s.goal_x, s.goal_y)));
    }
    ++maps;
  }
  EXPECT_EQ(maps, 7);
}
