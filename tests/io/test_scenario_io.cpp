// The scenario file of `sitenav simulate` (docs/FORMATS.md, "Scenario"): every key understood,
// every bad value an InputError naming the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/result_json.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

const char* kGood = R"(
map: maps/site.grid
start: { x: 10.0, y: 12.0, yaw_deg: 0 }
goal:  { x: 80.0, y: 40.0, yaw_deg: 90 }
planner: { backward_factor: 3.0, block_size_cells: 5 }
controller: { kp2: 0.5, look_ahead_base: 2.0, curvature_compensation: false }
localization: { mode: ekf, gps_sigma_m: 2.0, imu_yaw_sigma_deg: 0.5, gps_rate_hz: 5 }
simulation: { dt_s: 0.005, max_time_s: 100, seed: 42 }
)";

/// The message of the InputError that parsing `text` throws ("" when none is thrown).
std::string errorOf(const std::string& text) {
  try {
    io::parseScenario(text, "bad.yaml", "/base");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(ScenarioIo, ParsesEveryKey) {
  const io::Scenario sc = io::parseScenario(kGood, "good.yaml", "/base/dir");
  EXPECT_EQ(sc.map_path, "/base/dir/maps/site.grid");
  EXPECT_DOUBLE_EQ(sc.start.x, 10.0);
  EXPECT_DOUBLE_EQ(sc.goal.y, 40.0);
  EXPECT_NEAR(sc.goal.yaw, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(sc.planner.backward_factor, 3.0);
  ASSERT_TRUE(sc.planner.block_size_cells.has_value());
  EXPECT_EQ(*sc.planner.block_size_cells, 5);
  EXPECT_DOUBLE_EQ(sc.controller.kp2, 0.5);
  EXPECT_DOUBLE_EQ(sc.controller.look_ahead_base, 2.0);
  EXPECT_FALSE(sc.controller.curvature_compensation);
  EXPECT_DOUBLE_EQ(sc.controller.ki, ControllerConfig{}.ki);  // untouched default
  EXPECT_EQ(sc.simulation.localization, LocalizationMode::Ekf);
  EXPECT_DOUBLE_EQ(sc.simulation.sensors.gps_sigma_m, 2.0);
  EXPECT_DOUBLE_EQ(sc.simulation.sensors.imu_yaw_sigma_deg, 0.5);
  EXPECT_DOUBLE_EQ(sc.simulation.sensors.gps_rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(sc.simulation.dt, 0.005);
  EXPECT_DOUBLE_EQ(sc.simulation.max_time, 100.0);
  EXPECT_EQ(sc.simulation.seed, 42u);
  EXPECT_TRUE(sc.vehicle_path.empty());
}

TEST(ScenarioIo, MinimalScenarioTakesTheDefaults) {
  const io::Scenario sc = io::parseScenario(
      "map: m.grid\nstart: {x: 1, y: 2, yaw_deg: 0}\ngoal: {x: 3, y: 4, yaw_deg: 180}\n", "s.yaml",
      "");
  EXPECT_EQ(sc.map_path, "m.grid");
  EXPECT_EQ(sc.simulation.localization, LocalizationMode::Exact);
  EXPECT_DOUBLE_EQ(sc.simulation.dt, SimulationConfig{}.dt);
  EXPECT_DOUBLE_EQ(sc.vehicle.wheelbase, VehicleParams{}.wheelbase);
}

TEST(ScenarioIo, BadValuesNameFileAndKey) {
  const std::string g = kGood;
  struct Case {
    std::string text;
    std::string key;
  };
  const std::vector<Case> cases{
      {replaced(g, "gps_sigma_m: 2.0", "gps_sigma_m: -1"), "localization.gps_sigma_m"},
      {replaced(g, "gps_rate_hz: 5", "gps_rate_hz: 0"), "localization.gps_rate_hz"},
      {replaced(g, "mode: ekf", "mode: kalman"), "localization.mode"},
      {replaced(g, "imu_yaw_sigma_deg: 0.5", "imu_yaw_sigma_deg: abc"),
       "localization.imu_yaw_sigma_deg"},
      {replaced(g, "kp2: 0.5", "kp_2: 0.5"), "controller.kp_2"},
      {replaced(g, "kp2: 0.5", "kp2: -0.5"), "controller.kp2"},
      {replaced(g, "look_ahead_base: 2.0", "look_ahead_base: [1, 2]"),
       "controller.look_ahead_base"},
      {replaced(g, "curvature_compensation: false", "curvature_compensation: maybe"),
       "controller.curvature_compensation"},
      {replaced(g, "dt_s: 0.005", "dt_s: 0"), "simulation.dt_s"},
      {replaced(g, "max_time_s: 100", "max_time_s: -5"), "simulation.max_time_s"},
      {replaced(g, "seed: 42", "seed: -3"), "simulation.seed"},
      {replaced(g, "backward_factor: 3.0", "backward_factor: 0.5"), "backward_factor"},
      {replaced(g, "block_size_cells: 5", "block_size_cells: 2.5"), "block_size_cells"},
      {replaced(g, "yaw_deg: 90", "yaw: 90"), "goal.yaw"},
      {replaced(g, "x: 10.0, ", ""), "start.x"},
      {replaced(g, "map: maps/site.grid", "mapp: maps/site.grid"), "mapp"},
      {replaced(g, "start: { x: 10.0, y: 12.0, yaw_deg: 0 }", "start: 5"), "start"},
      {replaced(g, "x: 10.0", "x: .nan"), "start.x"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf(c.text);
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << c.key << ": " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.key << ": " << msg;
  }
  EXPECT_NE(errorOf("map: [unclosed").find("bad.yaml"), std::string::npos);
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("- a\n- b\n").find("mapping"), std::string::npos);
}

TEST(ScenarioIo, SettleAndAbortKeys) {
  // The follower's settle hold, speed filter and sigma-scaled lateral abort, and the EKF's
  // distance-based random walks: parsed, and refused with the key named when out of range.
  const std::string g = replaced(
      replaced(kGood, "controller: { kp2: 0.5,",
               "controller: { settle: false, settle_distance: 5, settle_sigma: 0.03, "
               "settle_max_time: 40, speed_filter_samples: 4, lateral_abort_sigmas: 5, kp2: 0.5,"),
      "gps_rate_hz: 5 }",
      "gps_rate_hz: 5, ekf: { position_random_walk_per_m: 0.002, yaw_random_walk_per_m: 0.0001 } "
      "}");
  const io::Scenario sc = io::parseScenario(g, "good.yaml", "/base");
  EXPECT_FALSE(sc.controller.settle);
  EXPECT_DOUBLE_EQ(sc.controller.settle_distance, 5.0);
  EXPECT_DOUBLE_EQ(sc.controller.settle_sigma, 0.03);
  EXPECT_DOUBLE_EQ(sc.controller.settle_max_time, 40.0);
  EXPECT_EQ(sc.controller.speed_filter_samples, 4);
  EXPECT_DOUBLE_EQ(sc.controller.lateral_abort_sigmas, 5.0);
  EXPECT_DOUBLE_EQ(sc.simulation.ekf.position_random_walk_per_m, 0.002);
  EXPECT_DOUBLE_EQ(sc.simulation.ekf.yaw_random_walk_per_m, 0.0001);
  const std::vector<std::pair<std::string, std::string>> bad{
      {replaced(g, "settle_sigma: 0.03", "settle_sigma: 0"), "controller.settle_sigma"},
      {replaced(g, "settle_max_time: 40", "settle_max_time: -1"), "controller.settle_max_time"},
      {replaced(g, "speed_filter_samples: 4", "speed_filter_samples: 0"),
       "controller.speed_filter_samples"},
      {replaced(g, "lateral_abort_sigmas: 5", "lateral_abort_sigmas: -2"),
       "controller.lateral_abort_sigmas"},
      {replaced(g, "settle: false", "settle: sometimes"), "controller.settle"},
      {replaced(g, "position_random_walk_per_m: 0.002", "position_random_walk_per_m: -0.1"),
       "localization.ekf.position_random_walk_per_m"},
  };
  for (const auto& [text, key] : bad) {
    const std::string msg = errorOf(text);
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << key << ": " << msg;
  }
}

TEST(ScenarioIo, FilesAndVehicle) {
  const auto dir = std::filesystem::temp_directory_path() / "sitenav_test_scenario_io";
  std::filesystem::create_directories(dir);
  EXPECT_THROW(io::loadScenario((dir / "missing.yaml").string()), InputError);
  {
    std::ofstream v(dir / "small.yaml");
    v << "defaults: thor\nwheelbase: 0.5\nmax_steering_deg: 40\nwidth: 0.4\nlength_front: "
         "0.6\nlength_rear: 0.2\n";
    std::ofstream s(dir / "s.yaml");
    s << "map: site.grid\nvehicle: small.yaml\nstart: {x: 1, y: 1, yaw_deg: 0}\n"
         "goal: {x: 2, y: 2, yaw_deg: 0}\n";
  }
  const io::Scenario sc = io::loadScenario((dir / "s.yaml").string());
  EXPECT_DOUBLE_EQ(sc.vehicle.wheelbase, 0.5);
  EXPECT_NEAR(sc.vehicle.max_steering, deg2rad(40.0), 1e-12);
  EXPECT_EQ(sc.map_path, (dir / "site.grid").string());
  {
    std::ofstream v(dir / "small.yaml");
    v << "wheelbase: -1\n";
  }
  try {
    io::loadScenario((dir / "s.yaml").string());
    FAIL() << "negative wheelbase accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wheelbase"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("small.yaml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ScenarioIo, PaperScenariosLoad) {
  const auto dir = test::sourceDir() / "scenarios" / "paper";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const io::Scenario sc = io::loadScenario(e.path().string());
    EXPECT_TRUE(std::filesystem::exists(sc.map_path)) << e.path();
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(ResultJson, EverySpecKey) {
  SimResult r;
  r.status = SimStatus::Reached;
  r.trace.push_back({0.0, 1.0, 2.0, 0.5, 0.1, 0.0});
  r.estimates.push_back({1.0, 2.0, 0.5});
  r.min_clearance_m = std::nan("");
  const nlohmann::json j = io::resultJson(r);
  for (const char* k : {"status", "final_position_error_m", "final_heading_error_deg",
                        "rms_lateral_error_m", "max_lateral_error_m", "min_clearance_m",
                        "duration_s", "distance_m", "planning_time_ms", "trace"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "reached");
  ASSERT_EQ(j["trace"].size(), 1u);
  EXPECT_EQ(j["trace"][0].size(), 6u);
  EXPECT_TRUE(j["min_clearance_m"].is_null());  // never an invalid JSON number
  EXPECT_FALSE(io::resultJson(r, false).contains("trace"));
}

// A changing site (issue 16): events, movers, perception, navigation.
TEST(ScenarioIo, ChangingSiteKeys) {
  const std::string live = std::string(kGood) + R"(
events:
  - { t: 15.0, add_box: { x: 100.0, y: 27.0, yaw_deg: 90, length: 12.0, width: 54.0 } }
  - { t: 20.0, add_box: { x: 10.0, y: 7.0, length: 2.0, width: 4.0 } }
  - { t: 120.0, remove_box: 0 }
movers:
  - { length: 8.0, width: 3.0, speed: 2.0, start_t: 5.0, loop: true, path: [[100.0, 3.0], [100.0, 77.0]] }
perception: { range_m: 60 }
navigation: { blocked_after_s: 30, max_replans_per_min: 4 }
)";
  const io::Scenario sc = io::parseScenario(live, "live.yaml", "/base");
  ASSERT_EQ(sc.dynamics.events.size(), 3u);
  EXPECT_TRUE(sc.dynamics.events[0].add);
  EXPECT_NEAR(sc.dynamics.events[0].box.yaw, kPi / 2, 1e-12);
  EXPECT_EQ(sc.dynamics.events[1].box_id, 1);
  EXPECT_FALSE(sc.dynamics.events[2].add);
  EXPECT_EQ(sc.dynamics.events[2].box_id, 0);
  EXPECT_DOUBLE_EQ(sc.dynamics.events[2].box.width, 54.0);  // the removed box
  ASSERT_EQ(sc.dynamics.movers.size(), 1u);
  EXPECT_TRUE(sc.dynamics.movers[0].loop);
  EXPECT_EQ(sc.dynamics.movers[0].path.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.dynamics.perception_range_m, 60.0);
  EXPECT_DOUBLE_EQ(sc.navigation.blocked_after_s, 30.0);
  EXPECT_EQ(sc.navigation.max_replans_per_min, 4);
  EXPECT_TRUE(io::parseScenario(kGood, "static.yaml", "/base").dynamics.empty());

  const std::pair<std::string, std::string> bad[] = {
      {"t: 20.0, add_box", "t: 10.0, add_box"},  // out of time order
      {"remove_box: 0", "remove_box: 2"},        // no such add_box yet
      {"remove_box: 0 }", "remove_box: 0, add_box: { x: 1, y: 1, length: 1, width: 1 } }"},  // both
      {"length: 2.0, width: 4.0", "length: 2.0, width: 0"},          // empty box
      {"yaw_deg: 90,", "yaw_deg: 90, height: 3,"},                   // unknown key
      {"[[100.0, 3.0], [100.0, 77.0]]", "[[100.0, 3.0]]"},           // one point
      {"[[100.0, 3.0], [100.0, 77.0]]", "[[100.0, 3.0], [100.0]]"},  // not a point
      {"speed: 2.0", "speed: 0"},                                    // a mover that never moves
      {"range_m: 60", "range_m: 0"},
      {"max_replans_per_min: 4", "max_replans_per_min: -1"},
  };
  for (const auto& [from, to] : bad) {
    const std::string e = errorOf(replaced(live, from, to));
    EXPECT_NE(e.find("bad.yaml"), std::string::npos) << to << ": " << e;
  }
  EXPECT_NE(errorOf(replaced(live, "remove_box: 0", "remove_box: 2")).find("events[2].remove_box"),
            std::string::npos);
  const std::string twice = replaced(live, "movers:", "  - { t: 130.0, remove_box: 0 }\nmovers:");
  EXPECT_NE(errorOf(twice).find("removed already"), std::string::npos) << errorOf(twice);
}
