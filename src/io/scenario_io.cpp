#include "sitenav/io/scenario_io.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "map_io_detail.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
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
  f.requireKeys({"x", "y", "yaw_deg"});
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
    f.fail(key, std::string("expected rtk_fixed, rtk_float, single") +
                    (allow_none ? " or none" : "") + ", got " + detail::quote(q));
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
    e.requireKeys({"t", "duration_s", "quality"});
    GnssEpisode ep;
    e.range("t", ep.t, 0.0, 1e7);
    e.range("duration_s", ep.duration_s, 0.0, 1e7, true);
    ep.quality = readQuality(e, "quality", true);
    g.episodes.push_back(ep);
  }
}

void readLocalization(const YAML::Node& node, const std::string& source, SimulationConfig& sim) {
  const Fields f(node, source, "localization", false);
  static const std::vector<detail::KeySpec<SensorConfig>> kSensorKeys{
      {"gps_sigma_m", &SensorConfig::gps_sigma_m, 0.0, 1000.0},
      {"gps_rate_hz", &SensorConfig::gps_rate_hz, 0.0, 1000.0, true},
      {"gps_correlation_time_s", &SensorConfig::gps_correlation_time_s, 0.0, 1e6},
      {"imu_yaw_sigma_deg", &SensorConfig::imu_yaw_sigma_deg, 0.0, 180.0},
      {"imu_rate_hz", &SensorConfig::imu_rate_hz, 0.0, 1000.0, true},
      {"odometry_speed_sigma", &SensorConfig::odometry_speed_sigma, 0.0, 10.0},
      {"odometry_scale_error", &SensorConfig::odometry_scale_error, -0.5, 0.5},
      {"gyro_sigma", &SensorConfig::gyro_sigma, 0.0, 1.0},
      {"gyro_bias", &SensorConfig::gyro_bias, -0.5, 0.5},
      {"odometry_rate_hz", &SensorConfig::odometry_rate_hz, 0.0, 1000.0, true},
  };
  SensorConfig& s = sim.sensors;
  detail::readKeys(f, kSensorKeys, s, {"mode", "gnss", "ekf"});
  if (f.has("mode")) {
    const std::string m = f.text("mode");
    const auto mode = localizationModeFromString(m);
    if (!mode) f.fail("mode", "expected exact, simple or ekf, got " + detail::quote(m));
    sim.localization = *mode;
  }
  if (f.has("gnss")) {
    if (f.has("gps_sigma_m") || f.has("gps_correlation_time_s"))
      f.fail("gnss", "give the receiver model or gps_sigma_m / gps_correlation_time_s, not both");
    readGnss(f.child("gnss"), source, s.gnss);
  }
  std::string why;
  if (!validate(s, &why)) throw InputError(source, "localization: " + why);
  if (f.has("ekf")) {
    static const std::vector<detail::KeySpec<EkfConfig>> kEkfKeys{
        {"gate_chi2", &EkfConfig::gate_chi2, 0.0, 1e6, true},
        {"yaw_gate_chi2", &EkfConfig::yaw_gate_chi2, 0.0, 1e6, true},
        {"gate_recovery_count", &EkfConfig::gate_recovery_count, 0, 1'000'000},
        {"estimate_gyro_bias", &EkfConfig::estimate_gyro_bias},
        {"position_random_walk", &EkfConfig::position_random_walk, 0.0, 100.0},
        {"position_random_walk_per_m", &EkfConfig::position_random_walk_per_m, 0.0, 100.0},
        {"yaw_random_walk", &EkfConfig::yaw_random_walk, 0.0, 10.0},
        {"yaw_random_walk_per_m", &EkfConfig::yaw_random_walk_per_m, 0.0, 10.0},
        {"estimate_gnss_bias", &EkfConfig::estimate_gnss_bias},
        {"gnss_white_share", &EkfConfig::gnss_white_share, 0.0, 1.0, true},
    };
    detail::readKeys(Fields(f.child("ekf"), source, "localization.ekf", false), kEkfKeys, sim.ekf);
  }
}

