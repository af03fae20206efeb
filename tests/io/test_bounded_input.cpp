// The bounded reader, the number rule, YAML loading (duplicates, aliases), vehicle files' required
// keys, and the batch query CSV (docs/FORMATS.md "Limits and ranges").
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/io/query_csv.hpp"
#include "sitenav/io/read_file.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "support/temp_files.hpp"

using namespace sitenav;
using test::expectInputError;
using test::TempDir;

TEST(BoundedInput, ReadsOnlyRegularFilesWithinTheLimit) {
  TempDir d;
  const std::string small = d.file("small.txt", std::string(100, 'a'));
  EXPECT_EQ(readFileBytes(small, 100).size(), 100u);
  expectInputError([&] { readFileBytes(small, 99); },
                   {"small.txt", "exceeds the limit of 99 bytes"});
  expectInputError([&] { readFileBytes(d.path("none.txt"), 10); }, {"none.txt", "cannot open"});
  std::filesystem::create_directories(d.path("dir"));
  expectInputError([&] { readFileBytes(d.path("dir"), 10); }, {"dir", "a directory"});
  expectInputError([&] { readFileBytes("/dev/zero", 10); }, {"/dev/zero", "character device"});
  // A pipe with no writer: refused at once (opening it would block).
  ASSERT_EQ(::mkfifo(d.path("fifo").c_str(), 0600), 0);
  expectInputError([&] { readFileBytes(d.path("fifo"), 10); }, {"fifo", "a pipe"});
  expectInputError([&] { loadMap(d.path("fifo")); }, {"fifo"});
}

TEST(BoundedInput, ImagesAreReadOnlyAsFarAsTheirHeaderDeclares) {
  TempDir d;
  // A 4 x 2 binary PGM followed by a 64 MiB hole: the reader takes the header and 8 bytes.
  const std::string p5 = d.file("t.pgm", "P5\n# comment\n4 2\n255\n" + std::string(8, '\xfe'));
  std::filesystem::resize_file(p5, std::uintmax_t{64} << 20);
  const RasterImage img = readImageFile(p5);
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.samples.size(), 8u);
  // Truncated pixel data is still refused.
  const std::string cut = d.file("cut.pgm", "P5\n4 2\n255\n" + std::string(5, '\x01'));
  expectInputError([&] { readImageFile(cut); }, {"cut.pgm", "truncated"});
  // An ASCII PGM with trailing garbage after its samples.
  const std::string p2 = d.file("t2.pgm", "P2\n2 1\n255\n0 255\n" + std::string(100000, 'x'));
  EXPECT_EQ(readImageFile(p2).samples.size(), 2u);
  // A header whose comments never end.
  const std::string endless =
      d.file("c.pgm", "P5\n#" + std::string(200000, 'c') + "\n4 2\n255\n" + std::string(8, 'a'));
  expectInputError([&] { readImageFile(endless); }, {"c.pgm", "64 KiB"});
  expectInputError([] { readImageFile("/dev/zero"); }, {"not a regular file"});
}

