// Evaluation on generated changing sites (issue 16, docs/EXPERIMENTS.md "Changing sites"): for
// each family and seed, generateLiveScenario() gives the site, the poses and what changes; the
// Navigator drives it in `--runs` seeded runs with the localization, sensors, controller and
// vehicle of a scenario template (a scenario file without map, start, goal and dynamics).
// Prints a markdown summary per family on stdout; --runs-csv lists every run.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_yaml.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/navigation/live_scenarios.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

using namespace sitenav;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Tally {
  int scenarios = 0, runs = 0, contacts = 0, mover_contacts = 0;
  int with_path = 0, reached_with_path = 0, without_path = 0, blocked_without_path = 0;
  std::vector<int> status_counts = std::vector<int>(8, 0);
  std::vector<double> latency_ms, wait_s, replans;
  double sim_s = 0.0, wall_s = 0.0;
};

void printRow(const std::string& name, const Tally& t) {
  std::printf("| %s | %d | %d | ", name.c_str(), t.scenarios, t.runs);
  for (std::size_t i = 0; i < t.status_counts.size(); ++i)
    if (t.status_counts[i] > 0)
      std::printf("%s %d ", toString(static_cast<SimStatus>(i)), t.status_counts[i]);
  auto share = [](int n, int d) { return d > 0 ? 100.0 * n / d : 100.0; };
  std::printf(
      "| %d | %d | %d / %d (%.1f %%) | %d / %d (%.1f %%) | %.0f / %.0f | %.2f / %.2f / %.2f | %.1f "
      "| %.0fx |\n",
      t.contacts, t.mover_contacts, t.reached_with_path, t.with_path,
      share(t.reached_with_path, t.with_path), t.blocked_without_path, t.without_path,
      share(t.blocked_without_path, t.without_path), percentile(t.replans, 0.5),
      percentile(t.replans, 1.0), percentile(t.latency_ms, 0.5), percentile(t.latency_ms, 0.95),
      percentile(t.latency_ms, 1.0), percentile(t.wait_s, 0.5),
      t.wall_s > 0.0 ? t.sim_s / t.wall_s : 0.0);
}