/// `events`: boxes that appear (add_box) and go (remove_box: the index of an add_box among all
/// add_box events, file order, from 0), in time order.
void readEvents(const YAML::Node& list, const std::string& source, SiteDynamics& d) {
  const Fields top(YAML::Node(YAML::NodeType::Map), source, "", false);
  if (!list.IsSequence()) top.fail("events", "expected a list of { t, add_box | remove_box }");
  if (list.size() > 10000) top.fail("events", "at most 10000 events");
  std::vector<int> add_events;  // event index of add_box k
  std::vector<bool> removed;
  double last_t = 0.0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Fields e(list[i], source, "events[" + std::to_string(i) + "]", false);
    e.onlyKeys({"t", "add_box", "remove_box"});
    if (!e.has("t")) e.fail("t", "missing");
    SiteEvent ev;
    e.range("t", ev.t, 0.0, 1e7);
    if (ev.t < last_t)
      e.fail("t", "events must be in time order (" + detail::shortestDecimal(ev.t) + " after " +
                      detail::shortestDecimal(last_t) + ")");
    last_t = ev.t;
    if (e.has("add_box") == e.has("remove_box"))
      e.fail("add_box", "give exactly one of add_box and remove_box");
    if (e.has("add_box")) {
      const Fields b(e.child("add_box"), source, "events[" + std::to_string(i) + "].add_box",
                     false);
      b.onlyKeys({"x", "y", "yaw_deg", "length", "width"});
      b.requireKeys({"x", "y", "length", "width"});
      b.range("x", ev.box.x, -kMaxCoordinate, kMaxCoordinate);
      b.range("y", ev.box.y, -kMaxCoordinate, kMaxCoordinate);
      b.angleDeg("yaw_deg", ev.box.yaw, -kMaxYawDeg, kMaxYawDeg);
      b.range("length", ev.box.length, 0.0, 1e5, true);
      b.range("width", ev.box.width, 0.0, 1e5, true);
      ev.add = true;
      ev.box_id = static_cast<int>(add_events.size());
      add_events.push_back(static_cast<int>(i));
      removed.push_back(false);
    } else {
      int k = 0;
      e.integer("remove_box", k, 0, 9999);
      if (k >= static_cast<int>(add_events.size()))
        e.fail("remove_box", "no add_box " + std::to_string(k) + " before this event (" +
                                 std::to_string(add_events.size()) + " so far)");
      if (removed[static_cast<std::size_t>(k)])
        e.fail("remove_box", "box " + std::to_string(k) + " is removed already");
      removed[static_cast<std::size_t>(k)] = true;
      ev.add = false;
      ev.box_id = k;
      ev.box = d.events[static_cast<std::size_t>(add_events[static_cast<std::size_t>(k)])].box;
    }
    d.events.push_back(ev);
  }
}