TEST(BoundedInput, TextMapsHaveSideAndLineLimits) {
  MapLoadOptions o;
  o.max_side = 50;
  expectInputError(
      [&] { parseAsciiGrid("sitenav-grid\nmap\n" + std::string(51, '.') + "\n", "w.grid", o); },
      {"w.grid", "51 x 1", "50 cells per side"});
  std::string tall = "sitenav-grid\nmap\n";
  for (int i = 0; i < 51; ++i) tall += ".\n";
  expectInputError([&] { parseAsciiGrid(tall, "t.grid", o); }, {"t.grid", "50 cells per side"});
  // Millions of empty lines are refused without holding them all.
  expectInputError(
      [&] { parseAsciiGrid("sitenav-grid\n" + std::string(2'000'000, '\n'), "n.grid", o); },
      {"n.grid", "lines"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\nresolution 1e300\nmap\n.\n", "r.grid"); },
                   {"r.grid", "line 2: resolution", "[0.001, 100]"});
  expectInputError([] { parseAsciiGrid("sitenav-grid\norigin 1e9 0\nmap\n.\n", "o.grid"); },
                   {"o.grid", "origin"});
}

TEST(BoundedInput, OneNumberRule) {
  double v = 0.0;
  for (const char* ok : {"0", "-3", "+2.5", ".5", "5.", "1e2", "1E-3", "-0.0", "1e-320"})
    EXPECT_TRUE(parseDecimal(ok, v)) << ok;
  EXPECT_TRUE(parseDecimal("12.5", v));
  EXPECT_DOUBLE_EQ(v, 12.5);
  for (const char* bad : {"", "0x14", "inf", "-inf", "nan", ".inf", "1e400", "1e", "e5", ".",
                          "1.2.3", " 1", "1 ", "1,5", "++1", "1e+", "0b1", "1_000"})
    EXPECT_FALSE(parseDecimal(bad, v)) << bad;
  std::int64_t k = 0;
  EXPECT_TRUE(parseInteger("-5", -10, 10, k));
  EXPECT_EQ(k, -5);
  EXPECT_FALSE(parseInteger("11", -10, 10, k));
  EXPECT_FALSE(parseInteger("2.0", -10, 10, k));
  EXPECT_FALSE(parseInteger("-", -10, 10, k));
  std::uint64_t u = 0;
  EXPECT_TRUE(parseUnsigned("18446744073709551615", UINT64_MAX, u));
  EXPECT_FALSE(parseUnsigned("18446744073709551616", UINT64_MAX, u));
  EXPECT_FALSE(parseUnsigned("-1", UINT64_MAX, u));
}

TEST(BoundedInput, YamlDuplicatesAliasesAndRanges) {
  PlannerConfig c;
  TrajectoryConfig t;
  expectInputError([&] { parsePlannerSettings("turn_cost: 1\nturn_cost: 2\n", "p.yaml", c, t); },
                   {"p.yaml", "duplicate key 'turn_cost'", "line 2"});
  expectInputError(
      [&] {
        parsePlannerSettings("trajectory: {hybrid: {headings: 8, headings: 9}}\n", "p.yaml", c, t);
      },
      {"duplicate key 'trajectory.hybrid.headings'"});
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    bomb += "]\n";
  }
  expectInputError([&] { parsePlannerSettings(bomb, "b.yaml", c, t); }, {"b.yaml", "aliases"});
  // Absurd but finite values are refused with the key and its range.
  expectInputError([&] { parsePlannerSettings("max_time_s: 1e9\n", "p.yaml", c, t); },
                   {"max_time_s", "(0, 3600]"});
  expectInputError(
      [&] { parsePlannerSettings("trajectory: {check_spacing_m: 1e-9}\n", "p.yaml", c, t); },
      {"trajectory.check_spacing_m"});
  expectInputError([&] { parsePlannerSettings("gear_change_cost: 0x10\n", "p.yaml", c, t); },
                   {"gear_change_cost", "decimal"});
  expectInputError([&] { io::parseScenario("map: m.grid\nmap: n.grid\n", "s.yaml", "."); },
                   {"s.yaml", "duplicate key 'map'"});
}

TEST(BoundedInput, VehicleFilesNameTheirRequiredKeys) {
  expectInputError([] { parseVehicleFile("", "v.yaml"); },
                   {"v.yaml", "missing required key(s) wheelbase"});
  expectInputError([] { parseVehicleFile("width: 2\n", "v.yaml"); },
                   {"v.yaml", "wheelbase", "defaults: thor"});
  expectInputError([] { parseVehicleFile("defaults: tractor\n", "v.yaml"); },
                   {"v.yaml", "defaults"});
  expectInputError([] { parseVehicleFile("defaults: thor\nsteering_dead_time: 1e6\n", "v.yaml"); },
                   {"v.yaml", "steering_dead_time", "[0, 5]"});
  const VehicleParams v = parseVehicleFile("defaults: thor\nwidth: 3\n", "v.yaml");
  EXPECT_DOUBLE_EQ(v.width, 3.0);
  EXPECT_DOUBLE_EQ(v.wheelbase, VehicleParams{}.wheelbase);
}

