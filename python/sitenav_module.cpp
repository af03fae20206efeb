// The Python module `sitenav`: maps, the planner and the simulator over the library and its io
// layer. Files and dicts are read by the same parsers as the CLI's (a dict is handed over as
// JSON text, which is YAML), results are written by the same writers (plan.json, result.json),
// so the module and the CLI cannot drift apart. Bad input raises ValueError with the CLI's
// message; the GIL is released while planning and simulating.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/monte_carlo_json.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/io/plan_json.hpp"
#include "sitenav/io/result_json.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/io/scenario_run.hpp"
#include "sitenav/planning/planner.hpp"

namespace py = pybind11;
using namespace sitenav;

namespace {

/// nlohmann JSON -> Python objects, through the json module (exact, and no second converter).
py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// A str or os.PathLike (pathlib.Path) as a file name; nullopt for anything else.
std::optional<std::string> pathOf(const py::object& o) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__"))
    return py::module_::import("os").attr("fspath")(o).cast<std::string>();
  return std::nullopt;
}

/// A file name argument. \throws InputError naming `what` when `o` is no str or path.
std::string pathArg(const char* what, const py::object& o) {
  if (auto p = pathOf(o)) return *p;
  throw InputError(what, "must be a file name (str or os.PathLike)");
}

/// A dict of file keys as the text the file parsers read (JSON is YAML).
std::string dictText(const py::dict& d) {
  return py::module_::import("json").attr("dumps")(d).cast<std::string>();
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

GridMap gridFromArray(const py::array& occupied, double resolution,
                      std::pair<double, double> origin) {
  const py::array_t<bool, py::array::c_style | py::array::forcecast> a(occupied);
  if (a.ndim() != 2)
    throw InputError("GridMap.from_array", "occupied must be a 2-D array [row, col]");
  const MapLoadOptions limits;
  const auto rows = static_cast<std::size_t>(a.shape(0)),
             cols = static_cast<std::size_t>(a.shape(1));
  if (rows == 0 || cols == 0) throw InputError("GridMap.from_array", "occupied is empty");
  if (rows > limits.max_side || cols > limits.max_side || rows * cols > limits.max_cells)
    throw InputError("GridMap.from_array",
                     "the map is too large (at most " + std::to_string(limits.max_side) +
                         " cells a side and " + std::to_string(limits.max_cells) + " cells)");
  if (!(resolution >= map_limits::kMinResolution && resolution <= map_limits::kMaxResolution))
    throw InputError("GridMap.from_array",
                     "resolution must be in [0.001, 100] m, got " + std::to_string(resolution));
  for (double o : {origin.first, origin.second})
    if (!(std::abs(o) <= map_limits::kMaxOriginAbs))
      throw InputError("GridMap.from_array", "origin must be finite with |x|, |y| <= 1e7 m");
  GridMap m(static_cast<int>(cols), static_cast<int>(rows), resolution,
            Vec2(origin.first, origin.second));
  auto v = a.unchecked<2>();
  for (std::size_t r = 0; r < rows; ++r)  // row 0 = bottom, as the grid's own rows
    for (std::size_t c = 0; c < cols; ++c) m.set(static_cast<int>(c), static_cast<int>(r), v(r, c));
  return m;
}

py::array_t<bool> gridToArray(const GridMap& m) {
  py::array_t<bool> a({static_cast<std::size_t>(m.height()), static_cast<std::size_t>(m.width())});
  auto v = a.mutable_unchecked<2>();
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i) v(j, i) = m.occupied(i, j);
  return a;
}

Pose2 poseArg(const char* name, const std::vector<double>& p) {
  if (p.size() != 3) throw InputError(name, "expected (x, y, yaw_rad)");
  for (std::size_t i = 0; i < 2; ++i)
    if (!(std::abs(p[i]) <= pose_limits::kMaxCoordinate))
      throw InputError(name,
                       std::string(i == 0 ? "x" : "y") + " must be finite with |value| <= 1e7 m");
  if (!(std::abs(p[2]) <= deg2rad(pose_limits::kMaxYawDeg)))
    throw InputError(name, "yaw must be finite radians in [-2 pi, 2 pi]");
  return {p[0], p[1], normalizeAngle(p[2])};
}

/// A planner on one site, set up as `sitenav plan` sets it up.
class PyPlanner {
 public:
  PyPlanner(const GridMap& map, const py::object& vehicle, const py::object& config) {
    if (auto path = pathOf(vehicle))
      vehicle_ = loadVehicleFile(*path);
    else if (py::isinstance<py::dict>(vehicle))
      vehicle_ = parseVehicleFile(dictText(vehicle), "vehicle");
    else if (!vehicle.is_none())
      throw InputError("vehicle", "must be None, a YAML file path or a dict");
    // Unset margins are the machine's (PlannerConfig, TrajectoryConfig); `config` may set them.
    if (auto path = pathOf(config))
      loadPlannerSettingsFile(*path, config_, trajectory_);
    else if (py::isinstance<py::dict>(config))
      parsePlannerSettings(dictText(config), "config", config_, trajectory_);
    else if (!config.is_none())
      throw InputError("config", "must be None, a YAML file path or a dict");
    try {  // the library's one way in, as `sitenav plan`
      planner_ = std::make_shared<const Planner>(map, vehicle_, config_, trajectory_);
    } catch (const std::invalid_argument& e) {
      throw InputError("config", e.what());
    }
    map_ = planner_->mapPtr();
  }

