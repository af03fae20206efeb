/// \file peer_compare: every planner on every problem, one CSV row per run.
///
/// Planners: sitenav's full Planner pipeline (lattice A* + B-spline trajectory + verification)
/// and OMPL's RRT*, BIT* and RRTConnect on a Reeds-Shepp space with the machine's turning radius.
/// Each OMPL planner runs with every budget. RRTConnect (which stops at its first solution) runs
/// every budget on every query; on the construction sites RRT* and BIT* (which always use their
/// whole budget) run budget b on the first N_b queries only, --budget-queries b=N_b,... (to keep
/// `make bench` within its time limit; the rank interleaves sites). The parallel moves and the
/// TPCAP cases run every budget on every problem. Every finished path is
/// sampled densely and judged by the same code: length, gear changes, curvature by finite
/// differences within a piece, and the project's footprint clearance against the original map.
///
/// The families across machines and resolutions (issue 28 point 5; bench/peers/families.hpp):
/// `indoor` (a 0.5 m robot at 0.05 m on generated floors and the ROS maps), `parking` (a 4 m car
/// at 0.05 and 0.1 m in generated lots), `truck` (the 12 m truck at 0.25 m on generated yards),
/// `thor_res` (Thor at 0.25, 0.5 and 1 m on the same yards); --set-seed seeds them apart from
/// OMPL (tune on some seeds, report on others), --family-queries / --family-maps size them, and
/// --ompl-budgets gives a planner its own budgets (e.g. rrtconnect=5,bitstar=1:5). RRT*'s and
/// BIT*'s --budget-queries limit applies per family there as on the sites.
///
/// Usage: peer_compare --out runs.csv [--sets sites,parallel,tpcap,indoor,parking,truck,thor_res]
///   [--budgets 0.1,1,5] [--ompl-budgets rrtconnect=5,bitstar=1:5] [--set-seed S]
///   [--family-queries 20] [--family-maps 4] [--ros-dir DIR] [--robot-vehicle YAML]
///   [--car-vehicle YAML] [--truck-vehicle YAML]
///   [--budget-queries 1=50,5=10] [--site-queries 100] [--parallel-variants 5]
///   [--tpcap-dir DIR] [--tpcap-vehicle vehicles/tpcap_car.yaml] [--tpcap-res 0.1] [--tpcap-block
///   12] [--tpcap-growth 3] [--tpcap-sweep]
///   [--seed 1] [--planners sitenav,rrtstar,bitstar,rrtconnect] [--sitenav-config planner.yaml]
///   [--dump-maps DIR] [--self-check]
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "families.hpp"
#include "footprint_grid.hpp"
#include "ompl_harness.hpp"
#include "path_metrics.hpp"
#include "problems.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "tpcap.hpp"

namespace sp = sitenav::peers;
using sitenav::GridMap;
using sitenav::InputError;
using sitenav::Pose2;
using sitenav::VehicleParams;

namespace {

/// The public benchmark data: $SITENAV_DATA, else ../shared/data beside the source tree.
std::string dataDir() {
  if (const char* d = std::getenv("SITENAV_DATA")) return d;
  return std::string(SITENAV_SOURCE_DIR) + "/../shared/data";
}

struct Options {
  std::string out;  ///< the CSV log (required unless --self-check)
  std::set<std::string> sets = {"sites", "parallel", "tpcap"};
  std::set<std::string> planners = {"sitenav", "rrtstar", "bitstar", "rrtconnect"};
  std::vector<double> budgets = {0.1, 1.0, 5.0};
  /// Budget [s] -> how many site queries RRT* and BIT* run it on (absent: all).
  std::map<double, int> budget_queries;
  int site_queries = 100;
  int parallel_variants = 5;
  std::string tpcap_dir = dataDir() + "/tpcap";
  double tpcap_res = 0.1;
  std::string tpcap_vehicle = std::string(SITENAV_SOURCE_DIR) + "/vehicles/tpcap_car.yaml";
  int tpcap_block = 0;       ///< sitenav block size on TPCAP [cells]; 0 = planner default
  int tpcap_growth = -1;     ///< sitenav region growing on TPCAP [cells]; -1 = planner default
  bool tpcap_sweep = false;  ///< also log sitenav with 12 block/growth combinations on TPCAP
  /// Planner settings file (docs/FORMATS.md) applied on top of each set's sitenav settings.
  std::string sitenav_config;
  unsigned seed = 1;
  bool self_check = false;
  std::string dump_maps;  ///< write every family map there as a ROS map (yaml + pgm), to look at
  // The families across machines and resolutions (issue 28 point 5).
  unsigned set_seed = 0;    ///< seeds the families' maps and queries; 0 = --seed
  int family_queries = 20;  ///< queries per family (and per cell size)
  int family_maps = 4;      ///< generated maps per family
  std::string ros_dir;      ///< ROS maps for `indoor`; empty = $SITENAV_DATA/ros_maps or default
  std::string robot_vehicle = std::string(SITENAV_SOURCE_DIR) + "/vehicles/small_robot.yaml";
  std::string car_vehicle = std::string(SITENAV_SOURCE_DIR) + "/vehicles/car4.yaml";
  std::string truck_vehicle = std::string(SITENAV_SOURCE_DIR) + "/vehicles/truck12.yaml";
  /// Planner ("rrtconnect", "rrtstar", "bitstar") -> its own budgets [s], instead of --budgets.
  std::map<std::string, std::vector<double>> ompl_budgets;
  unsigned familySeed() const { return set_seed != 0 ? set_seed : seed; }
  std::string rosDir() const { return ros_dir.empty() ? dataDir() + "/ros_maps" : ros_dir; }
};

const std::set<std::string> kSetNames = {"sites",   "parallel", "tpcap",   "indoor",
                                         "parking", "truck",    "thor_res"};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

double parseDouble(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument("trailing");
    return d;
  } catch (const std::exception&) {
    throw InputError(flag, "expected a number, got '" + v + "'");
  }
}

