#include "sitenav/io/config_io.hpp"

#include <algorithm>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/read_file.hpp"
#include "yaml_fields.hpp"
#include "yaml_util.hpp"

namespace sitenav {
namespace {

using detail::Fields;

YAML::Node loadFile(const std::string& path) {
  return detail::loadYaml(readFileBytes(path, file_limits::kSettings), path);
}

constexpr double kBig = 1e6;  // upper bound of costs and factors without a physical scale

}  // namespace

void readVehicle(const YAML::Node& node, const std::string& source, VehicleParams& v) {
  const Fields r(node, source, "");
  r.onlyKeys({"defaults", "wheelbase", "max_steering_deg", "length_front", "length_rear", "width",
              "max_speed_forward", "max_speed_backward", "max_acceleration",
              "max_steering_rate_deg", "steering_dead_time", "steering_time_constant",
              "speed_time_constant", "arrival_tolerance_m", "arrival_tolerance_deg",
              "safety_margin_m"});
  VehicleParams out = v;
  // Physical ranges (docs/FORMATS.md): from a 5 cm toy robot to a 20 m truck; a positive but
  // absurd figure (a wheelbase of 1e-300 m) is refused, not planned with.
  r.range("wheelbase", out.wheelbase, 0.05, 20.0);
  r.angleDeg("max_steering_deg", out.max_steering, 1.0, 89.0);
  r.range("length_front", out.length_front, 0.0, 50.0);
  r.range("length_rear", out.length_rear, 0.0, 50.0);
  r.range("width", out.width, 0.05, 20.0);
  r.range("max_speed_forward", out.max_speed_forward, 0.01, 30.0);
  r.range("max_speed_backward", out.max_speed_backward, 0.01, 30.0);
  r.range("max_acceleration", out.max_acceleration, 0.01, 20.0);
  r.angleDeg("max_steering_rate_deg", out.max_steering_rate, 1.0, 3600.0);
  r.range("steering_dead_time", out.steering_dead_time, 0.0, 5.0);
  r.range("steering_time_constant", out.steering_time_constant, 0.0, 10.0);
  r.range("speed_time_constant", out.speed_time_constant, 0.0, 10.0);
  if (!(out.length() >= 0.05))
    r.fail("length_front", "the footprint needs a length (length_front + length_rear >= 0.05 m)");
  // Optional: the arrival tolerances default to Thor's, scaled to the machine's length.
  if (!r.has("arrival_tolerance_m")) out.arrival_tolerance_m = out.defaultArrivalTolerance();
  r.range("arrival_tolerance_m", out.arrival_tolerance_m, 0.001, 10.0);
  r.range("arrival_tolerance_deg", out.arrival_tolerance_deg, 0.01, 45.0);
  r.range("safety_margin_m", out.safety_margin_m, 0.0, 10.0);
  v = out;
}

void readTrajectoryConfig(const YAML::Node& node, const std::string& source, TrajectoryConfig& t,
                          const std::string& prefix) {
  const Fields r(node, source, prefix);
  r.onlyKeys({"required_clearance_m",
              "curvature_margin",
              "check_spacing_m",
              "resample_spacing_m",
              "waypoint_spacing_m",
              "smoothing_lengths_m",
              "try_paper_waypoints",
              "max_local_repairs",
              "reweight_factor",
              "max_replans",
              "fallback_block_increments",
              "fallback_block_divisors",
              "curve_shortcut",
              "curve_radius_factors",
              "curve_waypoint_spacing_m",
              "curve_exact_tangents",
              "curve_final_straight_m",
              "curve_final_straight_worth",
              "curve_cost_slack_m",
              "curve_clearance_margin_m",
              "hybrid_fallback",
              "hybrid"});
  TrajectoryConfig out = t;
  r.range("required_clearance_m", out.required_clearance_m, 0.0, 5.0);
  r.range("curvature_margin", out.curvature_margin, 0.0, 1.0, true);
  r.range("check_spacing_m", out.check_spacing_m, 0.001, 1.0);
  r.range("resample_spacing_m", out.resample_spacing_m, 0.01, 10.0);
  r.range("waypoint_spacing_m", out.waypoint_spacing_m, 0.05, 100.0);
  if (r.has("smoothing_lengths_m")) {
    std::vector<double> lengths;
    r.numberList("smoothing_lengths_m", lengths, 0.0, 1000.0, true, 16, false);
    out.smoothing_lengths_m = std::move(lengths);
  }
  r.boolean("try_paper_waypoints", out.try_paper_waypoints);
  r.integer("max_local_repairs", out.max_local_repairs, 0, 100);
  r.range("reweight_factor", out.reweight_factor, 1.0, kBig, true);
  r.integer("max_replans", out.max_replans, 0, 100);
  r.integerList("fallback_block_increments", out.fallback_block_increments, 1, 20, 8);
  r.integerList("fallback_block_divisors", out.fallback_block_divisors, 2, 16, 8);
  r.boolean("curve_shortcut", out.curve_shortcut);
  // Multiples of the minimum turning radius.
  r.numberList("curve_radius_factors", out.curve_radius_factors, 1.0, 100.0, false, 16, true);
  r.range("curve_waypoint_spacing_m", out.curve_waypoint_spacing_m, 0.05, 10.0);
  r.boolean("curve_exact_tangents", out.curve_exact_tangents);
  r.range("curve_final_straight_m", out.curve_final_straight_m, 0.0, 1000.0);
  r.range("curve_final_straight_worth", out.curve_final_straight_worth, 0.0, 1.0);
  r.range("curve_cost_slack_m", out.curve_cost_slack_m, 0.0, kBig);
  r.range("curve_clearance_margin_m", out.curve_clearance_margin_m, 0.0, 10.0);
  r.boolean("hybrid_fallback", out.hybrid_fallback);
  if (r.has("hybrid")) {
    const Fields h(r.child("hybrid"), source, r.name("hybrid"));
    h.onlyKeys({"cell_m", "headings", "step_m", "max_expansions", "max_time_s", "refinements",
                "refinement_factor", "heuristic_weight", "approach_max_m"});
    HybridSearchConfig& hc = out.hybrid;
    h.range("cell_m", hc.cell_m, 0.01, 100.0);
    h.integer("headings", hc.headings, 8, 1440);
    h.range("step_m", hc.step_m, 0.01, 100.0);
    h.integer("max_expansions", hc.max_expansions, 1, 100'000'000);
    h.range("max_time_s", hc.max_time_s, 0.0, 3600.0, true);
    h.integer("refinements", hc.refinements, 0, 10);
    h.range("refinement_factor", hc.refinement_factor, 0.0, 0.999, true);
    h.range("heuristic_weight", hc.heuristic_weight, 1.0, 10.0);
    h.range("approach_max_m", hc.approach_max_m, 0.0, 1000.0);
  }
  t = out;
}

void readPlannerConfig(const YAML::Node& node, const std::string& source, PlannerConfig& c,
                       TrajectoryConfig* trajectory, const std::string& prefix) {
  const Fields r(node, source, prefix);
  r.onlyKeys({"block_size_cells", "growth_cells", "safety_margin", "backward_factor", "turn_cost",
              "gear_change_cost", "approach_distance", "allow_backward",
              "trivial_opening_angle_deg", "max_expansions", "max_time_s", "budget_check_interval",
              "time_budget_s", "strategies", "trajectory"});
  PlannerConfig out = c;
  r.integer("block_size_cells", out.block_size_cells, 1, 1000);
  r.integer("growth_cells", out.growth_cells, 0, 1000);
  r.range("safety_margin", out.safety_margin, 0.0, 10.0);
  r.range("backward_factor", out.backward_factor, 1.0, kBig);
  r.range("turn_cost", out.turn_cost, 0.0, kBig);
  r.range("gear_change_cost", out.gear_change_cost, 0.0, kBig);
  r.range("approach_distance", out.approach_distance, 0.0, 1000.0);
  r.boolean("allow_backward", out.allow_backward);
  r.range("trivial_opening_angle_deg", out.trivial_opening_angle_deg, 0.0, 90.0);
  r.integer("max_expansions", out.max_expansions, 1, 100'000'000);
  r.range("max_time_s", out.max_time_s, 0.0, 3600.0, true);
  r.integer("budget_check_interval", out.budget_check_interval, 1, 1'000'000'000);
  r.range("time_budget_s", out.time_budget_s, 0.0, 3600.0, true);
  if (r.has("strategies")) {
    const YAML::Node list = r.child("strategies");
    const std::string expected =
        "expected a list of strategies, each at most once, from: lattice, hybrid_search, "
        "finer_blocks, "
        "coarser_blocks, analytic_shot, rotated_heading";
    if (!list.IsSequence() || list.size() == 0) r.fail("strategies", expected);
    out.strategies.clear();
    for (const auto& e : list) {
      const auto kind = e.IsScalar() ? strategyKindFromString(e.Scalar()) : std::nullopt;
      if (!kind ||
          std::find(out.strategies.begin(), out.strategies.end(), *kind) != out.strategies.end())
        r.fail("strategies",
               expected + (e.IsScalar() ? ", got " + detail::quote(e.Scalar()) : std::string()));
      out.strategies.push_back(*kind);
    }
  }
  if (r.has("trajectory")) {
    if (!trajectory) r.fail("trajectory", "not accepted here (planner settings only)");
    readTrajectoryConfig(r.child("trajectory"), source, *trajectory, r.name("trajectory"));
  }
  c = out;
}

/// The keys a vehicle file must give unless it says `defaults: thor`.
constexpr const char* kVehicleKeys[] = {"wheelbase",
                                        "max_steering_deg",
                                        "length_front",
                                        "length_rear",
                                        "width",
                                        "max_speed_forward",
                                        "max_speed_backward",
                                        "max_acceleration",
                                        "max_steering_rate_deg",
                                        "steering_dead_time",
                                        "steering_time_constant",
                                        "speed_time_constant"};

VehicleParams loadVehicleFile(const std::string& path) {
  return parseVehicleFile(readFileBytes(path, file_limits::kSettings), path);
}

VehicleParams parseVehicleFile(const std::string& text, const std::string& path) {
  const YAML::Node doc = detail::loadYaml(text, path);
  const Fields f(doc, path, "");  // an empty file is an empty mapping: every key is missing
  VehicleParams v;
  readVehicle(doc, path, v);  // unknown keys and bad values first: a typo explains a missing key
  if (f.has("defaults")) {
    const YAML::Node d = f.child("defaults");
    if (!d.IsScalar() || d.Scalar() != "thor")
      f.fail("defaults", "the only defaults are 'thor' (the built-in machine)");
    return v;
  }
  std::string missing;
  for (const char* k : kVehicleKeys)
    if (!f.has(k)) missing += (missing.empty() ? "" : ", ") + std::string(k);
  if (!missing.empty())
    throw InputError(
        path, "missing required key(s) " + missing +
                  " (give every key, or 'defaults: thor' to take Thor's values for the rest)");
  return v;
}

PlannerConfig loadPlannerConfigFile(const std::string& path) {
  PlannerConfig c;
  readPlannerConfig(loadFile(path), path, c, nullptr);
  return c;
}

void loadPlannerSettingsFile(const std::string& path, PlannerConfig& config,
                             TrajectoryConfig& trajectory) {
  readPlannerConfig(loadFile(path), path, config, &trajectory);
}

void parsePlannerSettings(const std::string& text, const std::string& source, PlannerConfig& config,
                          TrajectoryConfig& trajectory) {
  readPlannerConfig(detail::loadYaml(text, source), source, config, &trajectory);
}

}  // namespace sitenav
