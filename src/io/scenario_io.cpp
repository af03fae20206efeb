#include "sitenav/io/scenario_io.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"

namespace sitenav::io {

namespace {

namespace fs = std::filesystem;

/// Reads typed values from one YAML mapping, naming `source` and `prefix.key` in every error.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) fail(prefix_.empty() ? "top level" : prefix_, "expected a mapping of keys");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(source_, key + ": " + what);
  }
  std::string name(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  /// Refuses any key not in `allowed`.
  void onlyKeys(std::initializer_list<const char*> allowed) const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(name(k), "unknown key (expected one of: " + list + ")");
      }
    }
  }
  bool has(const char* key) const { return static_cast<bool>(node_[key]); }
  YAML::Node child(const char* key) const { return node_[key]; }

  double number(const char* key) const {
    const YAML::Node v = node_[key];
    if (!v.IsScalar()) fail(name(key), "expected a number");
    double d = 0.0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(name(key), "expected a number, got '" + v.Scalar() + "'");
    }
    if (!std::isfinite(d)) fail(name(key), "must be finite");
    return d;
  }
  /// Optional number with a range check; leaves `out` alone when the key is absent.
  void number(const char* key, double& out, const std::function<bool(double)>& ok,
              const char* rule) const {
    if (!has(key)) return;
    const double d = number(key);
    if (!ok(d)) fail(name(key), std::string("must be ") + rule + ", got " + node_[key].Scalar());
    out = d;
  }
  void positive(const char* key, double& out) const {
    number(
        key, out, [](double d) { return d > 0; }, "> 0");
  }
  void nonNegative(const char* key, double& out) const {
    number(
        key, out, [](double d) { return d >= 0; }, ">= 0");
  }
  void integer(const char* key, int& out, int lo, int hi) const {
    if (!has(key)) return;
    const double d = number(key);
    if (d != std::floor(d) || d < lo || d > hi)
      fail(name(key), "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                          "], got " + node_[key].Scalar());
    out = static_cast<int>(d);
  }
  void boolean(const char* key, bool& out) const {
    if (!has(key)) return;
    const YAML::Node v = node_[key];
    try {
      if (!v.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
      out = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(name(key), "expected true or false");
    }
  }
  std::string text(const char* key) const {
    const YAML::Node v = node_[key];
    if (!v || !v.IsScalar() || v.Scalar().empty()) fail(name(key), "expected a non-empty string");
    return v.Scalar();
  }

 private:
  YAML::Node node_;
  std::string source_;
  std::string prefix_;
};

Pose2 readPose(const Fields& top, const char* key, const std::string& source) {
  if (!top.has(key)) top.fail(key, "missing (expected { x: .., y: .., yaw_deg: .. })");
  const Fields f(top.child(key), source, key);
  f.onlyKeys({"x", "y", "yaw_deg"});
  for (const char* k : {"x", "y", "yaw_deg"})
    if (!f.has(k)) f.fail(f.name(k), "missing");
  return Pose2{f.number("x"), f.number("y"), normalizeAngle(deg2rad(f.number("yaw_deg")))};
}