int parseCount(const std::string& flag, const std::string& v) {
  const double d = parseDouble(flag, v);
  if (d < 0 || d != static_cast<int>(d)) throw InputError(flag, "expected a count >= 0");
  return static_cast<int>(d);
}

const char* const kUsage =
    "usage: peer_compare --out runs.csv [--sets "
    "sites,parallel,tpcap,indoor,parking,truck,thor_res] [--budgets "
    "0.1,1,5] [--ompl-budgets rrtconnect=5,bitstar=1:5] [--set-seed S] "
    "[--family-queries 20] [--family-maps 4] [--ros-dir DIR] [--robot-vehicle "
    "YAML] [--car-vehicle YAML] [--truck-vehicle YAML] "
    "[--budget-queries 1=50,5=10] [--site-queries 100] "
    "[--parallel-variants 5] [--tpcap-dir DIR] [--tpcap-res 0.1] [--seed 1] "
    "[--tpcap-vehicle YAML] [--tpcap-block CELLS] [--tpcap-growth CELLS] "
    "[--tpcap-sweep] [--sitenav-config YAML] "
    "[--planners sitenav,rrtstar,bitstar,rrtconnect] [--dump-maps DIR] [--self-check]\n";

/// The families' flags (issue 28 point 5); false when `a` is none of them.
template <class Value>
bool parseFamilyOption(Options& o, const std::string& a, Value&& value) {
  if (a == "--ompl-budgets") {
    o.ompl_budgets.clear();
    for (const auto& item : splitList(value())) {
      const auto eq = item.find('=');
      const std::string name = item.substr(0, eq);
      if (eq == std::string::npos ||
          (name != "rrtconnect" && name != "rrtstar" && name != "bitstar"))
        throw InputError("--ompl-budgets", "expected planner=b[:b...], got '" + item + "'");
      std::stringstream ss(item.substr(eq + 1));
      std::string b;
      while (std::getline(ss, b, ':')) {
        const double d = parseDouble("--ompl-budgets", b);
        if (!(d > 0)) throw InputError("--ompl-budgets", "budgets must be > 0 s");
        o.ompl_budgets[name].push_back(d);
      }
    }
  } else if (a == "--set-seed")
    o.set_seed = static_cast<unsigned>(parseCount(a, value()));
  else if (a == "--family-queries")
    o.family_queries = parseCount(a, value());
  else if (a == "--family-maps") {
    o.family_maps = parseCount(a, value());
    if (o.family_maps < 1) throw InputError(a, "at least one map");
  } else if (a == "--ros-dir")
    o.ros_dir = value();
  else if (a == "--robot-vehicle")
    o.robot_vehicle = value();
  else if (a == "--car-vehicle")
    o.car_vehicle = value();
  else if (a == "--truck-vehicle")
    o.truck_vehicle = value();
  else
    return false;
  return true;
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw InputError(a, "needs a value");
      return argv[++k];
    };
    if (parseFamilyOption(o, a, value)) continue;
    if (a == "--out")
      o.out = value();
    else if (a == "--sets") {
      const auto l = splitList(value());
      o.sets = {l.begin(), l.end()};
      for (const auto& s : o.sets)
        if (!kSetNames.count(s))
          throw InputError("--sets", "unknown set '" + s +
                                         "' (sites, parallel, tpcap, indoor, parking, truck, "
                                         "thor_res)");
    } else if (a == "--planners") {
      const auto l = splitList(value());
      o.planners = {l.begin(), l.end()};
      for (const auto& s : o.planners)
        if (s != "sitenav" && s != "rrtstar" && s != "bitstar" && s != "rrtconnect")
          throw InputError("--planners", "unknown planner '" + s + "'");
    } else if (a == "--budgets") {
      o.budgets.clear();
      for (const auto& b : splitList(value())) {
        const double d = parseDouble("--budgets", b);
        if (!(d > 0)) throw InputError("--budgets", "budgets must be > 0 s");
        o.budgets.push_back(d);
      }
    } else if (a == "--budget-queries") {
      o.budget_queries.clear();
      for (const auto& item : splitList(value())) {
        const auto eq = item.find('=');
        if (eq == std::string::npos)
          throw InputError("--budget-queries", "expected budget=count, got '" + item + "'");
        o.budget_queries[parseDouble("--budget-queries", item.substr(0, eq))] =
            parseCount("--budget-queries", item.substr(eq + 1));
      }
    } else if (a == "--site-queries")
      o.site_queries = parseCount(a, value());
    else if (a == "--parallel-variants")
      o.parallel_variants = parseCount(a, value());
    else if (a == "--tpcap-dir")
      o.tpcap_dir = value();
    else if (a == "--tpcap-res") {
      o.tpcap_res = parseDouble(a, value());
      if (!(o.tpcap_res > 0.0)) throw InputError(a, "resolution must be > 0");
    } else if (a == "--tpcap-vehicle")
      o.tpcap_vehicle = value();
    else if (a == "--tpcap-block")
      o.tpcap_block = parseCount(a, value());
    else if (a == "--tpcap-growth")
      o.tpcap_growth = parseCount(a, value());
    else if (a == "--seed")
      o.seed = static_cast<unsigned>(parseCount(a, value()));
    else if (a == "--tpcap-sweep")
      o.tpcap_sweep = true;
    else if (a == "--sitenav-config")
      o.sitenav_config = value();
    else if (a == "--self-check")
      o.self_check = true;
    else if (a == "--dump-maps")
      o.dump_maps = value();
    else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else
      throw InputError(a, "unknown option (see --help)");
  }
  return o;
}

}  // namespace

