// Vehicle and planner YAML files.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "support/test_data.hpp"

using namespace sitenav;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("sitenav_cfg_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigIo, ThorYamlEqualsBuiltInDefaults) {
  const VehicleParams f = loadVehicleFile((test::sourceDir() / "vehicles" / "thor.yaml").string());
  const VehicleParams d;
  EXPECT_DOUBLE_EQ(f.wheelbase, d.wheelbase);
  EXPECT_NEAR(f.max_steering, d.max_steering, 1e-15);
  EXPECT_DOUBLE_EQ(f.length_front, d.length_front);
  EXPECT_DOUBLE_EQ(f.length_rear, d.length_rear);
  EXPECT_DOUBLE_EQ(f.width, d.width);
  EXPECT_DOUBLE_EQ(f.max_speed_forward, d.max_speed_forward);
  EXPECT_DOUBLE_EQ(f.max_speed_backward, d.max_speed_backward);
  EXPECT_DOUBLE_EQ(f.max_acceleration, d.max_acceleration);
  EXPECT_NEAR(f.max_steering_rate, d.max_steering_rate, 1e-15);
  EXPECT_DOUBLE_EQ(f.steering_dead_time, d.steering_dead_time);
  EXPECT_DOUBLE_EQ(f.steering_time_constant, d.steering_time_constant);
  EXPECT_DOUBLE_EQ(f.speed_time_constant, d.speed_time_constant);
  EXPECT_DOUBLE_EQ(f.arrival_tolerance_m, d.arrival_tolerance_m);
  EXPECT_DOUBLE_EQ(f.arrival_tolerance_deg, d.arrival_tolerance_deg);
  // Every key of the file is a field: a file with one key per field and nothing else.
  const YAML::Node n = YAML::LoadFile((test::sourceDir() / "vehicles" / "thor.yaml").string());
  EXPECT_DOUBLE_EQ(f.safety_margin_m, d.safety_margin_m);
  EXPECT_EQ(n.size(), 15u);
}

TEST(ConfigIo, OtherVehicleFilesLoad) {
  for (const char* f : {"small_robot.yaml", "tpcap_car.yaml", "car4.yaml", "truck12.yaml"}) {
    const auto p = test::sourceDir() / "vehicles" / f;
    if (!std::filesystem::exists(p)) continue;
    const VehicleParams v = loadVehicleFile(p.string());
    EXPECT_GT(v.maxCurvature(), 0.0) << f;
  }
  const VehicleParams r =
      loadVehicleFile((test::sourceDir() / "vehicles" / "small_robot.yaml").string());
  EXPECT_NEAR(r.length(), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.arrival_tolerance_m, 0.02);
  // The peer benchmark's parking family (issue 28 point 5) assumes a 4 m car, radius 2-4 m.
  const VehicleParams car =
      loadVehicleFile((test::sourceDir() / "vehicles" / "car4.yaml").string());
  EXPECT_NEAR(car.length(), 4.0, 1e-12);
  EXPECT_GT(car.minTurningRadius(), 2.0);
  EXPECT_LT(car.minTurningRadius(), 4.0);
}

TEST(ConfigIo, ArrivalToleranceScalesWithTheMachineWhenNotGiven) {
  // A 4.5 m machine without the key gets half of Thor's 0.05 m; a tiny one the 0.01 m floor.
  const VehicleParams half =
      parseVehicleFile("defaults: thor\nlength_front: 3.0\nlength_rear: 1.5\n", "h.yaml");
  EXPECT_NEAR(half.arrival_tolerance_m, 0.025, 1e-12);
  EXPECT_DOUBLE_EQ(half.arrival_tolerance_deg, 0.5);
  const VehicleParams tiny =
      parseVehicleFile("defaults: thor\nlength_front: 0.2\nlength_rear: 0.1\n", "t.yaml");
  EXPECT_DOUBLE_EQ(tiny.arrival_tolerance_m, 0.01);
  EXPECT_THROW(parseVehicleFile("defaults: thor\narrival_tolerance_m: 0\n", "z.yaml"), InputError);
}

