#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"
#include "support/temp_files.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using namespace sitenav;

namespace {

using test::expectInputError;
using test::TempDir;

const char* kSmall =
    "sitenav-grid\n"
    "; a comment\n"
    "resolution 0.5\n"
    "origin -2 3.25\n"
    "map\n"
    "#..\n"
    "..@\n";

}  // namespace

TEST(AsciiGrid, ParsesHeaderAndFlipsRows) {
  const GridMap m = parseAsciiGrid(kSmall, "small.grid");
  ASSERT_EQ(m.width(), 3);
  ASSERT_EQ(m.height(), 2);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.5);
  EXPECT_EQ(m.origin(), Vec2(-2.0, 3.25));
  EXPECT_TRUE(m.occupied(0, 1));  // top-left '#'
  EXPECT_TRUE(m.occupied(2, 0));  // bottom-right '@'
  EXPECT_FALSE(m.occupied(0, 0));
  EXPECT_FALSE(m.occupied(1, 1));
  EXPECT_EQ(m.occupiedCount(), 2u);
}

TEST(AsciiGrid, Defaults) {
  const GridMap m = parseAsciiGrid("sitenav-grid\nmap\n.#\n\n\n", "d.grid");
  EXPECT_EQ(m.width(), 2);
  EXPECT_EQ(m.height(), 1);
  EXPECT_DOUBLE_EQ(m.resolution(), 1.0);
  EXPECT_EQ(m.origin(), Vec2::Zero());
  EXPECT_TRUE(m.occupied(1, 0));
}

TEST(AsciiGrid, CrlfLineEndings) {
  const GridMap m = parseAsciiGrid("sitenav-grid\r\nmap\r\n.#\r\n#.\r\n", "crlf.grid");
  EXPECT_EQ(m.width(), 2);
  EXPECT_TRUE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(1, 1));
}

TEST(AsciiGrid, RoundTripRandom) {
  std::mt19937 rng(7);
  for (int t = 0; t < 50; ++t) {
    const int w = 1 + static_cast<int>(rng() % 20), h = 1 + static_cast<int>(rng() % 20);
    GridMap m(w, h, 0.1 * (1 + rng() % 10), Vec2(0.37 * (rng() % 100) - 5.0, -1.0 / 3.0));
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) m.set(i, j, rng() % 3 == 0);
    EXPECT_EQ(parseAsciiGrid(toAsciiGrid(m), "rt"), m);
  }
}

TEST(AsciiGrid, BadInput) {
  expectInputError([] { parseAsciiGrid("", "e.grid"); }, {"e.grid", "sitenav-grid"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\n.#\n", "e.grid"); },
                   {"e.grid", "line 2", "unknown header key"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nresolution 1\n", "e.grid"); },
                   {"missing the 'map'"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nresolution -1\nmap\n.\n", "e.grid"); },
                   {"line 2", "resolution"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nresolution x\nmap\n.\n", "e.grid"); },
                   {"resolution"});
  expectInputError(
      [] { parseAsciiGrid("sitenav-grid\nresolution 1\nresolution 2\nmap\n.\n", "e.grid"); },
      {"duplicate"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\norigin 1\nmap\n.\n", "e.grid"); },
                   {"origin"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\norigin 1 nan\nmap\n.\n", "e.grid"); },
                   {"origin"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nmap\n..\n.\n", "e.grid"); },
                   {"line 4", "expected 2"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nmap\n..\n\n..\n", "e.grid"); }, {"line 4"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nmap\n.x\n", "e.grid"); },
                   {"line 3", "column 2", "'x'"});
  MapLoadOptions small;
  small.max_cells = 5;
  expectInputError([&] { parseAsciiGrid("sitenav-grid\nmap\n...\n...\n", "e.grid", small); },
                   {"limit of 5"});
}

TEST(LoadMap, DispatchAndFileErrors) {
  TempDir d;
  const GridMap m = loadMap(d.file("a.grid", kSmall));
  EXPECT_EQ(m.width(), 3);
  expectInputError([&] { loadMap(d.path("missing.grid")); }, {"missing.grid", "cannot open"});
  expectInputError([&] { loadMap(d.file("a.txt", "x")); }, {"a.txt", "unknown map format"});
}