  PlanResult plan(const std::vector<double>& start, const std::vector<double>& goal,
                  std::optional<double> time_budget_s) {
    const Pose2 s = poseArg("start", start), g = poseArg("goal", goal);
    std::shared_ptr<const Planner> planner = planner_;
    if (time_budget_s) {
      if (!(*time_budget_s > 0.0 && *time_budget_s <= 3600.0))
        throw InputError("time_budget_s", "must be a number of seconds in (0, 3600]");
      if (*time_budget_s != planner->config().time_budget_s) {
        PlannerConfig c = config_;
        c.time_budget_s = *time_budget_s;
        planner = std::make_shared<const Planner>(map_, c, trajectory_);
      }
    }
    PlanResult r;
    {
      py::gil_scoped_release release;
      r = planner->plan(s, g);
    }
    if (r.status == PlanStatus::InvalidInput) throw InputError(toString(r.status), r.message);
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

py::dict simulateScenario(const py::object& scenario, long long runs, std::optional<long long> seed,
                          std::optional<long long> threads) {
  const std::string path = pathArg("scenario", scenario);
  if (runs < 1 || runs > 100'000) throw InputError("runs", "must be an integer in [1, 100000]");
  if (seed && *seed < 0) throw InputError("seed", "must be an integer >= 0");
  if (threads && (*threads < 0 || *threads > 256))
    throw InputError("threads", "must be an integer in [0, 256]");
  nlohmann::json j;
  SimResult one;
  {
    py::gil_scoped_release release;
    io::Scenario sc = io::loadScenario(path);
    if (seed) sc.simulation.seed = static_cast<std::uint64_t>(*seed);
    const io::PreparedScenario prepared = io::prepareScenario(sc);
    if (runs > 1 && prepared.plan) {
      MonteCarloConfig mc;
      mc.runs = static_cast<int>(runs);
      mc.seed = sc.simulation.seed;
      mc.threads = static_cast<int>(threads.value_or(0));
      j = io::monteCarloJson(io::driveScenarioRuns(sc, prepared, mc), mc.seed);
    } else {
      one = io::driveScenario(sc, prepared);
      j = io::resultJson(one, false);
    }
  }
  py::dict d = toPython(j).cast<py::dict>();
  if (!j.contains("runs")) {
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
  return d;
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

  py::class_<GridMap>(
      m, "GridMap",
      "A binary occupancy grid (occupied = True); cell (i, j) = (column, row from the bottom)")
      .def_static(
          "from_array", &gridFromArray, py::arg("occupied"), py::arg("resolution") = 1.0,
          py::arg("origin") = std::make_pair(0.0, 0.0),
          "A map from a bool array [row, col], row 0 = the bottom (south) row; resolution in "
          "metres per cell; origin = world position of the lower-left corner of cell (0, 0)")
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
      "load_map", [](const py::object& path) { return loadMap(pathArg("path", path)); },
      py::arg("path"),
      "Loads a ROS map_server .yaml, a MovingAI .map or an ASCII .grid, as the CLI does");

  py::class_<PlanResult>(m, "PlanResult", "The outcome of Planner.plan (the words of plan.json)")
      .def_property_readonly("status",
                             [](const PlanResult& r) { return std::string(toString(r.status)); })
      .def_property_readonly("reason",
                             [](const PlanResult& r) { return std::string(toString(r.reason)); })
      .def_property_readonly("message", [](const PlanResult& r) { return r.message; })
      .def_property_readonly("ok", [](const PlanResult& r) { return static_cast<bool>(r); })
      .def("__bool__", [](const PlanResult& r) { return static_cast<bool>(r); })
      .def_property_readonly(
          "stats", [](const PlanResult& r) { return toPython(planToJson(r).at("stats")); },
          "plan.json's stats as a dict")
      .def_property_readonly(
          "samples", &samplesArray,
          "numpy (N, 7): s [m], x [m], y [m], yaw [rad], curvature [1/m], direction "
          "(+1 forward, -1 backward), segment index; every <= 0.25 m")
      .def_property_readonly(
          "segments", &segmentsList,
          "per gear segment: {'direction', 'waypoints' numpy (K, 3) x, y, yaw_rad, 'length_m'}")
      .def(
          "to_json", [](const PlanResult& r) { return planJsonText(r); },
          "The plan.json text, as sitenav plan -o writes it")
      .def("__repr__", [](const PlanResult& r) {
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

  m.def("simulate", &simulateScenario, py::arg("scenario"), py::arg("runs") = 1,
        py::arg("seed") = py::none(), py::arg("threads") = py::none(),
        "Plans and drives a scenario YAML as `sitenav simulate` does. Returns result.json as a "
        "dict; with "
        "runs == 1 its 'trace' is numpy (N, 6) t, x, y, yaw, v, steer and 'estimates' numpy (N, "
        "3); with "
        "runs > 1 the dict holds 'runs' and 'summary' (a failed plan gives the single no_path "
        "result)");
}