namespace {

/// Judges sampled paths with the project's footprint checker (footprint rectangle against the
/// original map, cells as squares, outside occupied) — the same object for every planner.
class Judge {
 public:
  Judge(const GridMap& map, const VehicleParams& v) : checker_(map, v) {}
  sp::PathMetrics measure(const std::vector<sp::PathSample>& s, const Pose2& goal) const {
    return sp::measurePath(s, goal, [&](const Pose2& p) { return checker_.clearance(p); });
  }

 private:
  sitenav::FootprintChecker checker_;
};

/// sitenav's samples in the judge's format: the trajectory sampled at `spacing`, one piece per
/// spline segment.
std::vector<sp::PathSample> samplesOf(const sitenav::Trajectory& t, double spacing) {
  std::vector<sp::PathSample> out;
  for (const sitenav::TrajectorySample& s : t.sample(spacing))
    out.push_back({s.pose, s.direction, s.segment});
  return out;
}

/// The --sitenav-config file over a set's own sitenav settings (only the keys it names).
void applySettings(const Options& opt, sp::ProblemSet& set) {
  if (!opt.sitenav_config.empty())
    sitenav::loadPlannerSettingsFile(opt.sitenav_config, set.sitenav_config, set.sitenav_traj);
}

/// sitenav with OMPL's objective, path length (no gear change cost, backward metres count once,
/// the final straight approach only where it costs nothing),
/// logged as "sitenav_length": the paper's cost model makes sitenav drive further forward where
/// RRT* reverses, so lengths compare fairly only under the same objective.
void addLengthVariant(sp::ProblemSet& set) {
  sp::ProblemSet::SitenavVariant v{"sitenav_length", set.sitenav_config, set.sitenav_traj};
  v.config.gear_change_cost = 0.0;
  v.config.backward_factor = 1.0;
  v.traj.curve_final_straight_worth = 0.0;  // no preference for a straight arrival either
  set.sitenav_variants.push_back(v);
}

/// 100 queries by default: 10 sites x 10 (300 / 500 / 1000 m in turn); --site-queries is
/// rounded up to a multiple of the number of sites (min(10, queries)).
sp::ProblemSet sitesSet(const Options& opt) {
  sp::ProblemSet set;
  set.name = "sites";
  set.vehicle = VehicleParams{};
  set.ompl_check_step = 0.1;
  // One rule for every planner, the judge's: the footprint stays clear (OMPL's validity checker
  // asks no more). sitenav's own default of 0.25 m would refuse queries whose start or goal
  // footprint is closer than that, which the peers are allowed to solve.
  set.sitenav_traj.required_clearance_m = 0.0;
  applySettings(opt, set);
  addLengthVariant(set);
  const int n_sites = std::max(1, std::min(10, opt.site_queries));
  const int per_site = (opt.site_queries + n_sites - 1) / n_sites;
  set.maps = sp::constructionSites(n_sites, per_site, opt.seed, set.vehicle, set.sitenav_config);
  return set;
}

sp::ProblemSet parallelSet(const Options& opt) {
  sp::ProblemSet set;
  set.name = "parallel";
  set.vehicle = VehicleParams{};
  set.ompl_check_step = 0.1;
  set.sitenav_traj.required_clearance_m = 0.0;  // the judge's rule, as for the sites
  applySettings(opt, set);
  addLengthVariant(set);
  set.maps = sp::parallelMoves(opt.parallel_variants, opt.seed * 7919u + 13u);
  return set;
}

sp::ProblemSet tpcapSet(const Options& opt) {
  sp::ProblemSet set;
  set.name = "tpcap";
  set.vehicle = sitenav::loadVehicleFile(opt.tpcap_vehicle);
  set.ompl_check_step = 0.01;
  // A parking lot is not a construction site: the footprint must only stay clear (the judge's
  // rule for every planner), not 0.25 m away — several TPCAP poses are themselves closer.
  set.sitenav_traj.required_clearance_m = 0.0;
  // The paper's defaults (block 0.8 R_min = 24 cells, growth = half width + 0.25 m = 13 cells)
  // put most TPCAP start or goal cells inside grown obstacles; the chosen default (1.2 m blocks,
  // 0.3 m growth) keeps them free and leaves collision to the footprint verification. The sweep
  // (--tpcap-sweep) logs the alternatives under their own names.
  set.sitenav_config.block_size_cells = opt.tpcap_block > 0 ? opt.tpcap_block : 12;
  set.sitenav_config.growth_cells = opt.tpcap_growth >= 0 ? opt.tpcap_growth : 3;
  applySettings(opt, set);
  if (opt.tpcap_sweep) {
    for (const int b : {8, 12, 16, 24}) {
      for (const int g : {-1, 0, 3}) {
        if (b == set.sitenav_config.block_size_cells && g == set.sitenav_config.growth_cells)
          continue;  // that one is "sitenav" itself
        sp::ProblemSet::SitenavVariant v{"", set.sitenav_config, set.sitenav_traj};
        v.config.block_size_cells = b;
        v.config.growth_cells = g < 0 ? std::nullopt : std::optional<int>(g);
        v.name = "sitenav_b" + std::to_string(b) + "_g" +
                 (g < 0 ? std::string("def") : std::to_string(g));
        set.sitenav_variants.push_back(v);
      }
    }
  }
  for (int k = 1; k <= 20; ++k) {
    const std::string path = opt.tpcap_dir + "/Case" + std::to_string(k) + ".csv";
    const sp::TpcapCase c = sp::loadTpcap(path);
    sp::MapCase mc;
    mc.id = c.name;
    mc.map = std::make_shared<GridMap>(sp::tpcapGrid(c, opt.tpcap_res));
    mc.queries.push_back({c.name, c.start, c.goal, k - 1});
    set.maps.push_back(std::move(mc));
  }
  return set;
}

/// [m] OMPL's motion-check spacing on a family map of cell size `res`: a fifth of a cell, at
/// most 0.1 m (the sites' spacing at 1 m).
double checkStepAt(double res) { return std::min(0.1, res / 5.0); }

/// [m] the OMPL checker's inflation at cell size `res`: start and goal footprints of a family's
/// queries are clear by this much.
double marginAt(const VehicleParams& v, double res) {
  return sp::OmplHarness::inflation(v, checkStepAt(res));
}

/// A family's set: its machine, the judge's clearance rule for sitenav (as on the sites), the
/// planner defaults for that machine and cell size, and the length variant.
sp::ProblemSet familySet(const Options& opt, const std::string& name, const VehicleParams& v) {
  sp::ProblemSet set;
  set.name = name;
  set.vehicle = v;
  set.sitenav_traj.required_clearance_m = 0.0;
  applySettings(opt, set);
  addLengthVariant(set);
  return set;
}

/// Every map's OMPL check spacing from its cell size.
void setCheckSteps(sp::ProblemSet& set) {
  for (sp::MapCase& mc : set.maps) mc.ompl_check_step = checkStepAt(mc.map->resolution());
}

int perMap(const Options& opt) {
  return (opt.family_queries + opt.family_maps - 1) / opt.family_maps;
}

/// `indoor`: the 0.5 m robot at 0.05 m on generated floors (--family-queries over --family-maps
/// floors) and on the ROS maps at 0.05 m (--family-queries over all of them), when present.
sp::ProblemSet indoorSet(const Options& opt) {
  sp::ProblemSet set = familySet(opt, "indoor", sitenav::loadVehicleFile(opt.robot_vehicle));
  const double res = 0.05;
  const double margin = marginAt(set.vehicle, res);
  set.maps = sp::indoorFloors(opt.family_maps, perMap(opt), opt.familySeed(), set.vehicle,
                              set.sitenav_config, res, margin);
  if (opt.ros_dir != "-")  // "-": no ROS maps
    for (auto& mc : sp::rosMaps(opt.rosDir(), opt.family_queries, opt.familySeed(), set.vehicle,
                                set.sitenav_config, res, margin))
      set.maps.push_back(std::move(mc));
  setCheckSteps(set);
  return set;
}

/// `parking`: the 4 m car in the same generated lots at 0.05 m and at 0.1 m.
sp::ProblemSet parkingSet(const Options& opt) {
  sp::ProblemSet set = familySet(opt, "parking", sitenav::loadVehicleFile(opt.car_vehicle));
  for (const double res : {0.05, 0.1})
    for (auto& mc : sp::parkingLots(opt.family_maps, perMap(opt), opt.familySeed(), set.vehicle,
                                    res, marginAt(set.vehicle, res)))
      set.maps.push_back(std::move(mc));
  setCheckSteps(set);
  return set;
}

/// `truck` (the 12 m truck at 0.25 m) and `thor_res` (Thor at 1, 0.5 and 0.25 m, the same yards
/// and queries at each): generated yards scaled to the machine.
sp::ProblemSet yardSet(const Options& opt, const std::string& name, const std::string& family,
                       const VehicleParams& v, const std::vector<double>& resolutions) {
  sp::ProblemSet set = familySet(opt, name, v);
  set.maps =
      sp::yards(family, opt.family_maps, perMap(opt), opt.familySeed(), v, set.sitenav_config,
                resolutions, [&](double res) { return marginAt(v, res); });
  setCheckSteps(set);
  return set;
}

sp::ProblemSet truckSet(const Options& opt) {
  return yardSet(opt, "truck", "truck", sitenav::loadVehicleFile(opt.truck_vehicle), {0.25});
}

sp::ProblemSet thorResSet(const Options& opt) {
  return yardSet(opt, "thor_res", "thor", VehicleParams{}, {1.0, 0.5, 0.25});
}

/// One self-check expectation after another: a failed one is printed and remembered.
struct SelfCheck {
  bool ok = true;
  void operator()(bool cond, const std::string& what) {
    if (!cond) {
      std::fprintf(stderr, "self-check FAILED: %s\n", what.c_str());
      ok = false;
    }
  }
};

/// The 20 TPCAP cases: start and goal footprints free on the rasterised map? (printed)
void printTpcapCases(const Options& opt) {
  const sp::ProblemSet set = tpcapSet(opt);
  for (const auto& mc : set.maps) {
    const sp::FootprintGrid fg(*mc.map, set.vehicle, 0.0);
    const sp::OmplHarness h(*mc.map, set.vehicle, set.ompl_check_step, 0.05);
    const auto& q = mc.queries[0];
    std::fprintf(stderr,
                 "%s: %dx%d cells, %zu occupied, start %s / %s, goal %s / %s (footprint / "
                 "OMPL-inflated by %.3f m)\n",
                 mc.id.c_str(), mc.map->width(), mc.map->height(), mc.map->occupiedCount(),
                 fg.collides(q.start) ? "COLLIDES" : "free",
                 h.grid().collides(q.start) ? "COLLIDES" : "free",
                 fg.collides(q.goal) ? "COLLIDES" : "free",
                 h.grid().collides(q.goal) ? "COLLIDES" : "free", h.inflationMargin());
  }
}

/// The families (issue 28 point 5), one small instance each (the ROS maps only with --sets
/// indoor): queries posed, every start and goal footprint clear by the OMPL margin and judged
/// clear by the project's footprint checker, the same yard queries at every cell size.
bool selfCheckFamilies(const Options& opt) {
  SelfCheck expect;
  Options small = opt;
  small.family_maps = 1;
  small.family_queries = 6;
  if (!opt.sets.count("indoor")) small.ros_dir = "-";
  for (const auto make : {&indoorSet, &parkingSet, &truckSet, &thorResSet}) {
    const sp::ProblemSet set = make(small);
    std::set<double> resolutions;
    for (const sp::MapCase& mc : set.maps) {
      resolutions.insert(mc.map->resolution());
      const sp::FootprintGrid fg(*mc.map, set.vehicle, marginAt(set.vehicle, mc.map->resolution()));
      const sitenav::FootprintChecker checker(*mc.map, set.vehicle);
      int clear = 0;
      for (const sp::Query& q : mc.queries)
        clear += !fg.collides(q.start) && !fg.collides(q.goal) &&
                 checker.clearance(q.start) > 0.0 && checker.clearance(q.goal) > 0.0;
      std::fprintf(stderr, "%s %s: %dx%d cells at %g m, %zu occupied, %zu queries, %d clear\n",
                   set.name.c_str(), mc.id.c_str(), mc.map->width(), mc.map->height(),
                   mc.map->resolution(), mc.map->occupiedCount(), mc.queries.size(), clear);
      expect(clear == static_cast<int>(mc.queries.size()), mc.id + ": every pose clear");
      expect(mc.family.rfind("indoor_ros", 0) == 0 || mc.queries.size() >= 4,
             mc.id + ": at least 4 of 6 queries posed");
    }
    expect(!set.maps.empty(), set.name + ": maps generated");
    if (set.name == "thor_res") {
      expect(resolutions.size() == 3, "thor_res: three cell sizes");
      for (const sp::MapCase& mc : set.maps)
        expect(mc.queries.size() == set.maps[0].queries.size(),
               mc.id + ": the same queries at every cell size");
    }
  }
  return expect.ok;
}

/// Checks the bench's own pieces before any figure is trusted: the TPCAP loader (good and
/// malformed rows), the rasteriser (a known square), the fast footprint test against its brute
/// force reference on random poses, start/goal validity of the 20 cases (printed) and the
/// families' generators.
bool selfCheck(const Options& opt) {
  SelfCheck expect;
  // Loader: a valid row with one triangle, and rows that must be rejected with InputError.
  const sp::TpcapCase c = sp::parseTpcap("1,2,0.5,3,4,7,1,3,0,0,1,0,0,1\n", "inline");
  expect(c.polygons.size() == 1 && c.polygons[0].size() == 3, "parse triangle");
  expect(std::abs(c.goal.yaw - sitenav::normalizeAngle(7.0)) < 1e-12, "yaw normalised");
  expect(c.start.x == 0.0 && c.start.y == 0.0 && c.shift == sitenav::Vec2(1, 2), "local frame");
  for (const std::string bad : {"1,2,3", "1,2,3,4,5,6,1,3,0,0,1,0,0", "1,2,3,4,5,6,1,2,0,0,1,1",
                                "1,2,3,4,5,6,x", "1,2,3,4,5,6,-1", "1,2,3,4,5,6,0,9"}) {
    bool threw = false;
    try {
      (void)sp::parseTpcap(bad, "bad");
    } catch (const InputError&) {
      threw = true;
    }
    expect(threw, "reject '" + bad + "'");
  }
  // Rasteriser: the square [1, 2] x [1, 2] at 0.1 m covers cells 10..20 in both axes (closed
  // squares: the boundary cells on either side touch it), 11 x 11 = 121 cells.
  GridMap g(40, 40, 0.1);
  sp::rasterizePolygons(g, {{{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}}});
  expect(g.occupiedCount() == 121,
         "square rasterises to 121 cells, got " + std::to_string(g.occupiedCount()));
  // A thin sliver inside one cell still occupies it.
  GridMap g2(10, 10, 1.0);
  sp::rasterizePolygons(g2, {{{3.2, 3.2}, {3.4, 3.25}, {3.3, 3.3}}});
  expect(g2.occupiedCount() == 1 && g2.occupied(3, 3), "sliver occupies its cell");
  // Fast footprint test == brute force, on a random map and random poses.
  std::mt19937 rng(opt.seed);
  GridMap rnd(60, 40, 0.5, sitenav::Vec2(-3.0, 2.0));
  std::bernoulli_distribution occ(0.03);
  for (int j = 0; j < rnd.height(); ++j)
    for (int i = 0; i < rnd.width(); ++i) rnd.set(i, j, occ(rng));
  std::uniform_real_distribution<double> ux(-5.0, 30.0), uy(0.0, 25.0), uyaw(-3.2, 3.2);
  int mismatches = 0, hits = 0;
  for (const double margin : {0.0, 0.13}) {
    const sp::FootprintGrid fg(rnd, sp::tpcapCar(), margin);
    for (int k = 0; k < 20000; ++k) {
      const Pose2 p{ux(rng), uy(rng), uyaw(rng)};
      const bool a = fg.collides(p);
      hits += a;
      if (a != fg.collidesReference(p)) ++mismatches;
    }
  }
  expect(mismatches == 0, "fast footprint test disagrees with the reference " +
                              std::to_string(mismatches) + " times");
  expect(hits > 1000 && hits < 39000, "random footprint poses hit both outcomes");
  // The car file says what the TPCAP rules say.
  {
    const VehicleParams file = sitenav::loadVehicleFile(opt.tpcap_vehicle);
    const VehicleParams want = sp::tpcapCar();
    expect(std::abs(file.wheelbase - want.wheelbase) < 1e-9 &&
               std::abs(file.length_front - want.length_front) < 1e-9 &&
               std::abs(file.length_rear - want.length_rear) < 1e-9 &&
               std::abs(file.width - want.width) < 1e-9 &&
               std::abs(file.max_steering - want.max_steering) < 1e-9,
           opt.tpcap_vehicle + " matches the TPCAP car (2.8 m, 0.96 / 0.929 m, 1.942 m, 0.75 rad)");
  }
  if (opt.sets.count("tpcap")) printTpcapCases(opt);
  expect.ok = selfCheckFamilies(opt) && expect.ok;
  std::fprintf(stderr, "self-check %s\n", expect.ok ? "passed" : "FAILED");
  return expect.ok;
}

/// One CSV row.
struct Row {
  std::string set, problem, planner;
  double budget_s = 0.0;
  bool success = false;
  std::string status;
  double time_ms = 0.0, solve_ms = 0.0, prep_ms = 0.0;
  sp::PathMetrics m;
  std::string note;           ///< the planner's own message (sitenav), free text
  std::string family;         ///< the map's family (the set's name where it has none)
  double resolution_m = 0.0;  ///< [m] the map's cell size
};

/// Free text as one CSV field: quoted, inner quotes doubled, line breaks flattened.
std::string csvText(const std::string& t) {
  std::string out = "\"";
  for (char ch : t) {
    if (ch == '"')
      out += "\"\"";
    else if (ch == '\n' || ch == '\r')
      out += ' ';
    else
      out += ch;
  }
  return out + "\"";
}

class CsvLog {
 public:
  explicit CsvLog(const std::string& path) : out_(path) {
    if (!out_) throw InputError(path, "cannot write the CSV log");
    out_ << "set,problem,planner,budget_s,success,status,time_ms,solve_ms,prep_ms,length_m,"
            "direction_changes,min_clearance_m,max_curvature,end_pos_err_m,end_yaw_err_deg,note,"
            "family,resolution_m\n";
  }
  void write(const Row& r) {
    char buf[512];
    const bool has_path = r.status != "no_solution" && r.m.length_m > 0.0;
    auto num = [&](double v) -> std::string {
      if (!has_path || !std::isfinite(v)) return "";
      char b[64];
      std::snprintf(b, sizeof b, "%.6g", v);
      return b;
    };
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%.3g,%d,%s,%.4f,%.4f,%.4f,", r.set.c_str(),
                  r.problem.c_str(), r.planner.c_str(), r.budget_s, r.success ? 1 : 0,
                  r.status.c_str(), r.time_ms, r.solve_ms, r.prep_ms);
    out_ << buf << num(r.m.length_m) << ','
         << (has_path ? std::to_string(r.m.direction_changes) : "") << ','
         << num(r.m.min_clearance_m) << ',' << num(r.m.max_curvature) << ','
         << num(r.m.end_position_error_m) << ',' << num(sitenav::rad2deg(r.m.end_yaw_error_rad))
         << ',' << csvText(r.note) << ',' << r.family << ',' << r.resolution_m << '\n';
    out_.flush();
  }

