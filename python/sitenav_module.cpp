// The Python module `sitenav`: maps, the planner and the simulator over the library and its io
// layer. Files and dicts are read by the same parsers as the CLI's (a dict is handed over as
// JSON text, which is YAML), results are written by the same writers (plan.json, result.json),
// so the module and the CLI cannot drift apart. Bad input raises ValueError with the CLI's
// message; arguments of the wrong type raise TypeError naming them (py_args.hpp); the GIL is
// released while planning and simulating.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "py_args.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/foxglove_log.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/monte_carlo_json.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/io/plan_json.hpp"
#include "sitenav/io/result_json.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/simulation/run_setup.hpp"

namespace py = pybind11;
using namespace sitenav;
using py_args::integerArg;
using py_args::numberArg;
using py_args::pathArg;
using py_args::pathOf;
using py_args::poseArg;

namespace {

/// nlohmann JSON -> Python objects, through the json module (exact, and no second converter).
py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// A dict (or list) of file keys as the text the file parsers read (JSON is YAML): numbers stay
/// plain, strings quoted (so '2.0' is no number). \throws InputError naming `what` for NaN or an
/// infinity, py::type_error for a value JSON cannot hold.
std::string dictText(const py::handle& d, const std::string& what = "settings") {
  try {
    return py::module_::import("json")
        .attr("dumps")(d, py::arg("allow_nan") = false)
        .cast<std::string>();
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_ValueError)) throw InputError(what, "holds NaN or an infinite number");
    throw py::type_error(what + ": " + std::string(py::str(e.value())));
  }
}

/// A float array of `rows` x `cols`, filled row-major by `fill(row, col)`.
template <class F>
py::array_t<double> table(std::size_t rows, std::size_t cols, F&& fill) {
  py::array_t<double> a({rows, cols});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) v(r, c) = fill(r, c);
  return a;
}

py::array_t<bool> gridToArray(const GridMap& m) {
  py::array_t<bool> a({static_cast<std::size_t>(m.height()), static_cast<std::size_t>(m.width())});
  auto v = a.mutable_unchecked<2>();
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i) v(j, i) = m.occupied(i, j);
  return a;
}

/// GridMap.save: ROS map_server YAML + PGM (.yaml, .yml) or the ASCII .grid.
void saveGridMap(const GridMap& map, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".yaml" || ext == ".yml") return saveRosMap(map, path);
  if (ext != ".grid")
    throw InputError(path, "GridMap.save writes a .yaml (ROS map_server, with a .pgm) or a .grid");
  std::ofstream out(path, std::ios::binary);
  out << toAsciiGrid(map);
  out.close();
  if (!out) throw InputError(path, "cannot write file");
}

/// The machine of a `vehicle` argument: None (Thor), a vehicle YAML path or a dict of its keys.
VehicleParams vehicleArg(const py::object& vehicle) {
  if (auto path = pathOf(vehicle)) return loadVehicleFile(*path);
  if (py::isinstance<py::dict>(vehicle))
    return parseVehicleFile(dictText(vehicle, "vehicle"), "vehicle");
  if (!vehicle.is_none()) throw InputError("vehicle", "must be None, a YAML file path or a dict");
  return {};
}

/// A plan with what its log needs: the site, the start and the target (PlanResult.to_mcap).
struct PyPlan : PlanResult {
  std::shared_ptr<const PlanningMap> site;
  Pose2 start, goal;
};

/// A planner on one site, set up as `sitenav plan` sets it up.
class PyPlanner {
 public:
  PyPlanner(const GridMap& map, const py::object& vehicle, const py::object& config) {
    vehicle_ = vehicleArg(vehicle);
    // Unset margins are the machine's (PlannerConfig, TrajectoryConfig); `config` may set them.
    if (auto path = pathOf(config))
      loadPlannerSettingsFile(*path, config_, trajectory_);
    else if (py::isinstance<py::dict>(config))
      parsePlannerSettings(dictText(config, "config"), "config", config_, trajectory_);
    else if (!config.is_none())
      throw InputError("config", "must be None, a YAML file path or a dict");
    try {  // the library's one way in, as `sitenav plan`; the site prepared without the GIL
      py::gil_scoped_release release;
      planner_ = std::make_shared<const Planner>(map, vehicle_, config_, trajectory_);
    } catch (const std::invalid_argument& e) {
      throw InputError("config", e.what());
    }
    map_ = planner_->mapPtr();
  }