/// `movers`: machines driving polylines.
void readMovers(const YAML::Node& list, const std::string& source, SiteDynamics& d) {
  const Fields top(YAML::Node(YAML::NodeType::Map), source, "", false);
  if (!list.IsSequence())
    top.fail(
        "movers",
        "expected a list of { length, width, speed, start_t, loop, path, max_speed, plan_known }");
  if (list.size() > 1000) top.fail("movers", "at most 1000 movers");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = "movers[" + std::to_string(i) + "]";
    const Fields f(list[i], source, name, false);
    f.onlyKeys({"length", "width", "speed", "start_t", "loop", "path", "max_speed", "plan_known"});
    f.requireKeys({"length", "width", "speed", "path"});
    Mover m;
    f.range("length", m.length, 0.0, 1e4, true);
    f.range("width", m.width, 0.0, 1e4, true);
    f.range("speed", m.speed, 0.0, 100.0, true);
    f.range("start_t", m.start_t, 0.0, 1e7);
    f.boolean("loop", m.loop);
    f.range("max_speed", m.max_speed, 0.0, 100.0, true);
    if (f.has("max_speed") && m.max_speed < m.speed)
      f.fail("max_speed", "must be at least the mover's speed (" +
                              detail::shortestDecimal(m.speed) + " m/s), got " +
                              detail::shortestDecimal(m.max_speed));
    f.boolean("plan_known", m.plan_known);
    const YAML::Node path = f.child("path");
    const std::string what = "expected a list of 2 to 10000 points [x, y] (numbers within +-" +
                             detail::shortestDecimal(kMaxCoordinate) + " m)";
    if (!path.IsSequence() || path.size() < 2 || path.size() > 10000) f.fail("path", what);
    for (const auto& pt : path) {
      double x = 0.0, y = 0.0;
      const bool ok = pt.IsSequence() && pt.size() == 2 && detail::isPlainScalar(pt[0]) &&
                      detail::isPlainScalar(pt[1]) &&
                      parseDecimal(detail::trim(pt[0].Scalar()), x) &&
                      parseDecimal(detail::trim(pt[1].Scalar()), y) &&
                      std::abs(x) <= kMaxCoordinate && std::abs(y) <= kMaxCoordinate;
      if (!ok) f.fail("path", what);
      m.path.emplace_back(x, y);
    }
    double length = 0.0;
    for (std::size_t j = 1; j < m.path.size(); ++j) length += (m.path[j] - m.path[j - 1]).norm();
    if (!(length > 0.0)) f.fail("path", "the points must not all coincide");
    d.movers.push_back(std::move(m));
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
  // Every key once: name, member, range (docs/FORMATS.md "controller").
  static const std::vector<detail::KeySpec<ControllerConfig>> kKeys{
      {"look_ahead_base", &ControllerConfig::look_ahead_base, 0.0, 100.0},
      {"look_ahead_speed", &ControllerConfig::look_ahead_speed, 0.0, 100.0},
      {"kp1", &ControllerConfig::kp1, 0.0, 100.0},
      {"kp2", &ControllerConfig::kp2, 0.0, 100.0},
      {"ki", &ControllerConfig::ki, 0.0, 100.0},
      {"kd", &ControllerConfig::kd, 0.0, 100.0},
      {"integral_window", &ControllerConfig::integral_window, 0.0, 100.0},
      {"min_speed", &ControllerConfig::min_speed, 0.0, 10.0, true},
      {"curvature_feedforward", &ControllerConfig::curvature_feedforward, 0.0, 10.0},
      {"feedforward_preview_time", &ControllerConfig::feedforward_preview_time, 0.0, 10.0},
      {"curvature_compensation", &ControllerConfig::curvature_compensation},
      {"error_filter_samples", &ControllerConfig::error_filter_samples, 1, 1000},
      {"steering_filter_samples", &ControllerConfig::steering_filter_samples, 1, 1000},
      {"rate_hz", &ControllerConfig::rate_hz, 1.0, 1000.0},
      {"closest_point_window", &ControllerConfig::closest_point_window, 0.0, 1000.0, true},
      {"cruise_speed_forward", &ControllerConfig::cruise_speed_forward, 0.0, 30.0, true},
      {"cruise_speed_backward", &ControllerConfig::cruise_speed_backward, 0.0, 30.0, true},
      {"acceleration", &ControllerConfig::acceleration, 0.0, 20.0, true},
      {"deceleration", &ControllerConfig::deceleration, 0.0, 20.0, true},
      {"max_lateral_acceleration", &ControllerConfig::max_lateral_acceleration, 0.0, 20.0, true},
      {"curvature_preview", &ControllerConfig::curvature_preview, 0.0, 100.0},
      {"steering_rate_share", &ControllerConfig::steering_rate_share, 0.0, 1.0},
      {"steering_overshoot_margin", &ControllerConfig::steering_overshoot_margin, 0.0, 100.0},
      {"profile_spacing", &ControllerConfig::profile_spacing, 0.01, 10.0},
      {"creep_speed", &ControllerConfig::creep_speed, 0.0, 10.0, true},
      {"creep_distance", &ControllerConfig::creep_distance, 0.0, 100.0},
      {"standstill_speed", &ControllerConfig::standstill_speed, 0.0, 1.0, true},
      {"stop_margin", &ControllerConfig::stop_margin, 0.0, 100.0},
      {"segment_start_hold", &ControllerConfig::segment_start_hold, 0.0, 60.0},
      {"goal_position_tolerance", &ControllerConfig::goal_position_tolerance, 0.0, 100.0, true},
      {"goal_heading_tolerance_deg", &ControllerConfig::goal_heading_tolerance_deg, 0.0, 180.0,
       true},
      {"max_corrections", &ControllerConfig::max_corrections, 0, 100},
      {"correction_distance", &ControllerConfig::correction_distance, 0.0, 1000.0},
      {"correction_max_sigma_share", &ControllerConfig::correction_max_sigma_share, 0.0, 100.0},
      {"uncertainty_k", &ControllerConfig::uncertainty_k, 0.0, 100.0},
      {"uncertainty_k_in_corridor", &ControllerConfig::uncertainty_k_in_corridor, 0.0, 100.0},
      {"uncertainty_clearance_m", &ControllerConfig::uncertainty_clearance_m, 0.0, 100.0},
      {"uncertainty_wait_max_s", &ControllerConfig::uncertainty_wait_max_s, 0.0, 86400.0},
      {"uncertainty_horizon", &ControllerConfig::uncertainty_horizon, 0.0, 1000.0},
      {"uncertainty_start_hold_s", &ControllerConfig::uncertainty_start_hold_s, 0.0, 86400.0},
      {"settle", &ControllerConfig::settle},
      {"settle_distance", &ControllerConfig::settle_distance, 0.0, 1000.0},
      {"settle_sigma", &ControllerConfig::settle_sigma, 0.0, 100.0, true},
      {"settle_max_sigma", &ControllerConfig::settle_max_sigma, 0.0, 1000.0, true},
      {"settle_max_time", &ControllerConfig::settle_max_time, 0.0, 3600.0},
      {"settle_check_time", &ControllerConfig::settle_check_time, 0.0, 3600.0, true},
      {"settle_approach_speed", &ControllerConfig::settle_approach_speed, 0.0, 10.0, true},
      {"speed_filter_samples", &ControllerConfig::speed_filter_samples, 1, 1000},
      {"max_lateral_error", &ControllerConfig::max_lateral_error, 0.0, 1000.0, true},
      {"lateral_abort_sigmas", &ControllerConfig::lateral_abort_sigmas, 0.0, 100.0},
      {"no_progress_time", &ControllerConfig::no_progress_time, 0.0, 3600.0, true},
      {"localization_timeout", &ControllerConfig::localization_timeout, 0.0, 3600.0, true},
  };
  detail::readKeys(Fields(node, source, "controller", false), kKeys, c);
  return c;
}