void readLocalization(const YAML::Node& node, const std::string& source, SimulationConfig& sim) {
  const Fields f(node, source, "localization");
  f.onlyKeys({"mode", "gps_sigma_m", "gps_rate_hz", "gps_correlation_time_s", "imu_yaw_sigma_deg",
              "imu_rate_hz", "odometry_speed_sigma", "odometry_scale_error", "gyro_sigma",
              "gyro_bias", "odometry_rate_hz", "ekf"});
  if (f.has("mode")) {
    const std::string m = f.text("mode");
    const auto mode = localizationModeFromString(m);
    if (!mode) f.fail("localization.mode", "expected exact, simple or ekf, got '" + m + "'");
    sim.localization = *mode;
  }
  SensorConfig& s = sim.sensors;
  f.nonNegative("gps_sigma_m", s.gps_sigma_m);
  f.positive("gps_rate_hz", s.gps_rate_hz);
  f.nonNegative("gps_correlation_time_s", s.gps_correlation_time_s);
  f.nonNegative("imu_yaw_sigma_deg", s.imu_yaw_sigma_deg);
  f.positive("imu_rate_hz", s.imu_rate_hz);
  f.nonNegative("odometry_speed_sigma", s.odometry_speed_sigma);
  f.number(
      "odometry_scale_error", s.odometry_scale_error, [](double d) { return d > -1 && d < 1; },
      "in (-1, 1)");
  f.nonNegative("gyro_sigma", s.gyro_sigma);
  f.number(
      "gyro_bias", s.gyro_bias, [](double d) { return std::abs(d) < 1; }, "in (-1, 1) rad/s");
  f.positive("odometry_rate_hz", s.odometry_rate_hz);
  std::string why;
  if (!validate(s, &why)) f.fail("localization", why);
  if (f.has("ekf")) {
    const Fields e(f.child("ekf"), source, "localization.ekf");
    e.onlyKeys({"gate_chi2", "yaw_gate_chi2", "gate_recovery_count", "estimate_gyro_bias",
                "position_random_walk", "position_random_walk_per_m", "yaw_random_walk",
                "yaw_random_walk_per_m"});
    e.positive("gate_chi2", sim.ekf.gate_chi2);
    e.positive("yaw_gate_chi2", sim.ekf.yaw_gate_chi2);
    e.integer("gate_recovery_count", sim.ekf.gate_recovery_count, 0, 1'000'000);
    e.boolean("estimate_gyro_bias", sim.ekf.estimate_gyro_bias);
    e.nonNegative("position_random_walk", sim.ekf.position_random_walk);
    e.nonNegative("position_random_walk_per_m", sim.ekf.position_random_walk_per_m);
    e.nonNegative("yaw_random_walk", sim.ekf.yaw_random_walk);
    e.nonNegative("yaw_random_walk_per_m", sim.ekf.yaw_random_walk_per_m);
  }
}

