// Closed-loop evaluation on generated manoeuvres (issue 13, docs/EXPERIMENTS.md "Held-out
// manoeuvres"): for each family and seed, generateManoeuvre() gives the site and the poses, the
// default planner plans once, and `--runs` seeded runs drive it with the localization, sensors,
// controller and vehicle of a scenario template (a scenario file without map, start and goal).
// Prints one CSV row per manoeuvre (--csv) and a markdown summary per family on stdout.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_yaml.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

using namespace sitenav;

namespace {

struct Family {
  ManoeuvreFamily family;
  const char* name;
};
constexpr Family kFamilies[] = {{ManoeuvreFamily::ParallelMove, "parallel"},
                                {ManoeuvreFamily::Bay, "bay"},
                                {ManoeuvreFamily::DeadEnd, "dead_end"},
                                {ManoeuvreFamily::Yard, "yard"},
                                {ManoeuvreFamily::Yard, "long_drive"}};

/// "long_drive": a drive of at least 100 m across the seed's yard between two poses that keep
/// the footprint `end_clearance` [m] from every obstacle (the yard family's own poses may stand
/// next to a building). Falls back to the yard's poses when none is found.
Manoeuvre longDrive(std::uint64_t seed, double end_clearance) {
  Manoeuvre m = generateManoeuvre(ManoeuvreFamily::Yard, seed);
  const PlanningMap pm(m.map, VehicleParams{});
  const FootprintChecker checker(m.map, VehicleParams{});
  for (const auto& [s, g] : generateQueries(pm, 200, 100.0, 1000.0, mixSeed(seed, 77))) {
    if (checker.clearance(s, 10.0) < end_clearance || checker.clearance(g, 10.0) < end_clearance)
      continue;
    m.start = s;
    m.goal = g;
    return m;
  }
  return m;
}

/// The template with the manoeuvre's poses and `map` put in, as YAML text.
std::string scenarioText(const YAML::Node& tmpl, const Manoeuvre& m, const std::string& map) {
  return tools::emit(tools::withPoses(tmpl, map, m.start, m.goal));
}

/// The template with the manoeuvre's poses put in (the map is given in memory).
io::Scenario scenarioFor(const YAML::Node& tmpl, const std::string& source, const Manoeuvre& m) {
  return io::parseScenario(scenarioText(tmpl, m, "generated.grid"), source,
                           std::filesystem::path(source).parent_path().string());
}

void dumpScenario(const std::string& dir, const std::string& stem, const YAML::Node& tmpl,
                  const Manoeuvre& m) {
  std::filesystem::create_directories(dir);
  std::ofstream(std::filesystem::path(dir) / (stem + ".grid")) << toAsciiGrid(m.map);
  std::ofstream(std::filesystem::path(dir) / (stem + ".yaml"))
      << scenarioText(tmpl, m, stem + ".grid") << '\n';
}

/// Everything the family summary needs of the runs of all its manoeuvres.
struct Tally {
  int manoeuvres = 0, no_plan = 0;
  std::vector<SimResult> runs;
  int open_runs = 0,
      open_reached = 0;  ///< runs on routes whose planned clearance >= --open-clearance
};

double share(int n, int d) { return d > 0 ? 100.0 * n / d : 0.0; }

void printSummary(const std::string& name, const Tally& t, double tol_m, double tol_deg) {
  const MonteCarloSummary s = summarize(t.runs);
  int within = 0, good = 0;
  long samples = 0, inside = 0;
  for (const SimResult& r : t.runs) {
    if (r.final_position_error_m <= tol_m && r.final_heading_error_deg <= tol_deg) ++within;
    if (r.final_position_error_m <= 1.0 && r.final_heading_error_deg <= 5.0) ++good;
    samples += r.consistency_samples;
    inside += r.consistency_inside;
  }
  std::printf("| %s | %d (%d not planned) | %d | ", name.c_str(), t.manoeuvres, t.no_plan, s.runs);
  for (std::size_t i = 0; i < s.status_counts.size(); ++i)
    if (s.status_counts[i] > 0)
      std::printf("%s %d ", toString(static_cast<SimStatus>(i)), s.status_counts[i]);
  std::printf(
      "| %d | %d / %d | %.1f %% | %.1f %% | %.3f / %.3f / %.3f | %.2f / %.2f | %.3f / %.3f | %.2f "
      "| %.1f %% |\n",
      s.contacts, t.open_reached, t.open_runs, share(within, s.runs), share(good, s.runs),
      s.final_position_error_m.p50, s.final_position_error_m.p95, s.final_position_error_m.max,
      s.final_heading_error_deg.p95, s.final_heading_error_deg.max, s.rms_lateral_error_m.p50,
      s.rms_lateral_error_m.max, s.min_clearance_m,
      samples > 0 ? 100.0 * static_cast<double>(inside) / static_cast<double>(samples) : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"closed-loop evaluation on generated manoeuvres"};
  std::string tmpl_path, families = "parallel,bay,dead_end,yard", csv_path;
  std::uint64_t first = 1, last = 10;
  int runs = 20, threads = 0;
  double tol_m = 0.10, tol_deg = 1.0, open_clearance = 3.0;
  app.add_option("--template", tmpl_path, "scenario file without map/start/goal")->required();
  app.add_option("--families", families, "comma-separated: parallel,bay,dead_end,yard");
  app.add_option("--first-seed", first)->required();
  app.add_option("--last-seed", last)->required();
  app.add_option("--runs", runs, "seeded runs per manoeuvre")->check(CLI::Range(1, 100000));
  app.add_option("--threads", threads)->check(CLI::Range(0, 256));
  app.add_option("--csv", csv_path, "one row per manoeuvre");
  app.add_option("--tolerance-m", tol_m, "the 'within' column's position bound [m]");
  app.add_option("--tolerance-deg", tol_deg, "the 'within' column's heading bound [deg]");
  std::string dump_dir, runs_csv_path;
  double time_budget = 0.0;
  app.add_option(
         "--time-budget", time_budget,
         "planning deadline per manoeuvre [s] (default: the template's, 1 s): a large one makes "
         "the plans, and so the figures, independent of the machine's load")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option(
      "--runs-csv", runs_csv_path,
      "one row per run (its seed reproduces it: simulation.seed in the dumped scenario)");
  app.add_option("--dump-dir", dump_dir,
                 "write each manoeuvre as DIR/<family>_<seed>.grid + .yaml, a scenario for "
                 "`sitenav simulate`");
  app.add_option("--open-clearance-m", open_clearance,
                 "routes whose planned footprint clearance (start and goal included) is at least "
                 "this count as open");
  CLI11_PARSE(app, argc, argv);
  try {
    const YAML::Node tmpl = YAML::LoadFile(tmpl_path);
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      csv << "family,seed,plan_status,runs,reached,stopped_uncertain,stopped_short,collision,other,"
             "final_error_p50_m,final_error_max_m,heading_error_max_deg,rms_lateral_max_m,min_"
             "clearance_m\n";
    }
    std::ofstream runs_csv;
    if (!runs_csv_path.empty()) {
      runs_csv.open(runs_csv_path);
      runs_csv << "family,seed,run,run_seed,status,abort_reason,final_error_m,heading_error_deg,"
                  "min_clearance_m,uncertain_wait_s,corrections,duration_s,estimate_error_m,"
                  "localization_error_m\n";
    }
    std::map<std::string, Tally> tallies;
    std::vector<std::string> order;
    std::stringstream fs(families);
    for (std::string name; std::getline(fs, name, ',');) {
      const Family* fam = nullptr;
      for (const Family& f : kFamilies)
        if (name == f.name) fam = &f;
      if (!fam) {
        std::fprintf(stderr, "closed_loop_eval: --families: unknown family '%s'\n", name.c_str());
        return 2;
      }
      order.push_back(name);
      Tally& t = tallies[name];
      for (std::uint64_t seed = first; seed <= last; ++seed) {
        const Manoeuvre m = name == "long_drive" ? longDrive(seed, open_clearance + 1.0)
                                                 : generateManoeuvre(fam->family, seed);
        io::Scenario sc = scenarioFor(tmpl, tmpl_path, m);
        if (time_budget > 0.0) sc.planner.time_budget_s = time_budget;
        if (!dump_dir.empty()) dumpScenario(dump_dir, name + "_" + std::to_string(seed), tmpl, m);
        const PreparedRun p = io::prepareScenario(sc, m.map);
        ++t.manoeuvres;
        if (!p.plan) {
          ++t.no_plan;
          if (csv)
            csv << name << ',' << seed << ',' << toString(p.plan.status) << ",0,0,0,0,0,0,,,,,\n";
          continue;
        }
        MonteCarloConfig mc;
        mc.runs = runs;
        mc.seed = mixSeed(sc.simulation.seed, seed);
        mc.threads = threads;
        SimulationConfig base = sc.simulation;
        base.record_trace = false;
        const MonteCarloResult r = runMonteCarlo(p.problem, base, mc);
        const MonteCarloSummary& s = r.summary;
        auto count = [&](SimStatus st) { return s.status_counts[static_cast<std::size_t>(st)]; };
        const int other = s.runs - count(SimStatus::Reached) - count(SimStatus::StoppedUncertain) -
                          count(SimStatus::StoppedShort) - count(SimStatus::Collision);
        if (csv)
          csv << name << ',' << seed << ",ok," << s.runs << ',' << count(SimStatus::Reached) << ','
              << count(SimStatus::StoppedUncertain) << ',' << count(SimStatus::StoppedShort) << ','
              << count(SimStatus::Collision) << ',' << other << ',' << s.final_position_error_m.p50
              << ',' << s.final_position_error_m.max << ',' << s.final_heading_error_deg.max << ','
              << s.rms_lateral_error_m.max << ',' << s.min_clearance_m << '\n';
        if (runs_csv)
          for (std::size_t i = 0; i < r.runs.size(); ++i) {
            const SimResult& x = r.runs[i];
            runs_csv << name << ',' << seed << ',' << i << ',' << r.seeds[i] << ','
                     << toString(x.status) << ',' << toString(x.abort_reason) << ','
                     << x.final_position_error_m << ',' << x.final_heading_error_deg << ','
                     << x.min_clearance_m << ',' << x.uncertain_wait_s << ',' << x.corrections
                     << ',' << x.duration_s << ','
                     << (x.final_estimate.position() - m.goal.position()).norm() << ','
                     << (x.final_estimate.position() - x.final_pose.position()).norm() << '\n';
          }
        t.runs.insert(t.runs.end(), r.runs.begin(), r.runs.end());
        if (p.plan.stats.min_clearance_m >= open_clearance) {
          t.open_runs += s.runs;
          t.open_reached += count(SimStatus::Reached);
        }
      }
    }
    std::printf(
        "| family | manoeuvres | runs | statuses | contacts | reached on open routes | within %.2f "
        "m / %.1f deg | within 1 m / 5 deg | "
        "final error p50 / p95 / max [m] | heading p95 / max [deg] | RMS lateral p50 / max [m] | "
        "min clearance [m] | true error within 2 sigma "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        tol_m, tol_deg);
    Tally all;
    for (const std::string& name : order) {
      const Tally& t = tallies[name];
      printSummary(name, t, tol_m, tol_deg);
      all.manoeuvres += t.manoeuvres;
      all.no_plan += t.no_plan;
      all.runs.insert(all.runs.end(), t.runs.begin(), t.runs.end());
      all.open_runs += t.open_runs;
      all.open_reached += t.open_reached;
    }
    if (order.size() > 1) printSummary("all", all, tol_m, tol_deg);
  } catch (const InputError& e) {
    std::fprintf(stderr, "closed_loop_eval: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "closed_loop_eval: %s: %s\n", tmpl_path.c_str(), e.what());
    return 2;
  }
  return 0;
}
