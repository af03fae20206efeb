#include "sitenav/io/result_json.hpp"

#include <cmath>
#include <fstream>

#include "sitenav/io/error.hpp"

namespace sitenav::io {

namespace {
/// JSON has no NaN/inf: write null rather than an invalid file.
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json consistencyJson(const SimResult& r) {
  if (r.consistency_samples <= 0) return nlohmann::json(nullptr);
  return num(static_cast<double>(r.consistency_inside) /
             static_cast<double>(r.consistency_samples));
}

nlohmann::json runFieldsJson(const SimResult& r) {
  nlohmann::json j;
  j["status"] = toString(r.status);
  j["message"] = r.message;
  j["abort_reason"] = toString(r.abort_reason);
  j["final_position_error_m"] = num(r.final_position_error_m);
  j["final_heading_error_deg"] = num(r.final_heading_error_deg);
  j["rms_lateral_error_m"] = num(r.rms_lateral_error_m);
  j["max_lateral_error_m"] = num(r.max_lateral_error_m);
  j["min_clearance_m"] = num(r.min_clearance_m);
  j["duration_s"] = num(r.duration_s);
  j["distance_m"] = num(r.distance_m);
  j["planning_time_ms"] = num(r.planning_time_ms);
  j["segments_driven"] = r.segments_driven;
  j["corrections"] = r.corrections;
  j["uncertain_wait_s"] = num(r.uncertain_wait_s);
  j["consistency_2sigma"] = consistencyJson(r);
  j["replans"] = r.replans;
  j["wait_s"] = num(r.wait_s);
  j["events_seen"] = r.events_seen;
  j["mover_contacts"] = r.mover_contacts;
  nlohmann::json recs = nlohmann::json::array();
  for (const ReplanRecord& x : r.replan_records)
    recs.push_back({{"t", num(x.t)},
                    {"reason", toString(x.cause)},
                    {"planning_time_ms", num(x.planning_time_ms)},
                    {"ok", x.ok},
                    {"rejoined", x.rejoined}});
  j["replan_records"] = std::move(recs);
  j["collision"] = nullptr;
  if (r.collision) {
    const CollisionRecord& c = *r.collision;
    j["collision"] = {{"t", num(c.t)},          {"x", num(c.pose.x)},       {"y", num(c.pose.y)},
                      {"yaw", num(c.pose.yaw)}, {"with", toString(c.with)}, {"index", c.index}};
  }
  nlohmann::json yields = nlohmann::json::array();
  for (const YieldRecord& y : r.yield_records) {
    nlohmann::json hold = nullptr;
    if (y.hold_pose) hold = {num(y.hold_pose->x), num(y.hold_pose->y), num(y.hold_pose->yaw)};
    yields.push_back({{"t_start", num(y.t_start)},
                      {"t_end", num(y.t_end)},
                      {"mover", y.mover},
                      {"hold_pose", std::move(hold)},
                      {"reason", toString(y.reason)}});
  }
  j["yield_records"] = std::move(yields);
  j["closest_mover_approach"] = nullptr;
  if (r.closest_mover_approach.mover >= 0)
    j["closest_mover_approach"] = {{"t", num(r.closest_mover_approach.t)},
                                   {"distance_m", num(r.closest_mover_approach.distance_m)},
                                   {"mover", r.closest_mover_approach.mover}};
  j["blocked_by_mover"] =
      r.blocked_by_mover >= 0 ? nlohmann::json(r.blocked_by_mover) : nlohmann::json(nullptr);
  j["final_pose"] = {num(r.final_pose.x), num(r.final_pose.y), num(r.final_pose.yaw)};
  j["final_estimate"] = {num(r.final_estimate.x), num(r.final_estimate.y),
                         num(r.final_estimate.yaw)};
  return j;
}

nlohmann::json resultJson(const SimResult& r, bool with_trace) {
  nlohmann::json j = runFieldsJson(r);
  if (with_trace) {
    nlohmann::json trace = nlohmann::json::array();
    for (const TraceRow& t : r.trace)
      trace.push_back({num(t.t), num(t.x), num(t.y), num(t.yaw), num(t.v), num(t.steer)});
    j["trace"] = std::move(trace);
    nlohmann::json est = nlohmann::json::array();
    for (const Pose2& p : r.estimates) est.push_back({num(p.x), num(p.y), num(p.yaw)});
    j["estimates"] = std::move(est);
  }
  return j;
}

void writeResultJson(const std::string& path, const SimResult& result, bool with_trace) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  out << resultJson(result, with_trace).dump(2) << '\n';
  if (!out) throw InputError(path, "write failed");
}

}  // namespace sitenav::io