  PyPlan plan(const py::object& start, const py::object& goal, const py::object& time_budget_s) {
    const Pose2 s = poseArg("start", start), g = poseArg("goal", goal);
    requireOnMap(map(), s.position(), "start");
    requireOnMap(map(), g.position(), "goal");
    std::shared_ptr<const Planner> planner = planner_;
    if (!time_budget_s.is_none()) {
      const double budget = numberArg("time_budget_s", time_budget_s);
      if (!(budget > 0.0 && budget <= 3600.0))
        throw InputError("time_budget_s", "must be a number of seconds in (0, 3600]");
      if (budget != planner->config().time_budget_s) {
        PlannerConfig c = config_;
        c.time_budget_s = budget;
        py::gil_scoped_release release;
        planner = std::make_shared<const Planner>(map_, c, trajectory_);
      }
    }
    PyPlan r;
    {
      py::gil_scoped_release release;  // the planner is shared: plans from several threads at once
      static_cast<PlanResult&>(r) = planner->plan(s, g);
    }
    if (r.status == PlanStatus::InvalidInput) throw InputError(toString(r.status), r.message);
    r.site = map_;
    r.start = s;
    r.goal = g;
    return r;
  }

  const VehicleParams& vehicle() const { return vehicle_; }
  const GridMap& map() const { return map_->original(); }

 private:
  VehicleParams vehicle_;
  PlannerConfig config_;
  TrajectoryConfig trajectory_;
  std::shared_ptr<const PlanningMap> map_;
  std::shared_ptr<const Planner> planner_;
};

py::array_t<double> samplesArray(const PlanResult& r) {
  const std::vector<TrajectorySample> s =
      r ? r.trajectory.sample(0.25) : std::vector<TrajectorySample>{};
  return table(s.size(), 7, [&](std::size_t i, std::size_t c) {
    const TrajectorySample& p = s[i];
    const double row[7] = {p.s,
                           p.pose.x,
                           p.pose.y,
                           p.pose.yaw,
                           p.curvature,
                           double(sign(p.direction)),
                           double(p.segment)};
    return row[c];
  });
}

py::list segmentsList(const PlanResult& r) {
  py::list out;
  const nlohmann::json j = planToJson(r);
  for (const auto& seg : j.at("segments")) {
    const auto& w = seg.at("waypoints");
    py::dict d;
    d["direction"] = seg.at("direction").get<std::string>();
    d["waypoints"] =
        table(w.size(), 3, [&](std::size_t i, std::size_t c) { return w[i][c].get<double>(); });
    d["length_m"] = seg.at("length_m").get<double>();
    out.append(d);
  }
  return out;
}

/// simulate()'s settings in parts: the scenario keys as Python objects (None: absent).
struct SimulateParts {
  py::object vehicle, planner, controller, localization, simulation, events, movers, perception,
      navigation;
};

/// The scenario of simulate(map, start, goal, ...): each part a dict (events, movers: lists) of
/// the scenario file's keys, read by the scenario file's reader (errors name the part and key).
io::Scenario scenarioOf(const Pose2& start, const Pose2& goal, const SimulateParts& parts) {
  py::dict doc;
  const std::pair<const char*, const py::object*> named[] = {{"planner", &parts.planner},
                                                             {"controller", &parts.controller},
                                                             {"localization", &parts.localization},
                                                             {"simulation", &parts.simulation},
                                                             {"events", &parts.events},
                                                             {"movers", &parts.movers},
                                                             {"perception", &parts.perception},
                                                             {"navigation", &parts.navigation}};
  for (const auto& [key, value] : named) {
    if (value->is_none()) continue;
    dictText(*value, key);  // NaN or a value JSON cannot hold: named by its part
    const bool list = std::string(key) == "events" || std::string(key) == "movers";
    if (list ? !py::isinstance<py::list>(*value) && !py::isinstance<py::tuple>(*value)
             : !py::isinstance<py::dict>(*value))
      throw py::type_error(std::string(key) + " must be " + (list ? "a list of dicts" : "a dict") +
                           " of the scenario's `" + key + ":` keys (docs/FORMATS.md), or None");
    doc[key] = *value;
  }
  io::Scenario sc =
      io::parseScenarioSettings(dictText(doc, "simulate"), "simulate", ".", start, goal);
  sc.vehicle = vehicleArg(parts.vehicle);
  return sc;
}