 private:
  std::ofstream out_;
};

/// The common verdict: a path counts as solved only if it reaches the goal pose, never touches
/// an obstacle with the footprint and never bends tighter than the steering allows.
std::string verdict(const sp::PathMetrics& m, const VehicleParams& v) {
  // 1e-3 relative: the finite-difference estimate of an exact 1/R arc is within 1e-5 of it.
  if (m.max_curvature > v.maxCurvature() * (1.0 + 1e-3)) return "curvature";
  if (!(m.min_clearance_m > 0.0)) return "collision";
  if (m.end_position_error_m > 0.05 || m.end_yaw_error_rad > sitenav::deg2rad(1.0))
    return "goal_miss";
  return "ok";
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The budgets `planner` runs: its own (--ompl-budgets) or the common ones (--budgets).
const std::vector<double>& budgetsOf(const Options& opt, const std::string& planner) {
  const auto own = opt.ompl_budgets.find(planner);
  return own != opt.ompl_budgets.end() ? own->second : opt.budgets;
}

/// --dump-maps: the map as a ROS map and its queries as CSV, to look at.
void dumpMap(const Options& opt, const sp::MapCase& mc) {
  sitenav::saveRosMap(*mc.map, opt.dump_maps + "/" + mc.id + ".yaml");
  std::ofstream q(opt.dump_maps + "/" + mc.id + "_queries.csv");
  q << "id,start_x,start_y,start_yaw,goal_x,goal_y,goal_yaw\n";
  for (const sp::Query& x : mc.queries)
    q << x.id << ',' << x.start.x << ',' << x.start.y << ',' << x.start.yaw << ',' << x.goal.x
      << ',' << x.goal.y << ',' << x.goal.yaw << '\n';
}

/// sitenav's per-site preparation (region growing, block map, the planner's own footprint
/// checker) happens once per map, like the OMPL checker's, and is logged apart as prep_ms.
struct SitenavSide {
  std::string name;
  double budget_s;
  std::optional<sitenav::Planner> planner;
  double prep_ms = 0.0;
};

std::vector<SitenavSide> prepareSitenav(const sp::ProblemSet& set, const Options& opt,
                                        const GridMap& map) {
  std::vector<SitenavSide> sitenavs;
  if (!opt.planners.count("sitenav")) return sitenavs;
  std::vector<sp::ProblemSet::SitenavVariant> all = {
      {"sitenav", set.sitenav_config, set.sitenav_traj}};
  all.insert(all.end(), set.sitenav_variants.begin(), set.sitenav_variants.end());
  for (const auto& v : all) {
    SitenavSide side{v.name, v.config.max_time_s, std::nullopt, 0.0};
    const auto t_prep = std::chrono::steady_clock::now();
    side.planner.emplace(std::make_shared<const sitenav::PlanningMap>(map, set.vehicle, v.config),
                         v.config, v.traj);
    side.prep_ms = msSince(t_prep);
    sitenavs.push_back(std::move(side));
  }
  return sitenavs;
}

void runSet(const sp::ProblemSet& set, const Options& opt, CsvLog& log) {
  std::size_t done = 0;
  const std::size_t total = set.queryCount();
  // --budget-queries limits RRT* and BIT* on the sites and the families (not on the parallel
  // moves and TPCAP cases, which run every budget on every problem).
  const bool limited = set.name != "parallel" && set.name != "tpcap";
  for (const sp::MapCase& mc : set.maps) {
    if (!opt.dump_maps.empty()) dumpMap(opt, mc);
    if (mc.queries.empty()) continue;
    const GridMap& map = *mc.map;
    const double spacing = std::min(0.05, map.resolution() / 2);
    const std::string family = mc.family.empty() ? set.name : mc.family;
    const auto t_prep = std::chrono::steady_clock::now();
    const sp::OmplHarness ompl(map, set.vehicle,
                               mc.ompl_check_step > 0 ? mc.ompl_check_step : set.ompl_check_step,
                               spacing);
    const double ompl_prep_ms = msSince(t_prep);
    const Judge judge(map, set.vehicle);
    const std::vector<SitenavSide> sitenavs = prepareSitenav(set, opt, map);
    for (const sp::Query& q : mc.queries) {
      ++done;
      std::fprintf(stderr, "[%s %zu/%zu] %s\n", set.name.c_str(), done, total, q.id.c_str());
      for (const SitenavSide& side : sitenavs) {
        const auto t0 = std::chrono::steady_clock::now();
        const sitenav::PlanResult res = side.planner->plan(q.start, q.goal);
        Row r;
        r.time_ms = r.solve_ms = msSince(t0);
        r.set = set.name;
        r.problem = q.id;
        r.planner = side.name;
        r.budget_s = side.budget_s;
        r.prep_ms = side.prep_ms;
        r.family = family;
        r.resolution_m = map.resolution();
        if (res.status != sitenav::PlanStatus::Ok) {
          r.status = sitenav::toString(res.status);
          r.note = res.message;
        } else {
          r.m = judge.measure(samplesOf(res.trajectory, spacing), q.goal);
          r.status = verdict(r.m, set.vehicle);
        }
        r.success = r.status == "ok";
        log.write(r);
      }
      for (const std::string planner : {"rrtconnect", "rrtstar", "bitstar"}) {
        if (!opt.planners.count(planner)) continue;
        const sp::OmplPlanner which = planner == "rrtconnect" ? sp::OmplPlanner::RRTConnect
                                      : planner == "rrtstar"  ? sp::OmplPlanner::RRTstar
                                                              : sp::OmplPlanner::BITstar;
        for (double budget : budgetsOf(opt, planner)) {
          if (which != sp::OmplPlanner::RRTConnect && limited) {
            const auto limit = opt.budget_queries.find(budget);
            if (limit != opt.budget_queries.end() && q.rank >= limit->second) continue;
          }
          const sp::OmplRun run = ompl.run(which, q.start, q.goal, budget);
          Row r;
          r.set = set.name;
          r.problem = q.id;
          r.planner = sp::toString(which);
          r.budget_s = budget;
          r.time_ms = run.time_ms;
          r.solve_ms = run.solve_ms;
          r.prep_ms = ompl_prep_ms;
          r.note = run.status;
          r.family = family;
          r.resolution_m = map.resolution();
          if (!run.exact) {
            r.status = "no_solution";
          } else {
            r.m = judge.measure(run.samples, q.goal);
            r.status = verdict(r.m, set.vehicle);
          }
          r.success = r.status == "ok";
          log.write(r);
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    opt = parseOptions(argc, argv);
  } catch (const InputError& e) {
    std::cerr << "peer_compare: " << e.what() << "\n";
    return 2;
  }
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    // One seed for the whole run: OMPL's RNGs are seeded once, before any planner exists.
    ompl::RNG::setSeed(opt.seed);
    if (opt.self_check) return selfCheck(opt) ? 0 : 1;
    if (opt.out.empty()) throw InputError("--out", "missing: where to write the CSV log");
    CsvLog log(opt.out);
    const auto t0 = std::chrono::steady_clock::now();
    if (opt.sets.count("sites")) runSet(sitesSet(opt), opt, log);
    if (opt.sets.count("parallel")) runSet(parallelSet(opt), opt, log);
    if (opt.sets.count("tpcap")) runSet(tpcapSet(opt), opt, log);
    if (opt.sets.count("indoor")) runSet(indoorSet(opt), opt, log);
    if (opt.sets.count("parking")) runSet(parkingSet(opt), opt, log);
    if (opt.sets.count("truck")) runSet(truckSet(opt), opt, log);
    if (opt.sets.count("thor_res")) runSet(thorResSet(opt), opt, log);
    std::fprintf(stderr, "peer_compare: done in %.1f s -> %s\n", msSince(t0) / 1000.0,
                 opt.out.c_str());
  } catch (const InputError& e) {
    std::cerr << "peer_compare: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "peer_compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