void add(Tally& all, const Tally& t) {
  all.scenarios += t.scenarios;
  all.runs += t.runs;
  all.contacts += t.contacts;
  all.mover_contacts += t.mover_contacts;
  all.with_path += t.with_path;
  all.reached_with_path += t.reached_with_path;
  all.without_path += t.without_path;
  all.blocked_without_path += t.blocked_without_path;
  for (std::size_t i = 0; i < all.status_counts.size(); ++i)
    all.status_counts[i] += t.status_counts[i];
  all.latency_ms.insert(all.latency_ms.end(), t.latency_ms.begin(), t.latency_ms.end());
  all.wait_s.insert(all.wait_s.end(), t.wait_s.begin(), t.wait_s.end());
  all.replans.insert(all.replans.end(), t.replans.begin(), t.replans.end());
  all.sim_s += t.sim_s;
  all.wall_s += t.wall_s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"evaluation on generated changing sites"};
  std::string tmpl_path,
      families =
          "pile_on_route,closed_detour,closed_no_detour,closed_reopened,mover_crossing,mover_along";
  std::string runs_csv_path, dump_dir;
  std::uint64_t first = 1, last = 10;
  int runs = 10, threads = 2;
  double perception = 0.0;
  bool plans_known = false;
  app.add_option("--template", tmpl_path, "scenario file without map/start/goal/events/movers")
      ->required();
  app.add_option("--families", families, "comma-separated LiveFamily names");
  app.add_option("--first-seed", first)->required();
  app.add_option("--last-seed", last)->required();
  app.add_option("--runs", runs, "seeded runs per site")->check(CLI::Range(1, 100000));
  app.add_option("--threads", threads)->check(CLI::Range(0, 256));
  app.add_option("--perception-range-m", perception,
                 "perception.range_m of every site (0: everything known)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_flag("--plans-known", plans_known,
               "the site publishes every mover's plan (movers[i].plan_known: true)");
  app.add_option("--runs-csv", runs_csv_path, "one row per run");
  app.add_option("--dump-dir", dump_dir,
                 "write each site as DIR/<family>_<seed>.grid + .yaml for `sitenav simulate`");
  CLI11_PARSE(app, argc, argv);
  try {
    const YAML::Node tmpl = YAML::LoadFile(tmpl_path);
    std::ofstream csv;
    if (!runs_csv_path.empty()) {
      csv.open(runs_csv_path);
      csv << "family,seed,run,run_seed,path_exists,status,replans,wait_s,events_seen,min_clearance_"
             "m,"
             "mover_contacts,max_replan_ms,duration_s\n";
    }
    std::printf(
        "| family | sites | runs | statuses | contacts | of them with a mover | "
        "reached where a path exists | "
        "blocked where none | replans p50 / max | replan latency p50 / p95 / max [ms] | wait p50 "
        "[s] | "
        "simulated / wall time |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    Tally all;
    std::stringstream fs(families);
    for (std::string name; std::getline(fs, name, ',');) {
      const auto fam = liveFamilyFromString(name);
      if (!fam) {
        std::fprintf(stderr, "live_eval: --families: unknown family '%s'\n", name.c_str());
        return 2;
      }
      Tally t;
      for (std::uint64_t seed = first; seed <= last; ++seed) {
        LiveScenario site = generateLiveScenario(*fam, seed);
        if (perception > 0.0) site.dynamics.perception_range_m = perception;
        for (Mover& m : site.dynamics.movers) m.plan_known = plans_known;
        const std::string stem = name + "_" + std::to_string(seed);
        if (!dump_dir.empty()) {
          std::filesystem::create_directories(dump_dir);
          std::ofstream(std::filesystem::path(dump_dir) / (stem + ".grid"))
              << toAsciiGrid(site.map);
          std::ofstream(std::filesystem::path(dump_dir) / (stem + ".yaml"))
              << tools::liveScenarioText(tmpl, site, stem + ".grid") << '\n';
        }
        io::Scenario sc = io::parseScenario(tools::liveScenarioText(tmpl, site, "generated.grid"),
                                            tmpl_path, ".");
        sc.planner.time_budget_s = std::max(sc.planner.time_budget_s, 1.0);
        NavigationProblem p;
        p.map = std::make_shared<const GridMap>(site.map);
        p.start = sc.start;
        p.goal = sc.goal;
        p.vehicle = sc.vehicle;
        p.planner = sc.planner;
        p.trajectory = sc.trajectory;
        p.controller = sc.controller;
        p.navigator = sc.navigation;
        p.navigator.route_clearance_m = routeClearance(sc);
        p.dynamics = sc.dynamics;
        MonteCarloConfig mc;
        mc.runs = runs;
        mc.seed = mixSeed(sc.simulation.seed, seed);
        mc.threads = threads;
        SimulationConfig base = sc.simulation;
        base.record_trace = false;
        const auto t0 = std::chrono::steady_clock::now();
        const MonteCarloResult r = runMonteCarlo(p, base, mc);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++t.scenarios;
        for (std::size_t i = 0; i < r.runs.size(); ++i) {
          const SimResult& x = r.runs[i];
          ++t.runs;
          ++t.status_counts[static_cast<std::size_t>(x.status)];
          if (x.status == SimStatus::Collision) ++t.contacts;
          t.mover_contacts += x.mover_contacts > 0 ? 1 : 0;
          if (site.path_exists) {
            ++t.with_path;
            if (x.status == SimStatus::Reached) ++t.reached_with_path;
          } else {
            ++t.without_path;
            if (x.status == SimStatus::Blocked) ++t.blocked_without_path;
          }
          double worst = 0.0;
          for (const ReplanRecord& rec : x.replan_records) {
            if (rec.ok) t.latency_ms.push_back(rec.planning_time_ms);
            worst = std::max(worst, rec.planning_time_ms);
          }
          t.wait_s.push_back(x.wait_s);
          t.replans.push_back(x.replans);
          t.sim_s += x.duration_s;
          if (csv)
            csv << name << ',' << seed << ',' << i << ',' << r.seeds[i] << ','
                << (site.path_exists ? 1 : 0) << ',' << toString(x.status) << ',' << x.replans
                << ',' << x.wait_s << ',' << x.events_seen << ',' << x.min_clearance_m << ','
                << x.mover_contacts << ',' << worst << ',' << x.duration_s << '\n';
        }
        // Wall time per run on one core: the runs share `threads` cores.
        t.wall_s += wall * std::max(1, std::min(threads, runs));
      }
      printRow(name, t);
      add(all, t);
    }
    printRow("all", all);
  } catch (const InputError& e) {
    std::fprintf(stderr, "live_eval: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "live_eval: %s: %s\n", tmpl_path.c_str(), e.what());
    return 2;
  }
  return 0;
}