TEST(QueryCsv, ParsesTheContractAndNamesTheLine) {
  const auto q = io::parseQueryCsv(
      "sx,sy,syaw_deg,gx,gy,gyaw_deg\r\n1,2,90,4.5,-5,-180\r\n\r\n 7 , 8 , 0 , 9 , 10 , 45 \n",
      "q.csv");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_DOUBLE_EQ(q[0].start.x, 1.0);
  EXPECT_NEAR(q[0].start.yaw, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(q[0].goal.y, -5.0);
  EXPECT_EQ(q[0].line, 2u);
  EXPECT_EQ(q[1].line, 4u);
  EXPECT_TRUE(io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n", "q.csv").empty());
  expectInputError([] { io::parseQueryCsv("", "q.csv"); }, {"q.csv", "line 1", "header"});
  expectInputError([] { io::parseQueryCsv("sx,sy\n", "q.csv"); }, {"q.csv", "line 1"});
  expectInputError([] { io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n1,2,3\n", "q.csv"); },
                   {"line 2", "6 fields"});
  expectInputError(
      [] { io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n1,2,3,4,5,0x6\n", "q.csv"); },
      {"line 2", "gyaw_deg"});
  expectInputError(
      [] { io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n1,2,400,4,5,6\n", "q.csv"); },
      {"line 2", "syaw_deg", "out of range"});
  expectInputError(
      [] { io::parseQueryCsv("sx,sy,syaw_deg,gx,gy,gyaw_deg\n1e8,2,4,4,5,6\n", "q.csv"); },
      {"line 2", "sx", "out of range"});
  EXPECT_EQ(io::planCsvHeader().rfind("index,status,reason,length_m,planning_time_ms,strategy", 0),
            0u);
  PlanResult r;
  r.status = PlanStatus::GoalOccupied;
  r.reason = PlanReason::GoalFootprintBlocked;
  r.message = "the target footprint overlaps an obstacle by 1.275 m at (4.50, 2.50)";
  // No length and no clearance for a failure; the message quoted, a quote in it doubled.
  EXPECT_EQ(io::planCsvRow(3, r),
            "3,goal_occupied,goal_footprint_blocked,,0.000,none,0,0,,\"the target footprint "
            "overlaps an obstacle by 1.275 m at (4.50, 2.50)\"");
  EXPECT_EQ(io::csvField("say \"hi\", twice\n"), "\"say \"\"hi\"\", twice \"");
}

TEST(BoundedInput, DeadlineAndStrategyKeys) {
  PlannerConfig c;
  TrajectoryConfig t;
  parsePlannerSettings("time_budget_s: 0.25\nstrategies: [hybrid_search, lattice]\n", "p.yaml", c,
                       t);
  EXPECT_DOUBLE_EQ(c.time_budget_s, 0.25);
  ASSERT_EQ(c.strategies.size(), 2u);
  EXPECT_EQ(c.strategies[0], StrategyKind::HybridSearch);
  EXPECT_EQ(c.strategies[1], StrategyKind::Lattice);
  expectInputError([&] { parsePlannerSettings("time_budget_s: 0\n", "p.yaml", c, t); },
                   {"time_budget_s", "(0, 3600]"});
  expectInputError([&] { parsePlannerSettings("strategies: []\n", "p.yaml", c, t); },
                   {"strategies"});
  expectInputError([&] { parsePlannerSettings("strategies: lattice\n", "p.yaml", c, t); },
                   {"strategies"});
}