namespace {

// Every scenario key but map, start and goal, from `top` into `sc`.
void readScenarioSettings(const Fields& top, const std::string& source, const std::string& base_dir,
                          Scenario& sc) {
  if (top.has("vehicle")) {
    sc.vehicle_path = resolve(base_dir, top.text("vehicle"));
    sc.vehicle = loadVehicleFile(sc.vehicle_path);  // io/config_io.hpp (one reader, no drift)
  }
  // The machine's margins are the planner's unless `planner:` sets them (unset = the vehicle's,
  // PlannerConfig / TrajectoryConfig).
  if (top.has("planner"))
    readPlannerConfig(top.child("planner"), source, sc.planner, &sc.trajectory, "planner");
  if (top.has("controller")) sc.controller = readControllerConfig(top.child("controller"), source);
  if (top.has("localization")) readLocalization(top.child("localization"), source, sc.simulation);
  if (top.has("simulation")) readSimulation(top.child("simulation"), source, sc.simulation);
  if (top.has("events")) readEvents(top.child("events"), source, sc.dynamics);
  if (top.has("movers")) readMovers(top.child("movers"), source, sc.dynamics);
  if (top.has("perception")) {
    const Fields f(top.child("perception"), source, "perception", false);
    f.onlyKeys({"range_m"});
    f.range("range_m", sc.dynamics.perception_range_m, 0.0, 1e6, true);
  }
  if (top.has("navigation")) {
    static const std::vector<detail::KeySpec<NavigatorConfig>> kNavKeys{
        {"replan_retry_s", &NavigatorConfig::replan_retry_s, 0.0, 3600.0, true},
        {"blocked_after_s", &NavigatorConfig::blocked_after_s, 0.0, 86400.0},
        {"max_replans_per_min", &NavigatorConfig::max_replans_per_min, 0, 10000},
        {"mover_horizon_s", &NavigatorConfig::mover_horizon_s, 0.0, 600.0},
        {"mover_margin_m", &NavigatorConfig::mover_margin_m, 0.0, 100.0},
        {"blocked_clearance_m", &NavigatorConfig::blocked_clearance_m, 0.0, 100.0},
        {"monitor_spacing_m", &NavigatorConfig::monitor_spacing_m, 0.01, 100.0},
        {"field_cap_m", &NavigatorConfig::field_cap_m, 1.0, 1000.0},
        {"rejoin_after_m", &NavigatorConfig::rejoin_after_m, 0.0, 10000.0},
        {"parked_mover_after_s", &NavigatorConfig::parked_mover_after_s, 0.0, 86400.0},
        {"wide_replan_budget_s", &NavigatorConfig::wide_replan_budget_s, 0.0, 3600.0},
        {"mover_plan_tolerance_m", &NavigatorConfig::mover_plan_tolerance_m, 0.0, 100.0},
        {"mover_default_max_speed", &NavigatorConfig::mover_default_max_speed, 0.0, 100.0, true},
        {"choose_crossings", &NavigatorConfig::choose_crossings},
        {"crossing_room_m", &NavigatorConfig::crossing_room_m, 0.0, 100.0},
        {"known_plan_wait_s", &NavigatorConfig::known_plan_wait_s, 0.0, 86400.0},
        {"retreat_max_m", &NavigatorConfig::retreat_max_m, 0.0, 1000.0},
        {"dead_reckon_held_fix", &NavigatorConfig::dead_reckon_held_fix},
        {"dead_reckon_drift", &NavigatorConfig::dead_reckon_drift, 0.0, 1.0},
    };
    detail::readKeys(Fields(top.child("navigation"), source, "navigation", false), kNavKeys,
                     sc.navigation);
  }
}

constexpr std::initializer_list<const char*> kSettingsKeys = {
    "vehicle",     "planner", "controller", "localization", "simulation", "name",
    "description", "events",  "movers",     "perception",   "navigation"};

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_dir) {
  const YAML::Node root = detail::loadYaml(yaml_text, source);
  if (!root || root.IsNull()) throw InputError(source, "empty scenario file");
  Scenario sc;
  sc.source = source;
  try {
    const Fields top(root, source, "", false);
    std::vector<const char*> keys = {"map", "start", "goal"};
    keys.insert(keys.end(), kSettingsKeys.begin(), kSettingsKeys.end());
    top.onlyKeys(keys);
    if (!top.has("map"))
      top.fail("map", "missing (path of the site map, relative to the scenario)");
    sc.map_path = resolve(base_dir, top.text("map"));
    sc.start = readPose(top, "start", source);
    sc.goal = readPose(top, "goal", source);
    readScenarioSettings(top, source, base_dir, sc);
  } catch (const YAML::Exception& e) {
    throw InputError(source, std::string("malformed scenario: ") + e.what());
  }
  return sc;
}

