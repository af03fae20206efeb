#include "sitenav/io/plan_json.hpp"

#include <cmath>
#include <fstream>

#include "sitenav/io/error.hpp"

namespace sitenav {
namespace {

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json poses(const std::vector<Pose2>& ps) {
  nlohmann::json a = nlohmann::json::array();
  for (const Pose2& p : ps) a.push_back({p.x, p.y, p.yaw});
  return a;
}

}  // namespace

nlohmann::json planToJson(const PlanResult& r, double spacing) {
  if (!(spacing > 0.0) || spacing > 0.25) spacing = 0.25;
  nlohmann::json j;
  j["status"] = toString(r.status);
  j["reason"] = toString(r.reason);
  j["message"] = r.message;
  nlohmann::json segs = nlohmann::json::array();
  nlohmann::json samples = nlohmann::json::array();
  if (r) {
    const auto& ts = r.trajectory.segments();
    // The lattice segments with something to drive correspond one to one to the splines.
    std::vector<const PathSegment*> lat;
    for (const PathSegment& s : r.segments)
      if (s.waypoints.size() >= 2) lat.push_back(&s);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const TrajectorySegment& t = ts[i];
      nlohmann::json s;
      s["direction"] = toString(t.direction);
      s["waypoints"] = poses(lat.size() == ts.size() ? lat[i]->waypoints : t.waypoints);
      nlohmann::json cps = nlohmann::json::array();
      for (const Vec2& c : t.curve.controlPoints()) cps.push_back({c.x(), c.y()});
      s["bspline"] = {
          {"degree", CubicBSpline::degree()}, {"knots", t.curve.knots()}, {"control_points", cps}};
      s["spline_waypoints"] = poses(t.waypoints);
      s["length_m"] = t.curve.length();
      segs.push_back(std::move(s));
    }
    for (const TrajectorySample& p : r.trajectory.sample(spacing)) {
      samples.push_back({{"s", p.s},
                         {"x", p.pose.x},
                         {"y", p.pose.y},
                         {"yaw", p.pose.yaw},
                         {"curvature", p.curvature},
                         {"direction", sign(p.direction)},
                         {"segment", p.segment}});
    }
  } else if (!r.segments.empty()) {
    nlohmann::json ls = nlohmann::json::array();
    for (const PathSegment& s : r.segments)
      ls.push_back({{"direction", toString(s.direction)}, {"waypoints", poses(s.waypoints)}});
    j["lattice_segments"] = ls;
  }
  j["segments"] = segs;
  j["samples"] = samples;
  j["sample_spacing_m"] = spacing;
  const PlanStats& st = r.stats;
  j["stats"] = {{"planning_time_ms", st.planning_time_ms},
                {"strategy", toString(r.strategy)},
                {"expansions", st.expansions},
                {"length_m", st.length_m},
                {"direction_changes", st.direction_changes},
                {"max_abs_curvature", num(st.max_abs_curvature)},
                {"min_clearance_m", num(st.min_clearance_m)},
                {"trivial", st.trivial},
                {"curves", st.curves},
                {"analytic_shot", st.analytic_shot},
                {"hybrid_search", st.hybrid_search},
                {"path_cost", st.path_cost},
                {"repairs", st.repairs},
                {"smoothed_segments", st.smoothed_segments},
                {"local_repairs", st.local_repairs},
                {"lattice_cost", st.lattice_cost},
                {"block_size_cells", st.block_size_cells},
                {"curvature_limit", num(r.check.curvature_limit)},
                {"required_clearance_m", r.check.required_clearance_m}};
  return j;
}

std::string planJsonText(const PlanResult& r, double spacing) {
  return planToJson(r, spacing).dump(1) + '\n';
}

void writePlanJson(const std::string& path, const PlanResult& r, double spacing) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write the plan file");
  out << planJsonText(r, spacing);
  if (!out) throw InputError(path, "error while writing the plan file");
}

}  // namespace sitenav
