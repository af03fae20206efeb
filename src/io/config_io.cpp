#include "sitenav/io/config_io.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>

#include "sitenav/io/error.hpp"

namespace sitenav {
namespace {

// Typed reading of one YAML mapping; every error names the source and the key.
class Reader {
 public:
  Reader(const YAML::Node& node, const std::string& source, std::string prefix)
      : node_(node), source_(source), prefix_(std::move(prefix)) {
    if (!node_ || node_.IsNull()) return;  // an empty file/mapping overrides nothing
    if (!node_.IsMap())
      throw InputError(source_, (prefix_.empty() ? std::string("top level") : prefix_) +
                                    ": expected a mapping of keys");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(source_, "key '" + name(key) + "': " + what);
  }
  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void onlyKeys(std::initializer_list<const char*> allowed) const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw InputError(source_, "unknown key '" + name(k) + "' (expected one of: " + list + ")");
      }
    }
  }
  bool has(const char* key) const { return node_ && node_.IsMap() && node_[key]; }
  YAML::Node child(const char* key) const { return node_[key]; }
  double number(const char* key) const {
    const YAML::Node v = node_[key];
    if (!v.IsScalar()) fail(key, "expected a number");
    double d = 0.0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + v.Scalar() + "'");
    }
    if (!std::isfinite(d)) fail(key, "must be finite, got '" + v.Scalar() + "'");
    return d;
  }
  void real(const char* key, double& out, double lo, double hi, bool lo_open, const char* rule) const {
    if (!has(key)) return;
    const double d = number(key);
    if ((lo_open ? d <= lo : d < lo) || d > hi)
      fail(key, std::string("must be ") + rule + ", got " + node_[key].Scalar());
    out = d;
  }
  void positive(const char* key, double& out) const {
    real(key, out, 0.0, std::numeric_limits<double>::max(), true, "> 0");
  }
  /// An optional setting: left as it is when the key is absent.
  void nonNegative(const char* key, std::optional<double>& out) const {
    if (!has(key)) return;
    double d = 0.0;
    nonNegative(key, d);
    out = d;
  }
  void nonNegative(const char* key, double& out) const {
    real(key, out, 0.0, std::numeric_limits<double>::max(), false, ">= 0");
  }
  void angleDeg(const char* key, double& rad, double lo, double hi, const char* rule) const {
    double deg = rad2deg(rad);
    real(key, deg, lo, hi, true, rule);
    rad = deg2rad(deg);
  }
  long long integer(const char* key, long long lo, long long hi) const {
    const double d = number(key);
    if (d != std::floor(d) || d < double(lo) || d > double(hi))
      fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got " + node_[key].Scalar());
    return static_cast<long long>(d);
  }
  void integer(const char* key, int& out, int lo, int hi) const {
    if (has(key)) out = static_cast<int>(integer(key, lo, hi));
  }
  void integer(const char* key, std::size_t& out, long long lo, long long hi) const {
    if (has(key)) out = static_cast<std::size_t>(integer(key, lo, hi));
  }
  void boolean(const char* key, bool& out) const {
    if (!has(key)) return;
    const YAML::Node v = node_[key];
    bool b = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) fail(key, "expected true or false");
    out = b;
  }

 private:
  YAML::Node node_;
  const std::string& source_;
  std::string prefix_;
};

YAML::Node loadFile(const std::string& path, const char* what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, std::string("cannot open the ") + what + " file");
  } catch (const YAML::Exception& e) {
    throw InputError(path, std::string("not valid YAML: ") + e.what());
  }
}

}  // namespace