/// What a single run's log needs (SimulationResult.to_mcap).
struct RunLog {
  io::Scenario scenario;
  PreparedRun prepared;
  SimResult run;
};

/// result.json as a SimulationResult (a dict with to_mcap), the run's log attached when there
/// is one run.
py::object simulationResult(const nlohmann::json& j, std::shared_ptr<RunLog> log) {
  py::dict d = toPython(j).cast<py::dict>();
  if (log) {
    const SimResult& one = log->run;
    d["trace"] = table(one.trace.size(), 6, [&](std::size_t i, std::size_t c) {
      const TraceRow& t = one.trace[i];
      const double row[6] = {t.t, t.x, t.y, t.yaw, t.v, t.steer};
      return row[c];
    });
    d["estimates"] = table(one.estimates.size(), 3, [&](std::size_t i, std::size_t c) {
      const Pose2& p = one.estimates[i];
      return c == 0 ? p.x : c == 1 ? p.y : p.yaw;
    });
  }
  py::object result = py::module_::import("sitenav").attr("SimulationResult")(d);
  result.attr("_log") = log ? py::cast(std::move(log)) : py::none();
  return result;
}

/// Plans and drives `sc` (on `map` when given, else its map file), the GIL released: one run
/// with its trace as numpy arrays, or `runs` seeded runs and their summary.
py::object driveToPython(io::Scenario sc, std::optional<GridMap> map, long long runs,
                         std::optional<std::uint64_t> seed, int threads) {
  nlohmann::json j;
  std::shared_ptr<RunLog> log;
  {
    py::gil_scoped_release release;
    if (seed) sc.simulation.seed = *seed;
    PreparedRun prepared = map ? io::prepareScenario(sc, std::move(*map)) : io::prepareScenario(sc);
    if (runs > 1 && prepared.plan) {
      MonteCarloConfig mc;
      mc.runs = static_cast<int>(runs);
      mc.seed = sc.simulation.seed;
      mc.threads = threads;
      j = io::monteCarloJson(driveRuns(sc, prepared, mc), mc.seed);
    } else {
      SimResult one = driveRun(sc, prepared);
      j = io::resultJson(one, false);
      log = std::make_shared<RunLog>(RunLog{std::move(sc), std::move(prepared), std::move(one)});
    }
  }
  return simulationResult(j, std::move(log));
}

/// sitenav.simulate: a scenario file, or (map, start, goal, ...) from objects.
py::object simulateAny(const py::object& what, const py::object& start, const py::object& goal,
                       const SimulateParts& parts, const py::object& runs_arg,
                       const py::object& seed_arg, const py::object& threads_arg) {
  const long long runs = integerArg("runs", runs_arg, 1, 100'000);
  std::optional<std::uint64_t> seed;
  if (!seed_arg.is_none())
    seed = static_cast<std::uint64_t>(integerArg("seed", seed_arg, 0, INT64_MAX));
  const int threads =
      threads_arg.is_none() ? 0 : static_cast<int>(integerArg("threads", threads_arg, 0, 256));
  if (py::isinstance<GridMap>(what)) {
    if (start.is_none() || goal.is_none())
      throw py::type_error("simulate(map, start, goal, ...): start and goal are required");
    const Pose2 s = poseArg("start", start), g = poseArg("goal", goal);
    io::Scenario sc = scenarioOf(s, g, parts);
    return driveToPython(std::move(sc), what.cast<GridMap>(), runs, seed, threads);
  }
  if (!pathOf(what))
    throw py::type_error(
        "simulate: the first argument must be a sitenav.GridMap or a scenario "
        "file name (str or os.PathLike)");
  const py::object given[] = {start,
                              goal,
                              parts.vehicle,
                              parts.planner,
                              parts.controller,
                              parts.localization,
                              parts.simulation,
                              parts.events,
                              parts.movers,
                              parts.perception,
                              parts.navigation};
  for (const py::object& o : given)
    if (!o.is_none())
      throw py::type_error(
          "simulate(scenario_file): the settings are the file's; give a GridMap "
          "first to pass start, goal, vehicle, ... as objects");
  const std::string path = pathArg("scenario", what);  // Python: with the GIL
  io::Scenario sc;
  {
    py::gil_scoped_release release;
    sc = io::loadScenario(path);
  }
  return driveToPython(std::move(sc), std::nullopt, runs, seed, threads);
}

}  // namespace

