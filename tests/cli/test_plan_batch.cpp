// `sitenav plan --queries Q.csv --csv OUT.csv` over a failing family (issue 27): a `message`
// column, empty length_m / min_clearance_m where a query failed, and for every failure a status,
// a reason and a message that say the same thing.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "support/cli_run.hpp"

using namespace sitenav;
using namespace sitenav::test;

namespace {

/// The fields of one CSV line (RFC 4180 quotes, doubled quotes inside).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

bool startsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

/// What a failure's message must lead with for its status and reason (docs/FORMATS.md).
std::string expectedLead(const std::string& status, const std::string& reason) {
  static const std::map<std::string, std::string> lead = {
      {"start_cell_occupied", "the start position ("},
      {"start_footprint_too_close", "the start footprint "},
      {"start_in_grown_obstacle", "the start lies in the grown obstacles"},
      {"goal_cell_occupied", "the target position ("},
      {"goal_footprint_blocked", "the target footprint "},
      {"goal_in_grown_obstacle", "the target lies in the grown obstacles"},
      {"unreachable", "no path: "},
      {"no_drivable_trajectory", "no drivable trajectory: "},
      {"budget", "a search ran out of its budget"},
      {"deadline", "the query's time budget of "},
      {"outside_map", "the "}};
  static const std::map<std::string, std::set<std::string>> reasons = {
      {"start_occupied",
       {"start_cell_occupied", "start_footprint_too_close", "start_in_grown_obstacle"}},
      {"goal_occupied", {"goal_cell_occupied", "goal_footprint_blocked", "goal_in_grown_obstacle"}},
      {"no_path", {"unreachable"}},
      {"infeasible", {"no_drivable_trajectory"}},
      {"budget_exhausted", {"budget", "deadline"}},
      {"invalid_input", {"outside_map"}}};
  const auto r = reasons.find(status);
  if (r == reasons.end() || !r->second.count(reason)) return "<no such pair>";
  return lead.at(reason);
}

struct Family {
  const char* name;
  std::string args;  // extra options of `sitenav plan`
  std::string config;
};

class PlanBatch : public ::testing::Test {
 protected:
  TempDir dir;
  // Uniform random poses on (and a little beyond) two generated 120 m sites: most fail, in every
  // way a query can fail.
  std::string queries(std::uint64_t seed, int n) {
    std::uint64_t s = seed;
    const auto next = [&s](double lo, double hi) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    std::ostringstream q;
    q << "sx,sy,syaw_deg,gx,gy,gyaw_deg\n";
    for (int i = 0; i < n; ++i)
      q << next(2, 118) << ',' << next(2, 118) << ',' << next(-180, 180) << ',' << next(-4, 124)
        << ',' << next(2, 118) << ',' << next(-180, 180) << '\n';
    return dir.file("q" + std::to_string(seed) + ".csv", q.str());
  }
  std::string site(std::uint64_t seed) {
    SiteGeneratorConfig c;
    c.size_m = 120.0;
    c.seed = seed;
    return dir.file("site" + std::to_string(seed) + ".grid", toAsciiGrid(generateSite(c)));
  }
};

TEST_F(PlanBatch, EveryFailureSaysTheSameThingThreeTimes) {
  const std::vector<Family> families = {
      {"defaults", "", ""},
      {"paper_only", "", "trajectory: { curve_shortcut: false, max_replans: 0 }\n"},
      {"deadline", "--time-budget 0.000001", ""},
      {"expansions", "", "max_expansions: 20\ntrajectory: { hybrid: { max_expansions: 20 } }\n"}};
  std::map<std::string, int> seen;  // reason -> failures
  int rows = 0;
  for (std::uint64_t seed : {1, 2}) {
    const std::string map = site(seed), q = queries(seed, 24);
    for (const Family& f : families) {
      std::string args = "plan --map " + map + " --queries " + q + " --csv " + dir.path("out.csv");
      if (!f.config.empty()) args += " --config " + dir.file("p.yaml", f.config);
      const CliRun r = runCli(dir, args + " " + f.args);
      ASSERT_EQ(r.code, 0) << f.name << ": " << r.err;
      std::istringstream csv(slurp(dir.path("out.csv")));
      std::string line;
      std::getline(csv, line);
      ASSERT_EQ(line,
                "index,status,reason,length_m,planning_time_ms,strategy,expansions,"
                "direction_changes,min_clearance_m,message");
      while (std::getline(csv, line)) {
        const auto v = csvFields(line);
        ASSERT_EQ(v.size(), 10u) << line;
        ++rows;
        const std::string &status = v[1], &reason = v[2], &message = v[9];
        EXPECT_FALSE(message.empty()) << line;
        if (status == "ok") {
          EXPECT_FALSE(v[3].empty()) << line;
          EXPECT_FALSE(v[8].empty()) << line;
          continue;
        }
        ++seen[reason];
        EXPECT_EQ(v[3], "") << f.name << ": a failure has no length: " << line;
        EXPECT_EQ(v[8], "") << f.name << ": a failure has no clearance: " << line;
        EXPECT_EQ(v[5], "none") << line;
        EXPECT_TRUE(startsWith(message, expectedLead(status, reason)))
            << f.name << ": " << status << " / " << reason << " but: " << message;
        if (status != "infeasible")  // only an infeasible query had paths whose check failed
          EXPECT_EQ(message.find("failed the trajectory check"), std::string::npos) << message;
      }
    }
  }
  EXPECT_EQ(rows, 2 * 4 * 24);
  // The family reaches every kind of failure the message rules cover.
  for (const char* reason : {"start_cell_occupied", "start_footprint_too_close",
                             "goal_cell_occupied", "goal_footprint_blocked", "unreachable",
                             "no_drivable_trajectory", "budget", "deadline", "outside_map"})
    EXPECT_GT(seen[reason], 0) << "no '" << reason << "' failure in the family";
}

// `--threads N` (issue 28): the rows of three workers sharing the site are those of one, in
// query order, but for the planning time.
TEST_F(PlanBatch, ThreadsGiveTheRowsOfOneThread) {
  SiteGeneratorConfig c;
  c.size_m = 120.0;
  c.seed = 4;
  const GridMap site_map = generateSite(c);
  const std::string map = dir.file("site4.grid", toAsciiGrid(site_map));
  const Planner planner(site_map, VehicleParams{});
  std::ostringstream q;  // feasible queries of the generator, then uniform random ones
  q << slurp(queries(4, 10));
  q.precision(17);
  for (const auto& [a, b] : generateQueries(planner.map(), 20, 10.0, 100.0, 4))
    q << a.x << ',' << a.y << ',' << a.yaw * 180.0 / M_PI << ',' << b.x << ',' << b.y << ','
      << b.yaw * 180.0 / M_PI << '\n';
  const std::string qfile = dir.file("q4_mixed.csv", q.str());
  // A deadline no query reaches, loaded or not: the plans depend on nothing but the query.
  const auto rows = [&](const std::string& threads) {
    const std::string out = dir.path("out" + threads + ".csv");
    const CliRun r = runCli(dir, "plan --map " + map + " --queries " + qfile + " --csv " + out +
                                     " --time-budget 120 --threads " + threads);
    EXPECT_EQ(r.code, 0) << r.err;
    std::vector<std::vector<std::string>> v;
    std::istringstream csv(slurp(out));
    for (std::string line; std::getline(csv, line);) {
      v.push_back(csvFields(line));
      if (v.size() > 1) v.back().at(4) = "<time>";  // planning_time_ms
    }
    return v;
  };
  const auto one = rows("1"), three = rows("3");
  ASSERT_EQ(one.size(), 1u + 10u + 20u);
  int ok = 0;
  for (std::size_t i = 1; i < one.size(); ++i) {
    EXPECT_EQ(one[i].at(0), std::to_string(i - 1));
    ok += one[i].at(1) == "ok" ? 1 : 0;
  }
  EXPECT_GE(ok, 15) << "the generator's queries are feasible";
  EXPECT_LT(ok, 30) << "and the random ones mostly not";
  EXPECT_EQ(one, three);
}

TEST_F(PlanBatch, BadThreadCountsAreRefusedNamingTheOption) {
  const std::string map = site(1), q = queries(1, 3);
  const std::string batch = "plan --map " + map + " --queries " + q + " --csv " + dir.path("o.csv");
  for (const char* bad :
       {"0", "-1", "-4", "257", "100000", "99999999999999999999", "two", "2.5", "''", "3x"}) {
    const CliRun r = runCli(dir, batch + " --threads " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << bad << ": " << r.err;
  }
  const CliRun single =
      runCli(dir, "plan --map " + map + " --start 10,10,0 --goal 20,10,0" + " --threads 2");
  EXPECT_EQ(single.code, 2) << single.err;
  EXPECT_NE(single.err.find("--threads"), std::string::npos) << single.err;
  EXPECT_EQ(runCli(dir, batch + " --threads 256").code, 0);
}

}  // namespace