void readVehicle(const YAML::Node& node, const std::string& source, VehicleParams& v) {
  const Reader r(node, source, "");
  r.onlyKeys({"wheelbase", "max_steering_deg", "length_front", "length_rear", "width",
              "max_speed_forward", "max_speed_backward", "max_acceleration",
              "max_steering_rate_deg", "steering_dead_time", "steering_time_constant",
              "speed_time_constant"});
  VehicleParams out = v;
  r.positive("wheelbase", out.wheelbase);
  r.angleDeg("max_steering_deg", out.max_steering, 0.0, 89.0, "in (0, 89]");
  r.nonNegative("length_front", out.length_front);
  r.nonNegative("length_rear", out.length_rear);
  r.positive("width", out.width);
  r.positive("max_speed_forward", out.max_speed_forward);
  r.positive("max_speed_backward", out.max_speed_backward);
  r.positive("max_acceleration", out.max_acceleration);
  r.angleDeg("max_steering_rate_deg", out.max_steering_rate, 0.0, 3600.0, "in (0, 3600]");
  r.nonNegative("steering_dead_time", out.steering_dead_time);
  r.nonNegative("steering_time_constant", out.steering_time_constant);
  r.nonNegative("speed_time_constant", out.speed_time_constant);
  if (!(out.length() > 0.0))
    throw InputError(source, "key 'length_front': the footprint needs a positive length "
                             "(length_front + length_rear > 0)");
  v = out;
}