TEST(ConfigIo, OverridesOnlyPresentKeys) {
  VehicleParams v;
  readVehicle(YAML::Load("width: 3.0\nmax_steering_deg: 40"), "inline", v);
  EXPECT_DOUBLE_EQ(v.width, 3.0);
  EXPECT_NEAR(v.max_steering, deg2rad(40.0), 1e-15);
  EXPECT_DOUBLE_EQ(v.wheelbase, VehicleParams{}.wheelbase);
  PlannerConfig c;
  TrajectoryConfig t;
  readPlannerConfig(
      YAML::Load("turn_cost: 3\nblock_size_cells: 5\ntrajectory: {required_clearance_m: 0.5, "
                 "smoothing_lengths_m: [2, 4]}"),
      "inline", c, &t);
  EXPECT_DOUBLE_EQ(c.turn_cost, 3.0);
  EXPECT_EQ(c.block_size_cells.value(), 5);
  EXPECT_DOUBLE_EQ(c.gear_change_cost, PlannerConfig{}.gear_change_cost);
  EXPECT_DOUBLE_EQ(t.required_clearance_m.value(), 0.5);
  ASSERT_EQ(t.smoothingLengths().size(), 2u);
  readPlannerConfig(
      YAML::Load("trajectory: {curve_shortcut: false, curve_radius_factors: [2, 1.2], "
                 "curve_final_straight_m: 3, curve_cost_slack_m: 0, "
                 "fallback_block_divisors: [3], curve_exact_tangents: false, "
                 "curve_final_straight_worth: 0.25}"),
      "inline", c, &t);
  EXPECT_FALSE(t.curve_shortcut);
  EXPECT_FALSE(t.curve_exact_tangents);
  ASSERT_EQ(t.curve_radius_factors.size(), 2u);
  EXPECT_DOUBLE_EQ(t.curve_radius_factors[1], 1.2);
  EXPECT_DOUBLE_EQ(t.curve_final_straight_m.value(), 3.0);
  EXPECT_DOUBLE_EQ(t.curve_final_straight_worth, 0.25);
  EXPECT_DOUBLE_EQ(t.curve_cost_slack_m.value(), 0.0);
  ASSERT_EQ(t.fallback_block_divisors.size(), 1u);
  EXPECT_EQ(t.fallback_block_divisors[0], 3);
  readPlannerConfig(YAML::Load("trajectory: {hybrid_fallback: false, hybrid: {cell_m: 0.25, "
                               "headings: 36, step_m: 0.7, max_expansions: 1000, max_time_s: 0.5, "
                               "refinements: 1, refinement_factor: 0.5, heuristic_weight: 1.5, "
                               "approach_max_m: 20}}"),
                    "inline", c, &t);
  EXPECT_FALSE(t.hybrid_fallback);
  EXPECT_DOUBLE_EQ(t.hybrid.cell_m.value(), 0.25);
  EXPECT_DOUBLE_EQ(t.hybrid.step_m.value(), 0.7);
  EXPECT_EQ(t.hybrid.headings, 36);
  EXPECT_EQ(t.hybrid.max_expansions, 1000u);
  EXPECT_DOUBLE_EQ(t.hybrid.max_time_s, 0.5);
  EXPECT_EQ(t.hybrid.refinements, 1);
  EXPECT_DOUBLE_EQ(t.hybrid.refinement_factor, 0.5);
  EXPECT_DOUBLE_EQ(t.hybrid.heuristic_weight, 1.5);
  EXPECT_DOUBLE_EQ(t.hybrid.approach_max_m, 20.0);
  // An empty file overrides nothing.
  const auto empty = writeTemp("empty.yaml", "");
  EXPECT_EQ(loadPlannerConfigFile(empty).max_expansions, PlannerConfig{}.max_expansions);
}

// Physical ranges (issue 27): positive but absurd figures are refused, naming the key and range.
TEST(ConfigIo, VehicleKeysHavePhysicalRanges) {
  const std::pair<const char*, const char*> cases[] = {
      {"wheelbase: 1e-300", "wheelbase: must be in [0.05, 20], got '1e-300'"},
      {"width: 0.001", "width: must be in [0.05, 20]"},
      {"max_steering_deg: 0.01", "max_steering_deg: must be in [1, 89]"},
      {"max_speed_forward: 1e-9", "max_speed_forward: must be in [0.01, 30]"},
      {"max_acceleration: 1e-12", "max_acceleration: must be in [0.01, 20]"},
      {"max_steering_rate_deg: 0.001", "max_steering_rate_deg: must be in [1, 3600]"},
      {"arrival_tolerance_m: 1e-9", "arrival_tolerance_m: must be in [0.001, 10]"},
      {"length_front: 0.01\nlength_rear: 0.01", "length_front + length_rear >= 0.05 m"}};
  for (const auto& [key, message] : cases) {
    const auto path = writeTemp("phys.yaml", std::string("defaults: thor\n") + key + "\n");
    EXPECT_NE(errorOf([&] { loadVehicleFile(path); }).find(message), std::string::npos)
        << key << ": " << errorOf([&] { loadVehicleFile(path); });
  }
  // The smallest machines of the ranges still load (a 5 cm robot).
  const auto tiny = writeTemp("tiny.yaml",
                              "defaults: thor\nwheelbase: 0.05\nwidth: 0.05\nlength_front: 0.04\n"
                              "length_rear: 0.01\nmax_steering_deg: 1\n");
  EXPECT_DOUBLE_EQ(loadVehicleFile(tiny).wheelbase, 0.05);
}

