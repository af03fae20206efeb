// Evaluation among moving machines (issue 24, docs/NAVIGATION.md "Evaluation among moving
// machines"): for each crossing family and seed, generateCrossingScenario() gives a fenced yard
// whose truck lanes run from wall to wall; the Navigator drives it once per localization template
// (a scenario file without map, start, goal and movers), with the trucks' plans unknown and
// published (`movers[i].plan_known`), and once without the trucks (the time lost to them).
// Prints a markdown table per family, localization and plan knowledge; --runs-csv lists every run.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "scenario_yaml.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/navigation/crossing_scenarios.hpp"
#include "sitenav/simulation/navigation_sim.hpp"
#include "sitenav/simulation/sensor_sim.hpp"

using namespace sitenav;

namespace {

struct Job {
  std::string family, localization;
  std::uint64_t seed = 0;
  bool known = false;
  LiveScenario site;
  const YAML::Node* tmpl = nullptr;
  std::string tmpl_path;
};

struct Outcome {
  SimResult run;
  double baseline_s = -1.0;  ///< [s] the same run without the movers (-1: not reached)
  double period_s = 0.0;     ///< [s] the slowest mover's lane period (2 length / speed)
  double wall_s = 0.0;
};

double lanePeriod(const std::vector<Mover>& movers) {
  double worst = 0.0;
  for (const Mover& m : movers) {
    double length = 0.0;
    for (std::size_t i = 1; i < m.path.size(); ++i) length += (m.path[i] - m.path[i - 1]).norm();
    worst = std::max(worst, 2.0 * length / m.speed);
  }
  return worst;
}

Outcome runJob(const Job& job, bool baseline) {
  LiveScenario site = job.site;
  for (Mover& m : site.dynamics.movers) m.plan_known = job.known;
  io::Scenario sc = io::parseScenario(tools::liveScenarioText(*job.tmpl, site, "generated.grid"),
                                      job.tmpl_path, ".");
  sc.planner.time_budget_s = std::max(sc.planner.time_budget_s, 1.0);
  const PreparedRun prep = io::prepareScenario(sc, site.map);
  SimulationConfig cfg = sc.simulation;
  cfg.seed = mixSeed(sc.simulation.seed, job.seed);
  cfg.record_trace = false;
  Outcome o;
  o.period_s = lanePeriod(site.dynamics.movers);
  const auto t0 = std::chrono::steady_clock::now();
  o.run = simulateNavigation(*prep.navigation, cfg);
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (baseline) {
    NavigationProblem quiet = *prep.navigation;
    quiet.dynamics.movers.clear();
    const SimResult b = simulateNavigation(quiet, cfg);
    if (b.status == SimStatus::Reached) o.baseline_s = b.duration_s;
  }
  return o;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Tally {
  int runs = 0, reached = 0, blocked = 0, collisions = 0, mover_collisions = 0, other = 0;
  int with_contact = 0;  ///< runs with any overlap with a mover
  double closest = std::numeric_limits<double>::infinity();
  std::vector<double> lost_s, lost_periods;
  double sim_s = 0.0, wall_s = 0.0;
  void add(const Outcome& o) {
    const SimResult& r = o.run;
    ++runs;
    reached += r.status == SimStatus::Reached;
    blocked += r.status == SimStatus::Blocked;
    collisions += r.status == SimStatus::Collision;
    mover_collisions += r.collision && r.collision->with == ContactWith::Mover;
    other += r.status != SimStatus::Reached && r.status != SimStatus::Blocked &&
             r.status != SimStatus::Collision;
    with_contact += r.mover_contacts > 0;
    if (r.closest_mover_approach.mover >= 0)
      closest = std::min(closest, r.closest_mover_approach.distance_m);
    if (r.status == SimStatus::Reached && o.baseline_s >= 0.0) {
      lost_s.push_back(r.duration_s - o.baseline_s);
      if (o.period_s > 0.0) lost_periods.push_back((r.duration_s - o.baseline_s) / o.period_s);
    }
    sim_s += r.duration_s;
    wall_s += o.wall_s;
  }
};

void printRow(const std::string& name, const Tally& t) {
  auto pct = [](int n, int d) { return d > 0 ? 100.0 * n / d : 0.0; };
  std::printf(
      "| %s | %d | %d (%.1f %%) | %d | %d | %d | %d | %.2f | %.1f / %.1f | %.2f / %.2f | %.0fx |\n",
      name.c_str(), t.runs, t.reached, pct(t.reached, t.runs), t.blocked, t.collisions, t.other,
      t.with_contact, std::isfinite(t.closest) ? t.closest : -1.0, percentile(t.lost_s, 0.5),
      percentile(t.lost_s, 0.95), percentile(t.lost_periods, 0.5), percentile(t.lost_periods, 0.95),
      t.wall_s > 0.0 ? t.sim_s / t.wall_s : 0.0);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

/// Every run: family x seed (yards with a path) x template x plan knowledge; an unknown family
/// name throws InputError.
std::vector<Job> makeJobs(const std::string& families, std::uint64_t first, std::uint64_t last,
                          const std::string& known, const std::vector<std::string>& tmpl_paths,
                          const std::vector<YAML::Node>& tmpls,
                          const CrossingSiteOptions& options) {
  std::vector<Job> jobs;
  for (const std::string& name : split(families)) {
    const auto fam = crossingFamilyFromString(name);
    if (!fam) throw InputError("--families: unknown family '" + name + "'");
    for (std::uint64_t seed = first; seed <= last; ++seed) {
      LiveScenario site = generateCrossingScenario(*fam, seed, options);
      if (!site.path_exists) continue;
      for (std::size_t k = 0; k < tmpls.size(); ++k)
        for (bool plan : {false, true}) {
          if ((plan && known == "off") || (!plan && known == "on")) continue;
          const std::string loc = std::filesystem::path(tmpl_paths[k]).stem().string();
          jobs.push_back(Job{name, loc, seed, plan, site, &tmpls[k], tmpl_paths[k]});
        }
    }
  }
  return jobs;
}

/// Each run as DIR/<family>_<seed>.grid and DIR/<family>_<seed>_<loc>_<plan>.yaml.
void dumpJobs(const std::vector<Job>& jobs, const std::string& dump_dir) {
  std::filesystem::create_directories(dump_dir);
  for (const Job& j : jobs) {
    const std::string stem = j.family + "_" + std::to_string(j.seed);
    std::ofstream(std::filesystem::path(dump_dir) / (stem + ".grid")) << toAsciiGrid(j.site.map);
    LiveScenario s = j.site;
    for (Mover& m : s.dynamics.movers) m.plan_known = j.known;
    // The run's own seed, so that `sitenav simulate` drives the same run.
    YAML::Node tmpl = YAML::Clone(*j.tmpl);
    const std::uint64_t base =
        tmpl["simulation"]["seed"] ? tmpl["simulation"]["seed"].as<std::uint64_t>() : 1;
    tmpl["simulation"]["seed"] = mixSeed(base, j.seed);
    std::ofstream(std::filesystem::path(dump_dir) /
                  (stem + "_" + j.localization + (j.known ? "_known" : "_unknown") + ".yaml"))
        << tools::liveScenarioText(tmpl, s, stem + ".grid") << '\n';
  }
}

std::vector<Outcome> runJobs(const std::vector<Job>& jobs, int threads) {
  std::vector<Outcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i)
    pool.emplace_back([&] {
      for (std::size_t j; (j = next++) < jobs.size();) outcomes[j] = runJob(jobs[j], jobs[j].known);
    });
  for (std::thread& t : pool) t.join();
  return outcomes;
}

/// The tables on stdout and, with a path, one CSV row per run.
void report(const std::vector<Job>& jobs, const std::vector<Outcome>& outcomes,
            const std::string& runs_csv_path) {
  std::ofstream csv;
  if (!runs_csv_path.empty()) {
    csv.open(runs_csv_path);
    csv << "family,seed,localization,plan_known,status,collision_with,mover_contacts,closest_m,"
           "yields,wait_s,duration_s,baseline_s,period_s,message\n";
  }
  std::printf(
      "| family / localization / plans | runs | reached | blocked | collision | other | runs "
      "touching a mover | closest approach [m] | time lost p50 / p95 [s] | lost / lane period "
      "p50 / p95 | simulated / wall |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::map<std::string, Tally> rows;
  Tally known_all, unknown_all;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& j = jobs[i];
    const Outcome& o = outcomes[i];
    rows[j.family + " / " + j.localization + " / " + (j.known ? "known" : "unknown")].add(o);
    (j.known ? known_all : unknown_all).add(o);
    if (csv) {
      std::string msg = o.run.message;
      std::replace(msg.begin(), msg.end(), ',', ';');
      csv << j.family << ',' << j.seed << ',' << j.localization << ',' << j.known << ','
          << toString(o.run.status) << ','
          << (o.run.collision ? toString(o.run.collision->with) : "") << ',' << o.run.mover_contacts
          << ',' << o.run.closest_mover_approach.distance_m << ',' << o.run.yield_records.size()
          << ',' << o.run.wait_s << ',' << o.run.duration_s << ',' << o.baseline_s << ','
          << o.period_s << ',' << msg << '\n';
    }
  }
  for (const auto& [name, t] : rows) printRow(name, t);
  printRow("all / known", known_all);
  printRow("all / unknown", unknown_all);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"evaluation among moving machines on generated crossing yards"};
  std::string templates = "scenarios/heldout/exact.yaml";
  std::string families = "shuttle,pair,corner,parked_start,two_lanes,fast", known = "both";
  std::string runs_csv_path, dump_dir, vehicle_path;
  CrossingSiteOptions options;
  std::uint64_t first = 1, last = 10;
  int threads = 2;
  app.add_option("--templates", templates, "comma-separated scenario templates (localization)");
  app.add_option("--families", families, "comma-separated CrossingFamily names");
  app.add_option("--first-seed", first)->required();
  app.add_option("--last-seed", last)->required();
  app.add_option("--plan-known", known, "off | on | both")
      ->check(CLI::IsMember({"off", "on", "both"}));
  app.add_option("--threads", threads)->check(CLI::Range(1, 256));
  app.add_option("--runs-csv", runs_csv_path, "one row per run");
  app.add_option("--vehicle", vehicle_path, "the machine (vehicle YAML; default Thor)");
  app.add_option("--resolution", options.resolution_m, "[m] cell size of the yards")
      ->check(CLI::Range(0.05, 2.0));
  app.add_option("--dump-dir", dump_dir, "write each run as DIR/<family>_<seed>_<loc>_<plan>.yaml");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<std::string> tmpl_paths = split(templates);
    std::vector<YAML::Node> tmpls;
    if (!vehicle_path.empty()) {
      vehicle_path = std::filesystem::absolute(vehicle_path).string();
      options.vehicle = loadVehicleFile(vehicle_path);
    }
    for (const std::string& p : tmpl_paths) {
      tmpls.push_back(YAML::LoadFile(p));
      if (!vehicle_path.empty()) tmpls.back()["vehicle"] = vehicle_path;
    }
    const std::vector<Job> jobs =
        makeJobs(families, first, last, known, tmpl_paths, tmpls, options);
    if (!dump_dir.empty()) dumpJobs(jobs, dump_dir);
    report(jobs, runJobs(jobs, threads), runs_csv_path);
  } catch (const InputError& e) {
    std::fprintf(stderr, "crossing_eval: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "crossing_eval: %s\n", e.what());
    return 2;
  }
  return 0;
}