namespace {

/// loadMap with the GIL released (reading and decoding a large map takes a while).
GridMap loadMapNoGil(const std::string& path) {
  py::gil_scoped_release release;
  return loadMap(path);
}

void bindMaps(py::module_& m) {
  py::class_<GridMap>(
      m, "GridMap",
      "A binary occupancy grid (occupied = True); cell (i, j) = (column, row from the bottom)")
      .def_static(
          "from_array", &py_args::gridFromArray, py::arg("occupied"), py::arg("resolution") = 1.0,
          py::arg("origin") = py::make_tuple(0.0, 0.0), py::kw_only(),
          py::arg("threshold") = py::none(),
          "A map from an array [row, col], row 0 = the bottom (south) row: bool (True = "
          "occupied) or uint8 of 0 and 1; any other real array (a float image) only with "
          "threshold=, occupied where value >= threshold (NaN refused). resolution in metres per "
          "cell; origin = world position of the lower-left corner of cell (0, 0). The array's "
          "size is checked before a cell is read (at most 200000 a side, 1e8 cells).")
      .def_static(
          "load", [](const py::object& path) { return loadMapNoGil(pathArg("path", path)); },
          py::arg("path"),
          "Loads a ROS map_server .yaml, a MovingAI .map or an ASCII .grid (as load_map)")
      .def(
          "save",
          [](const GridMap& g, const py::object& path) {
            const std::string file = pathArg("path", path);
            py::gil_scoped_release release;
            saveGridMap(g, file);
          },
          py::arg("path"),
          "Writes the map: a .yaml / .yml path as a ROS map_server YAML and a PGM beside it "
          "(same stem), a .grid path as the ASCII grid; GridMap.load of it returns this map")
      .def_property_readonly("width", &GridMap::width, "columns")
      .def_property_readonly("height", &GridMap::height, "rows")
      .def_property_readonly("resolution", &GridMap::resolution, "metres per cell")
      .def_property_readonly(
          "origin", [](const GridMap& g) { return std::make_pair(g.origin().x(), g.origin().y()); },
          "world position [m] of the lower-left corner of cell (0, 0)")
      .def("to_array", &gridToArray, "The occupancy as a bool array [row, col], row 0 = bottom")
      .def("__repr__", [](const GridMap& g) {
        return "<sitenav.GridMap " + std::to_string(g.width()) + " x " +
               std::to_string(g.height()) + " cells of " + std::to_string(g.resolution()) + " m>";
      });

  m.def(
      "load_map", [](const py::object& path) { return loadMapNoGil(pathArg("path", path)); },
      py::arg("path"),
      "Loads a ROS map_server .yaml, a MovingAI .map or an ASCII .grid, as the CLI does");
}

void bindPlanning(py::module_& m) {
  py::class_<PyPlan>(m, "PlanResult", "The outcome of Planner.plan (the words of plan.json)")
      .def_property_readonly("status",
                             [](const PyPlan& r) { return std::string(toString(r.status)); })
      .def_property_readonly("reason",
                             [](const PyPlan& r) { return std::string(toString(r.reason)); })
      .def_property_readonly("message", [](const PyPlan& r) { return r.message; })
      .def_property_readonly("ok", [](const PyPlan& r) { return static_cast<bool>(r); })
      .def("__bool__", [](const PyPlan& r) { return static_cast<bool>(r); })
      .def_property_readonly(
          "stats", [](const PyPlan& r) { return toPython(planToJson(r).at("stats")); },
          "plan.json's stats as a dict")
      .def_property_readonly(
          "samples", [](const PyPlan& r) { return samplesArray(r); },
          "numpy (N, 7): s [m], x [m], y [m], yaw [rad], curvature [1/m], direction "
          "(+1 forward, -1 backward), segment index; every <= 0.25 m")
      .def_property_readonly(
          "segments", [](const PyPlan& r) { return segmentsList(r); },
          "per gear segment: {'direction', 'waypoints' numpy (K, 3) x, y, yaw_rad, 'length_m'}")
      .def(
          "to_json", [](const PyPlan& r) { return planJsonText(r); },
          "The plan.json text, as sitenav plan -o writes it")
      .def(
          "to_mcap",
          [](const PyPlan& r, const py::object& path) {
            const std::string file = pathArg("path", path);
            py::gil_scoped_release release;
            io::writePlanMcap(file, *r.site, r, r.start, r.goal);
          },
          py::arg("path"),
          "Writes the plan as a Foxglove MCAP log, as sitenav plan --mcap (docs/FORMATS.md)")
      .def("__repr__", [](const PyPlan& r) {
        return "<sitenav.PlanResult " + std::string(toString(r.status)) + ", " +
               std::to_string(r.stats.length_m) + " m>";
      });

  py::class_<PyPlanner>(m, "Planner",
                        "The planner on one site: map, grown and block maps prepared once")
      .def(py::init<const GridMap&, const py::object&, const py::object&>(), py::arg("map"),
           py::arg("vehicle") = py::none(), py::arg("config") = py::none(),
           "vehicle: None (Thor), a vehicle YAML path or a dict of its keys; config: None "
           "(defaults), "
           "a planner YAML path or a dict of its keys (with an optional 'trajectory' dict)")
      .def("plan", &PyPlanner::plan, py::arg("start"), py::arg("goal"),
           py::arg("time_budget_s") = py::none(),
           "Plans from start to goal, each (x [m], y [m], yaw [rad]); time_budget_s: one deadline "
           "for the "
           "query (None: the config's, default 1 s)")
      .def_property_readonly("map", &PyPlanner::map, py::return_value_policy::copy);
}

void bindSimulation(py::module_& m) {
  py::class_<RunLog, std::shared_ptr<RunLog>>(m, "_RunLog", "A simulated run kept for its log")
      .def(
          "write",
          [](const RunLog& r, const py::object& path) {
            const std::string file = pathArg("path", path);
            py::gil_scoped_release release;
            io::writeRunMcap(file, r.scenario, r.prepared, r.run);
          },
          py::arg("path"));
  // result.json as a dict, with to_mcap(path) for a single run.
  py::dict scope;
  scope["__name__"] = "sitenav";
  py::exec(R"(
class SimulationResult(dict):
    """result.json as a dict ('trace' numpy (N, 6) t, x, y, yaw, v, steer; 'estimates' numpy
    (N, 3)); to_mcap(path) writes the run as a Foxglove MCAP log, as sitenav simulate --mcap."""

    def to_mcap(self, path):
        log = getattr(self, "_log", None)
        if log is None:
            raise ValueError("to_mcap: only a single run (runs == 1) has a log")
        log.write(path)
)",
           scope);
  m.attr("SimulationResult") = scope["SimulationResult"];
  m.def(
      "simulate",
      [](const py::object& what, const py::object& start, const py::object& goal,
         const py::object& vehicle, const py::object& planner, const py::object& controller,
         const py::object& localization, const py::object& simulation, const py::object& events,
         const py::object& movers, const py::object& perception, const py::object& navigation,
         const py::object& runs, const py::object& seed, const py::object& threads) {
        const SimulateParts parts{vehicle, planner, controller, localization, simulation,
                                  events,  movers,  perception, navigation};
        return simulateAny(what, start, goal, parts, runs, seed, threads);
      },
      py::arg("scenario_or_map"), py::arg("start") = py::none(), py::arg("goal") = py::none(),
      py::kw_only(), py::arg("vehicle") = py::none(), py::arg("planner") = py::none(),
      py::arg("controller") = py::none(), py::arg("localization") = py::none(),
      py::arg("simulation") = py::none(), py::arg("events") = py::none(),
      py::arg("movers") = py::none(), py::arg("perception") = py::none(),
      py::arg("navigation") = py::none(), py::arg("runs") = 1, py::arg("seed") = py::none(),
      py::arg("threads") = py::none(),
      "Plans and drives as `sitenav simulate` does: simulate('S.yaml') drives a scenario file; "
      "simulate(map, start, goal, vehicle=..., localization={...}, events=[...], movers=[...], "
      "seed=...) drives a GridMap from objects (poses (x, y, yaw_rad); each keyword the "
      "scenario file's key of that name, as a dict or list). Returns result.json as a dict; "
      "with runs == 1 its 'trace' is numpy (N, 6) t, x, y, yaw, v, steer and 'estimates' "
      "numpy (N, 3); with runs > 1 it holds 'runs' and 'summary'.");
}

}  // namespace

PYBIND11_MODULE(sitenav, m) {
  m.doc() = "sitenav: pose-to-pose planning and closed-loop simulation for a construction machine";
  m.attr("__version__") = SITENAV_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  bindMaps(m);
  bindPlanning(m);
  bindSimulation(m);
}