void readTrajectoryConfig(const YAML::Node& node, const std::string& source, TrajectoryConfig& t) {
  const Reader r(node, source, "trajectory");
  r.onlyKeys({"required_clearance_m", "curvature_margin", "check_spacing_m", "resample_spacing_m",
              "waypoint_spacing_m", "smoothing_lengths_m", "try_paper_waypoints",
              "max_local_repairs", "reweight_factor", "max_replans", "fallback_block_increments",
              "fallback_block_divisors",
              "curve_shortcut", "curve_radius_factors", "curve_waypoint_spacing_m", "curve_exact_tangents",
              "curve_final_straight_m", "curve_final_straight_worth",
              "curve_cost_slack_m", "curve_clearance_margin_m", "hybrid_fallback", "hybrid"});
  TrajectoryConfig out = t;
  r.nonNegative("required_clearance_m", out.required_clearance_m);
  r.real("curvature_margin", out.curvature_margin, 0.0, 1.0, true, "in (0, 1]");
  r.real("check_spacing_m", out.check_spacing_m, 0.0, 1.0, true, "in (0, 1]");
  r.positive("resample_spacing_m", out.resample_spacing_m);
  r.positive("waypoint_spacing_m", out.waypoint_spacing_m);
  if (r.has("smoothing_lengths_m")) {
    const YAML::Node s = r.child("smoothing_lengths_m");
    if (!s.IsSequence()) r.fail("smoothing_lengths_m", "expected a list of lengths in metres");
    out.smoothing_lengths_m.clear();
    for (const auto& e : s) {
      double d = 0.0;
      try {
        d = e.as<double>();
      } catch (const YAML::Exception&) {
        r.fail("smoothing_lengths_m", "expected numbers, got '" + e.Scalar() + "'");
      }
      if (!(std::isfinite(d) && d > 0.0)) r.fail("smoothing_lengths_m", "every length must be > 0");
      out.smoothing_lengths_m.push_back(d);
    }
  }
  r.boolean("try_paper_waypoints", out.try_paper_waypoints);
  r.integer("max_local_repairs", out.max_local_repairs, 0, 100);
  r.real("reweight_factor", out.reweight_factor, 1.0, 1e6, true, "> 1");
  r.integer("max_replans", out.max_replans, 0, 100);
  const auto intList = [&r](const char* key, std::vector<int>& list, int lo, int hi) {
    if (!r.has(key)) return;
    const YAML::Node s = r.child(key);
    if (!s.IsSequence()) r.fail(key, "expected a list of integers");
    list.clear();
    for (const auto& e : s) {
      int k = 0;
      if (!e.IsScalar() || !YAML::convert<int>::decode(e, k) || k < lo || k > hi)
        r.fail(key, "expected integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      list.push_back(k);
    }
  };
  intList("fallback_block_increments", out.fallback_block_increments, 1, 20);
  intList("fallback_block_divisors", out.fallback_block_divisors, 2, 16);
  r.boolean("curve_shortcut", out.curve_shortcut);
  if (r.has("curve_radius_factors")) {
    const YAML::Node s = r.child("curve_radius_factors");
    if (!s.IsSequence() || s.size() == 0)
      r.fail("curve_radius_factors", "expected a non-empty list of factors >= 1");
    out.curve_radius_factors.clear();
    for (const auto& e : s) {
      double d = 0.0;
      if (!e.IsScalar() || !YAML::convert<double>::decode(e, d) || !(std::isfinite(d) && d >= 1.0 && d <= 100.0))
        r.fail("curve_radius_factors", "expected numbers in [1, 100] (multiples of the minimum turning radius)");
      out.curve_radius_factors.push_back(d);
    }
  }
  r.positive("curve_waypoint_spacing_m", out.curve_waypoint_spacing_m);
  r.boolean("curve_exact_tangents", out.curve_exact_tangents);
  r.nonNegative("curve_final_straight_m", out.curve_final_straight_m);
  r.real("curve_final_straight_worth", out.curve_final_straight_worth, 0.0, 1.0, false, "in [0, 1]");
  r.nonNegative("curve_cost_slack_m", out.curve_cost_slack_m);
  r.nonNegative("curve_clearance_margin_m", out.curve_clearance_margin_m);
  r.boolean("hybrid_fallback", out.hybrid_fallback);
  if (r.has("hybrid")) {
    const Reader h(r.child("hybrid"), source, "trajectory.hybrid");
    h.onlyKeys({"cell_m", "headings", "step_m", "max_expansions", "max_time_s", "refinements",
                "refinement_factor"});
    HybridSearchConfig& hc = out.hybrid;
    for (auto [key, value] : {std::pair{"cell_m", &hc.cell_m}, std::pair{"step_m", &hc.step_m}}) {
      if (!h.has(key)) continue;
      double d = 0.0;
      h.positive(key, d);
      *value = d;
    }
    h.integer("headings", hc.headings, 4, 4096);
    h.integer("max_expansions", hc.max_expansions, 1, 4'000'000'000'000LL);
    h.positive("max_time_s", hc.max_time_s);
    h.integer("refinements", hc.refinements, 0, 10);
    h.real("refinement_factor", hc.refinement_factor, 0.0, 0.999, true, "in (0, 1)");
  }
  t = out;
}

void readPlannerConfig(const YAML::Node& node, const std::string& source, PlannerConfig& c,
                       TrajectoryConfig* trajectory) {
  const Reader r(node, source, "");
  r.onlyKeys({"block_size_cells", "growth_cells", "safety_margin", "backward_factor", "turn_cost",
              "gear_change_cost", "approach_distance", "allow_backward", "trivial_opening_angle_deg",
              "max_expansions", "max_time_s", "budget_check_interval", "trajectory"});
  PlannerConfig out = c;
  if (r.has("block_size_cells")) {
    int k = 0;
    r.integer("block_size_cells", k, 1, 1000);
    out.block_size_cells = k;
  }
  if (r.has("growth_cells")) {
    int g = 0;
    r.integer("growth_cells", g, 0, 1000);
    out.growth_cells = g;
  }
  r.nonNegative("safety_margin", out.safety_margin);
  r.real("backward_factor", out.backward_factor, 1.0, 1e6, false, ">= 1");
  r.nonNegative("turn_cost", out.turn_cost);
  r.nonNegative("gear_change_cost", out.gear_change_cost);
  r.nonNegative("approach_distance", out.approach_distance);
  r.boolean("allow_backward", out.allow_backward);
  r.real("trivial_opening_angle_deg", out.trivial_opening_angle_deg, 0.0, 90.0, false, "in [0, 90]");
  r.integer("max_expansions", out.max_expansions, 1, 4'000'000'000'000LL);
  r.positive("max_time_s", out.max_time_s);
  r.integer("budget_check_interval", out.budget_check_interval, 1, 1'000'000'000LL);
  if (r.has("trajectory")) {
    if (!trajectory)
      throw InputError(source, "key 'trajectory': not accepted here (planner settings only)");
    readTrajectoryConfig(r.child("trajectory"), source, *trajectory);
  }
  c = out;
}

VehicleParams loadVehicleFile(const std::string& path) {
  VehicleParams v;
  readVehicle(loadFile(path, "vehicle"), path, v);
  return v;
}

PlannerConfig loadPlannerConfigFile(const std::string& path) {
  PlannerConfig c;
  readPlannerConfig(loadFile(path, "planner configuration"), path, c, nullptr);
  return c;
}

void loadPlannerSettingsFile(const std::string& path, PlannerConfig& config,
                             TrajectoryConfig& trajectory) {
  readPlannerConfig(loadFile(path, "planner configuration"), path, config, &trajectory);
}

}  // namespace sitenav