TEST(ConfigIo, BadValuesNameFileAndKey) {
  const auto bad1 = writeTemp("bad1.yaml", "defaults: thor\nwheelbase: -1\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad1); }).find("wheelbase"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad1); }).find(bad1), std::string::npos);
  const auto bad2 = writeTemp("bad2.yaml", "wheel_base: 2.0\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad2); }).find("wheel_base: unknown key"),
            std::string::npos);
  const auto bad3 = writeTemp("bad3.yaml", "defaults: thor\nwidth: wide\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad3); }).find("width"), std::string::npos);
  const auto bad4 = writeTemp("bad4.yaml", "defaults: thor\nmax_steering_deg: 95\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad4); }).find("max_steering_deg"), std::string::npos);
  const auto bad5 = writeTemp("bad5.yaml", "width: [1, 2\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad5); }).find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadVehicleFile("/nonexistent/v.yaml"); }).find("cannot open"),
            std::string::npos);
  const auto bad6 = writeTemp("bad6.yaml", "- 1\n- 2\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad6); }).find("mapping"), std::string::npos);
  const auto bad7 = writeTemp("bad7.yaml", "block_size_cells: 2.5\n");
  EXPECT_NE(errorOf([&] { loadPlannerConfigFile(bad7); }).find("block_size_cells"),
            std::string::npos);
  const auto bad8 = writeTemp("bad8.yaml", "backward_factor: .nan\n");
  EXPECT_NE(errorOf([&] { loadPlannerConfigFile(bad8); }).find("backward_factor"),
            std::string::npos);
  const auto bad9 = writeTemp("bad9.yaml", "trajectory: {curvature_margin: 2}\n");
  EXPECT_NE(errorOf([&] { loadPlannerConfigFile(bad9); }).find("trajectory"), std::string::npos);
  PlannerConfig c;
  TrajectoryConfig t;
  EXPECT_NE(
      errorOf([&] { loadPlannerSettingsFile(bad9, c, t); }).find("trajectory.curvature_margin"),
      std::string::npos);
  const auto bad10 = writeTemp("bad10.yaml", "allow_backward: maybe\n");
  EXPECT_NE(errorOf([&] { loadPlannerConfigFile(bad10); }).find("allow_backward"),
            std::string::npos);
  for (const char* text :
       {"trajectory: {curve_radius_factors: [0.9]}\n", "trajectory: {curve_radius_factors: []}\n",
        "trajectory: {curve_radius_factors: 1.5}\n", "trajectory: {curve_final_straight_m: -1}\n",
        "trajectory: {fallback_block_divisors: [1]}\n", "trajectory: {curve_shortcut: 2}\n",
        "trajectory: {curve_waypoint_spacing_m: 0}\n", "trajectory: {hybrid_fallback: 3}\n",
        "trajectory: {curve_final_straight_worth: 2}\n", "trajectory: {hybrid: {headings: 2}}\n",
        "trajectory: {hybrid: {cell_m: 0}}\n", "trajectory: {hybrid: {step: 1}}\n",
        "trajectory: {hybrid: {max_time_s: -1}}\n",
        "trajectory: {hybrid: {refinement_factor: 1}}\n",
        "trajectory: {hybrid: {heuristic_weight: 0.5}}\n",
        "trajectory: {hybrid: {approach_max_m: -1}}\n"}) {
    // The error names the full key path, e.g. trajectory.hybrid.headings.
    std::string path, word;
    for (const char* ch = text; *ch; ++ch) {
      if (std::isalnum(static_cast<unsigned char>(*ch)) || *ch == '_') {
        word += *ch;
        continue;
      }
      if (*ch == ':' && !word.empty()) path += (path.empty() ? "" : ".") + word;
      word.clear();
    }
    const auto bad = writeTemp("bad_trajectory.yaml", text);
    EXPECT_NE(errorOf([&] { loadPlannerSettingsFile(bad, c, t); }).find(": " + path + ": "),
              std::string::npos)
        << text << " (expected key '" << path << "')";
  }
  const auto bad11 = writeTemp("bad11.yaml", "defaults: thor\nlength_front: 0\nlength_rear: 0\n");
  EXPECT_NE(errorOf([&] { loadVehicleFile(bad11); }).find("length"), std::string::npos);
}
