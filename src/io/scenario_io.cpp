#include "sitenav/io/scenario_io.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "map_io_detail.hpp"
#include "yaml_fields.hpp"
#include "yaml_util.hpp"

namespace sitenav::io {

namespace {

namespace fs = std::filesystem;

using detail::Fields;

using pose_limits::kMaxCoordinate;
using pose_limits::kMaxYawDeg;

Pose2 readPose(const Fields& top, const char* key, const std::string& source) {
  if (!top.has(key)) top.fail(key, "missing (expected { x: .., y: .., yaw_deg: .. })");
  const Fields f(top.child(key), source, key, false);
  f.onlyKeys({"x", "y", "yaw_deg"});
  for (const char* k : {"x", "y", "yaw_deg"})
    if (!f.has(k)) f.fail(k, "missing");
  double x = 0.0, y = 0.0, yaw_deg = 0.0;
  f.range("x", x, -kMaxCoordinate, kMaxCoordinate);
  f.range("y", y, -kMaxCoordinate, kMaxCoordinate);
  f.range("yaw_deg", yaw_deg, -kMaxYawDeg, kMaxYawDeg);
  return Pose2{x, y, normalizeAngle(deg2rad(yaw_deg))};
}

GnssQuality readQuality(const Fields& f, const char* key, bool allow_none) {
  const std::string q = f.text(key);
  const auto quality = gnssQualityFromString(q);
  if (!quality || (!allow_none && *quality == GnssQuality::None))
    f.fail(key, std::string("expected rtk_fixed, rtk_float, single") + (allow_none ? " or none" : "") +
                    ", got " + detail::quote(q));
  return *quality;
}

/// `localization.gnss`: the receiver model (docs/LOCALIZATION.md "GNSS receiver").
void readGnss(const YAML::Node& node, const std::string& source, GnssReceiverConfig& g) {
  const Fields f(node, source, "localization.gnss", false);
  f.onlyKeys({"nominal", "rtk_fixed", "rtk_float", "single", "episodes", "float_rate_per_h",
              "float_mean_s", "outage_rate_per_h", "outage_mean_s"});
  g.enabled = true;
  if (f.has("nominal")) g.nominal = readQuality(f, "nominal", false);
  const std::pair<const char*, GnssQualityNoise*> qualities[] = {
      {"rtk_fixed", &g.rtk_fixed}, {"rtk_float", &g.rtk_float}, {"single", &g.single}};
  for (const auto& [key, noise] : qualities) {
    if (!f.has(key)) continue;
    GnssQualityNoise& n = *noise;
    const Fields q(f.child(key), source, std::string("localization.gnss.") + key, false);
    q.onlyKeys({"sigma_m", "correlation_time_s"});
    q.range("sigma_m", n.sigma_m, 0.0, 1000.0, true);
    q.range("correlation_time_s", n.correlation_time_s, 0.0, 1e6);
  }
  f.range("float_rate_per_h", g.float_rate_per_h, 0.0, 3600.0);
  f.range("float_mean_s", g.float_mean_s, 0.0, 1e6, true);
  f.range("outage_rate_per_h", g.outage_rate_per_h, 0.0, 3600.0);
  f.range("outage_mean_s", g.outage_mean_s, 0.0, 1e6, true);
  if (!f.has("episodes")) return;
  const YAML::Node list = f.child("episodes");
  if (!list.IsSequence()) f.fail("episodes", "expected a list of { t, duration_s, quality }");
  if (list.size() > 10000) f.fail("episodes", "at most 10000 episodes");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Fields e(list[i], source, "localization.gnss.episodes[" + std::to_string(i) + "]", false);
    e.onlyKeys({"t", "duration_s", "quality"});
    for (const char* k : {"t", "duration_s", "quality"})
      if (!e.has(k)) e.fail(k, "missing");
    GnssEpisode ep;
    e.range("t", ep.t, 0.0, 1e7);
    e.range("duration_s", ep.duration_s, 0.0, 1e7, true);
    ep.quality = readQuality(e, "quality", true);
    g.episodes.push_back(ep);
  }
}

void readLocalization(const YAML::Node& node, const std::string& source, SimulationConfig& sim) {
  const Fields f(node, source, "localization", false);
  f.onlyKeys({"mode", "gps_sigma_m", "gps_rate_hz", "gps_correlation_time_s", "imu_yaw_sigma_deg",
              "imu_rate_hz", "odometry_speed_sigma", "odometry_scale_error", "gyro_sigma",
              "gyro_bias", "odometry_rate_hz", "gnss", "ekf"});
  if (f.has("mode")) {
    const std::string m = f.text("mode");
    const auto mode = localizationModeFromString(m);
    if (!mode) f.fail("mode", "expected exact, simple or ekf, got " + detail::quote(m));
    sim.localization = *mode;
  }
  SensorConfig& s = sim.sensors;
  f.range("gps_sigma_m", s.gps_sigma_m, 0.0, 1000.0);
  f.range("gps_rate_hz", s.gps_rate_hz, 0.0, 1000.0, true);
  f.range("gps_correlation_time_s", s.gps_correlation_time_s, 0.0, 1e6);
  f.range("imu_yaw_sigma_deg", s.imu_yaw_sigma_deg, 0.0, 180.0);
  f.range("imu_rate_hz", s.imu_rate_hz, 0.0, 1000.0, true);
  f.range("odometry_speed_sigma", s.odometry_speed_sigma, 0.0, 10.0);
  f.range("odometry_scale_error", s.odometry_scale_error, -0.5, 0.5);
  f.range("gyro_sigma", s.gyro_sigma, 0.0, 1.0);
  f.range("gyro_bias", s.gyro_bias, -0.5, 0.5);
  f.range("odometry_rate_hz", s.odometry_rate_hz, 0.0, 1000.0, true);
  if (f.has("gnss")) {
    if (f.has("gps_sigma_m") || f.has("gps_correlation_time_s"))
      f.fail("gnss", "give the receiver model or gps_sigma_m / gps_correlation_time_s, not both");
    readGnss(f.child("gnss"), source, s.gnss);
  }
  std::string why;
  if (!validate(s, &why)) throw InputError(source, "localization: " + why);
  if (f.has("ekf")) {
    const Fields e(f.child("ekf"), source, "localization.ekf", false);
    e.onlyKeys({"gate_chi2", "yaw_gate_chi2", "gate_recovery_count", "estimate_gyro_bias",
                "position_random_walk", "position_random_walk_per_m", "yaw_random_walk",
                "yaw_random_walk_per_m", "estimate_gnss_bias", "gnss_white_share"});
    e.boolean("estimate_gnss_bias", sim.ekf.estimate_gnss_bias);
    e.range("gnss_white_share", sim.ekf.gnss_white_share, 0.0, 1.0, true);
    e.range("gate_chi2", sim.ekf.gate_chi2, 0.0, 1e6, true);
    e.range("yaw_gate_chi2", sim.ekf.yaw_gate_chi2, 0.0, 1e6, true);
    e.integer("gate_recovery_count", sim.ekf.gate_recovery_count, 0, 1'000'000);
    e.boolean("estimate_gyro_bias", sim.ekf.estimate_gyro_bias);
    e.range("position_random_walk", sim.ekf.position_random_walk, 0.0, 100.0);
    e.range("position_random_walk_per_m", sim.ekf.position_random_walk_per_m, 0.0, 100.0);
    e.range("yaw_random_walk", sim.ekf.yaw_random_walk, 0.0, 10.0);
    e.range("yaw_random_walk_per_m", sim.ekf.yaw_random_walk_per_m, 0.0, 10.0);
  }
}

/// At most this many simulation steps per run (max_time_s / dt_s): bounds time and the trace.
constexpr double kMaxSteps = 1e7;

void readSimulation(const YAML::Node& node, const std::string& source, SimulationConfig& sim) {
  const Fields f(node, source, "simulation", false);
  f.onlyKeys({"dt_s", "max_time_s", "seed"});
  f.range("dt_s", sim.dt, 1e-4, 0.1);
  f.range("max_time_s", sim.max_time, 0.0, 1e5, true);
  f.unsignedInteger("seed", sim.seed);
  if (sim.max_time / sim.dt > kMaxSteps)
    f.fail("max_time_s", "max_time_s / dt_s must be at most 1e7 steps, got " +
                             std::to_string(static_cast<long long>(sim.max_time / sim.dt)));
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute() || base_dir.empty()) return path.string();
  return (fs::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

ControllerConfig readControllerConfig(const YAML::Node& node, const std::string& source,
                                      ControllerConfig c) {
  const Fields f(node, source, "controller", false);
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
              "max_corrections",
              "correction_distance",
              "correction_max_sigma_share",
              "uncertainty_k",
              "uncertainty_clearance_m",
              "uncertainty_wait_max_s",
              "uncertainty_horizon",
              "uncertainty_start_hold_s",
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
  f.range("look_ahead_base", c.look_ahead_base, 0.0, 100.0);
  f.range("look_ahead_speed", c.look_ahead_speed, 0.0, 100.0);
  f.range("kp1", c.kp1, 0.0, 100.0);
  f.range("kp2", c.kp2, 0.0, 100.0);
  f.range("ki", c.ki, 0.0, 100.0);
  f.range("kd", c.kd, 0.0, 100.0);
  f.range("integral_window", c.integral_window, 0.0, 100.0);
  f.range("min_speed", c.min_speed, 0.0, 10.0, true);
  f.range("curvature_feedforward", c.curvature_feedforward, 0.0, 10.0);
  f.range("feedforward_preview_time", c.feedforward_preview_time, 0.0, 10.0);
  f.boolean("curvature_compensation", c.curvature_compensation);
  f.integer("error_filter_samples", c.error_filter_samples, 1, 1000);
  f.integer("steering_filter_samples", c.steering_filter_samples, 1, 1000);
  f.range("rate_hz", c.rate_hz, 1.0, 1000.0);
  f.range("closest_point_window", c.closest_point_window, 0.0, 1000.0, true);
  f.range("cruise_speed_forward", c.cruise_speed_forward, 0.0, 30.0, true);
  f.range("cruise_speed_backward", c.cruise_speed_backward, 0.0, 30.0, true);
  f.range("acceleration", c.acceleration, 0.0, 20.0, true);
  f.range("deceleration", c.deceleration, 0.0, 20.0, true);
  f.range("max_lateral_acceleration", c.max_lateral_acceleration, 0.0, 20.0, true);
  f.range("curvature_preview", c.curvature_preview, 0.0, 100.0);
  f.range("steering_rate_share", c.steering_rate_share, 0.0, 1.0);
  f.range("profile_spacing", c.profile_spacing, 0.01, 10.0);
  f.range("creep_speed", c.creep_speed, 0.0, 10.0, true);
  f.range("creep_distance", c.creep_distance, 0.0, 100.0);
  f.range("standstill_speed", c.standstill_speed, 0.0, 1.0, true);
  f.range("stop_margin", c.stop_margin, 0.0, 100.0);
  f.range("segment_start_hold", c.segment_start_hold, 0.0, 60.0);
  f.range("goal_position_tolerance", c.goal_position_tolerance, 0.0, 100.0, true);
  f.range("goal_heading_tolerance_deg", c.goal_heading_tolerance_deg, 0.0, 180.0, true);
  f.integer("max_corrections", c.max_corrections, 0, 100);
  f.range("correction_distance", c.correction_distance, 0.0, 1000.0);
  f.range("correction_max_sigma_share", c.correction_max_sigma_share, 0.0, 100.0);
  f.range("uncertainty_k", c.uncertainty_k, 0.0, 100.0);
  f.range("uncertainty_clearance_m", c.uncertainty_clearance_m, 0.0, 100.0);
  f.range("uncertainty_wait_max_s", c.uncertainty_wait_max_s, 0.0, 86400.0);
  f.range("uncertainty_horizon", c.uncertainty_horizon, 0.0, 1000.0);
  f.range("uncertainty_start_hold_s", c.uncertainty_start_hold_s, 0.0, 86400.0);
  f.boolean("settle", c.settle);
  f.range("settle_distance", c.settle_distance, 0.0, 1000.0);
  f.range("settle_sigma", c.settle_sigma, 0.0, 100.0, true);
  f.range("settle_max_sigma", c.settle_max_sigma, 0.0, 1000.0, true);
  f.range("settle_max_time", c.settle_max_time, 0.0, 3600.0);
  f.range("settle_check_time", c.settle_check_time, 0.0, 3600.0, true);
  f.range("settle_approach_speed", c.settle_approach_speed, 0.0, 10.0, true);
  f.integer("speed_filter_samples", c.speed_filter_samples, 1, 1000);
  f.range("max_lateral_error", c.max_lateral_error, 0.0, 1000.0, true);
  f.range("lateral_abort_sigmas", c.lateral_abort_sigmas, 0.0, 100.0);
  f.range("no_progress_time", c.no_progress_time, 0.0, 3600.0, true);
  f.range("localization_timeout", c.localization_timeout, 0.0, 3600.0, true);
  return c;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir) {
  const YAML::Node root = detail::loadYaml(yaml_text, source);
  if (!root || root.IsNull()) throw InputError(source, "empty scenario file");
  Scenario sc;
  sc.source = source;
  try {
    const Fields top(root, source, "", false);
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
    applyVehicleMargins(sc.vehicle, sc.planner, sc.trajectory);  // `planner:` may override
    if (top.has("planner"))
      readPlannerConfig(top.child("planner"), source, sc.planner, &sc.trajectory, "planner");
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
  const std::string text = readFileBytes(path, file_limits::kSettings);
  const fs::path parent = fs::path(path).parent_path();
  return parseScenario(text, path, parent.empty() ? std::string(".") : parent.string());
}

double uncertaintyClearance(const Scenario& sc) {
  const ControllerConfig& c = sc.controller;
  if (sc.simulation.localization == LocalizationMode::Exact || !(c.uncertainty_k > 0.0)) return 0.0;
  const SensorConfig& s = sc.simulation.sensors;
  const GnssQualityNoise n = s.gnssNoise(s.gnss.enabled ? s.gnss.nominal : GnssQuality::Single);
  // A correlated error does not average away; white fixes do, over the hold at the segment
  // start (ControllerConfig::uncertainty_start_hold_s): sigma / sqrt(the fixes of that hold).
  const double fixes = std::max(1.0, s.gps_rate_hz * c.uncertainty_start_hold_s);
  const double sigma = n.correlation_time_s > 0.0 ? n.sigma_m : n.sigma_m / std::sqrt(fixes);
  const VehicleParams& v = sc.vehicle;
  const double r = std::hypot(std::max(v.length_front, v.length_rear), 0.5 * v.width);
  return c.uncertainty_k * (sigma + r * deg2rad(s.imu_yaw_sigma_deg)) + c.uncertainty_clearance_m;
}

PreparedScenario prepareScenario(const Scenario& sc) {
  GridMap map;
  try {
    map = loadMap(sc.map_path);
  } catch (const InputError& e) {
    // Name the scenario and its key: the map path came from there.
    throw InputError(sc.source, std::string("map: ") + e.what());
  }
  return prepareScenario(sc, std::move(map));
}

PreparedScenario prepareScenario(const Scenario& sc, GridMap map) {
  PreparedScenario out;
  try {
    out.planning_map = std::make_shared<const PlanningMap>(std::move(map), sc.vehicle, sc.planner);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.source, std::string("planner: ") + e.what());
  }
  const double wide = uncertaintyClearance(sc);
  if (wide > sc.trajectory.required_clearance_m) {
    // The planner uses the uncertainty too: first a route whose footprint keeps the clearance
    // the follower will need (k sigma of a correlated receiver error does not average away), on
    // a map grown by it; the ordinary route when there is none (the follower then waits where
    // it does not fit, or stops uncertain).
    PlannerConfig pc = sc.planner;
    pc.safety_margin = std::max(pc.safety_margin, wide);
    TrajectoryConfig tc = sc.trajectory;
    tc.required_clearance_m = wide;
    try {
      auto wide_map = std::make_shared<const PlanningMap>(out.planning_map->original(), sc.vehicle, pc);
      PlanResult r = Planner(wide_map, pc, tc).plan(sc.start, sc.goal);
      if (r) out.plan = std::move(r);
    } catch (const std::invalid_argument&) {
      // A growth the planner refuses (too large for the map): keep the ordinary route.
    }
    out.uncertainty_clearance_m = wide;
  }
  if (!out.plan) out.plan = Planner(out.planning_map, sc.planner, sc.trajectory).plan(sc.start, sc.goal);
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