Scenario parseScenarioSettings(const std::string& yaml_text, const std::string& source,
                               const std::string& base_dir, const Pose2& start, const Pose2& goal) {
  const YAML::Node root = detail::loadYaml(yaml_text, source);
  Scenario sc;
  sc.source = source;
  sc.start = start;
  sc.goal = goal;
  try {
    const Fields top(root, source, "", true);  // no settings: every default
    top.onlyKeys(std::vector<const char*>(kSettingsKeys));
    readScenarioSettings(top, source, base_dir, sc);
  } catch (const YAML::Exception& e) {
    throw InputError(source, std::string("malformed settings: ") + e.what());
  }
  return sc;
}

Scenario loadScenario(const std::string& path) {
  const std::string text = readFileBytes(path, file_limits::kSettings);
  const fs::path parent = fs::path(path).parent_path();
  return parseScenario(text, path, parent.empty() ? std::string(".") : parent.string());
}

PreparedRun prepareScenario(const Scenario& sc) {
  GridMap map;
  try {
    map = loadMap(sc.map_path);
  } catch (const InputError& e) {
    // Name the scenario and its key: the map path came from there.
    throw InputError(sc.source, std::string("map: ") + e.what());
  }
  return prepareScenario(sc, std::move(map));
}

PreparedRun prepareScenario(const Scenario& sc, GridMap map) {
  requireOnMap(map, sc.start.position(), sc.source + ": start", sc.map_path);
  requireOnMap(map, sc.goal.position(), sc.source + ": goal", sc.map_path);
  try {
    return prepareRun(sc, std::move(map));
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.source, std::string("planner: ") + e.what());
  }
}

}  // namespace sitenav::io