void readSimulation(const YAML::Node& node, const std::string& source, SimulationConfig& sim) {
  const Fields f(node, source, "simulation");
  f.onlyKeys({"dt_s", "max_time_s", "seed"});
  f.number(
      "dt_s", sim.dt, [](double d) { return d > 0 && d <= 0.1; }, "in (0, 0.1]");
  f.number(
      "max_time_s", sim.max_time, [](double d) { return d > 0 && d <= 1e6; }, "in (0, 1e6]");
  if (f.has("seed")) {
    const YAML::Node v = f.child("seed");
    try {
      if (!v.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
      sim.seed = v.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      f.fail("simulation.seed", "expected a non-negative integer");
    }
  }
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute() || base_dir.empty()) return path.string();
  return (fs::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

ControllerConfig readControllerConfig(const YAML::Node& node, const std::string& source,
                                      ControllerConfig c) {
  const Fields f(node, source, "controller");
  f.onlyKeys({"look_ahead_base",
              "look_ahead_speed",
              "kp1",
              "kp2",
              "ki",
              "kd",
              "integral_window",
              "min_speed",
              "curvature_feedforward",
              "feedforward_preview_time",
              "curvature_compensation",
              "error_filter_samples",
              "steering_filter_samples",
              "rate_hz",
              "closest_point_window",
              "cruise_speed_forward",
              "cruise_speed_backward",
              "acceleration",
              "deceleration",
              "max_lateral_acceleration",
              "curvature_preview",
              "steering_rate_share",
              "profile_spacing",
              "creep_speed",
              "creep_distance",
              "standstill_speed",
              "stop_margin",
              "segment_start_hold",
              "goal_position_tolerance",
              "goal_heading_tolerance_deg",
              "settle",
              "settle_distance",
              "settle_sigma",
              "settle_max_sigma",
              "settle_max_time",
              "settle_check_time",
              "settle_approach_speed",
              "speed_filter_samples",
              "max_lateral_error",
              "lateral_abort_sigmas",
              "no_progress_time",
              "localization_timeout"});
  f.nonNegative("look_ahead_base", c.look_ahead_base);
  f.nonNegative("look_ahead_speed", c.look_ahead_speed);
  f.nonNegative("kp1", c.kp1);
  f.nonNegative("kp2", c.kp2);
  f.nonNegative("ki", c.ki);
  f.nonNegative("kd", c.kd);
  f.nonNegative("integral_window", c.integral_window);
  f.positive("min_speed", c.min_speed);
  f.nonNegative("curvature_feedforward", c.curvature_feedforward);
  f.nonNegative("feedforward_preview_time", c.feedforward_preview_time);
  f.boolean("curvature_compensation", c.curvature_compensation);
  f.integer("error_filter_samples", c.error_filter_samples, 1, 1000);
  f.integer("steering_filter_samples", c.steering_filter_samples, 1, 1000);
  f.number(
      "rate_hz", c.rate_hz, [](double d) { return d >= 1 && d <= 1000; }, "in [1, 1000]");
  f.positive("closest_point_window", c.closest_point_window);
  f.positive("cruise_speed_forward", c.cruise_speed_forward);
  f.positive("cruise_speed_backward", c.cruise_speed_backward);
  f.positive("acceleration", c.acceleration);
  f.positive("deceleration", c.deceleration);
  f.positive("max_lateral_acceleration", c.max_lateral_acceleration);
  f.nonNegative("curvature_preview", c.curvature_preview);
  f.number("steering_rate_share", c.steering_rate_share, [](double x) { return x >= 0.0 && x <= 1.0; },
           "in [0, 1]");
  f.number(
      "profile_spacing", c.profile_spacing, [](double d) { return d >= 0.01 && d <= 10; },
      "in [0.01, 10]");
  f.positive("creep_speed", c.creep_speed);
  f.nonNegative("creep_distance", c.creep_distance);
  f.positive("standstill_speed", c.standstill_speed);
  f.nonNegative("stop_margin", c.stop_margin);
  f.nonNegative("segment_start_hold", c.segment_start_hold);
  f.positive("goal_position_tolerance", c.goal_position_tolerance);
  f.positive("goal_heading_tolerance_deg", c.goal_heading_tolerance_deg);
  f.boolean("settle", c.settle);
  f.nonNegative("settle_distance", c.settle_distance);
  f.positive("settle_sigma", c.settle_sigma);
  f.positive("settle_max_sigma", c.settle_max_sigma);
  f.nonNegative("settle_max_time", c.settle_max_time);
  f.positive("settle_check_time", c.settle_check_time);
  f.positive("settle_approach_speed", c.settle_approach_speed);
  f.integer("speed_filter_samples", c.speed_filter_samples, 1, 1000);
  f.positive("max_lateral_error", c.max_lateral_error);
  f.nonNegative("lateral_abort_sigmas", c.lateral_abort_sigmas);
  f.positive("no_progress_time", c.no_progress_time);
  f.positive("localization_timeout", c.localization_timeout);
  return c;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, std::string("not valid YAML: ") + e.what());
  }
  if (!root || root.IsNull()) throw InputError(source, "empty scenario file");
  Scenario sc;
  sc.source = source;
  try {
    const Fields top(root, source, "");
    top.onlyKeys({"map", "start", "goal", "vehicle", "planner", "controller", "localization",
                  "simulation", "name", "description"});
    if (!top.has("map"))
      top.fail("map", "missing (path of the site map, relative to the scenario)");
    sc.map_path = resolve(base_dir, top.text("map"));
    sc.start = readPose(top, "start", source);
    sc.goal = readPose(top, "goal", source);
    if (top.has("vehicle")) {
      sc.vehicle_path = resolve(base_dir, top.text("vehicle"));
      sc.vehicle = loadVehicleFile(sc.vehicle_path);  // io/config_io.hpp (one reader, no drift)
    }
    if (top.has("planner"))
      readPlannerConfig(top.child("planner"), source, sc.planner, &sc.trajectory);
    if (top.has("controller"))
      sc.controller = readControllerConfig(top.child("controller"), source);
    if (top.has("localization")) readLocalization(top.child("localization"), source, sc.simulation);
    if (top.has("simulation")) readSimulation(top.child("simulation"), source, sc.simulation);
  } catch (const YAML::Exception& e) {
    throw InputError(source, std::string("malformed scenario: ") + e.what());
  }
  return sc;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "read failed");
  const fs::path parent = fs::path(path).parent_path();
  return parseScenario(ss.str(), path, parent.empty() ? std::string(".") : parent.string());
}

PreparedScenario prepareScenario(const Scenario& sc) {
  PreparedScenario out;
  GridMap map = loadMap(sc.map_path);
  try {
    out.planning_map = std::make_shared<const PlanningMap>(std::move(map), sc.vehicle, sc.planner);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.source, std::string("planner: ") + e.what());
  }
  const Planner planner(out.planning_map, sc.planner, sc.trajectory);
  out.plan = planner.plan(sc.start, sc.goal);
  SimulationProblem& p = out.problem;
  p.checker = std::make_shared<const FootprintChecker>(out.planning_map->original(), sc.vehicle);
  p.trajectory = out.plan.trajectory;
  p.start = sc.start;
  p.goal = sc.goal;
  p.vehicle = sc.vehicle;
  p.controller = sc.controller;
  p.planning_time_ms = out.plan.stats.planning_time_ms;
  return out;
}

}  // namespace sitenav::io
