#include "sitenav/io/foxglove_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "foxglove_schemas.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/mcap_writer.hpp"
#include "sitenav/navigation/site_changes.hpp"

namespace sitenav::io {
namespace {

using foxglove::json;

// The topics, in channel order, and their Foxglove types.
const std::pair<const char*, const char*> kTopics[] = {
    {"/map", "foxglove.Grid"},          {"/plan", "foxglove.SceneUpdate"},
    {"/tf", "foxglove.FrameTransform"}, {"/machine", "foxglove.PoseInFrame"},
    {"/estimate", "foxglove.Odometry"}, {"/movers", "foxglove.SceneUpdate"},
    {"/boxes", "foxglove.SceneUpdate"}, {"/events", "foxglove.Log"}};
enum Topic { kMap, kPlan, kTf, kMachine, kEstimate, kMovers, kBoxes, kEvents };

constexpr const char* kMapFrame = "map";
constexpr const char* kBaseFrame = "base_link";  // the rear axle, x forward

// Foxglove log levels.
constexpr int kInfo = 2, kWarning = 3, kError = 4;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// A log being built: messages of every topic, written in time order by finish(). Each topic
/// (and each kind of event) is one small function: adding one is adding a function.
class FoxgloveLog {
 public:
  // Chunks of 256 KiB: a viewer seeking into a long run reads little more than it shows.
  explicit FoxgloveLog(const std::string& path) : writer_(path, "", std::size_t{256} << 10) {
    for (const auto& [topic, type] : kTopics) {
      const std::uint16_t schema =
          writer_.addSchema(type, "jsonschema", foxglove::schema(type).dump());
      channels_.push_back(writer_.addChannel(schema, topic, "json"));
    }
  }

  void map(const GridMap& m) {
    std::string cells(static_cast<std::size_t>(m.width()) * m.height(), '\0');
    for (std::size_t k = 0; k < cells.size(); ++k)
      cells[k] = m.data()[k] ? 100 : 0;  // row 0 = bottom
    add(kMap, 0.0,
        {{"timestamp", foxglove::time(0.0)},
         {"frame_id", kMapFrame},
         {"pose", foxglove::pose(m.origin().x(), m.origin().y(), 0.0)},
         {"column_count", m.width()},
         {"cell_size", {{"x", m.resolution()}, {"y", m.resolution()}}},
         {"row_stride", m.width()},
         {"cell_stride", 1},
         {"fields", {{{"name", "occupancy"}, {"offset", 0}, {"type", 1}}}},  // UINT8
         {"data", foxglove::base64(cells)}});
  }

  void plan(double t, const PlanResult& r, const VehicleParams& v, const Pose2& start,
            const Pose2& goal) {
    json e = foxglove::entity("plan", t, kMapFrame);
    for (const TrajectorySegment& seg : r.trajectory.segments()) {  // a line per gear segment
      const bool fwd = seg.direction == Gear::Forward;
      json line = {
          {"type", 0},
          {"pose", foxglove::pose(0, 0, 0)},
          {"thickness", 0.1},
          {"scale_invariant", false},
          {"points", json::array()},
          {"color", fwd ? foxglove::color(0.1, 0.3, 0.95) : foxglove::color(0.9, 0.1, 0.1)},
          {"colors", json::array()},
          {"indices", json::array()}};
      for (const TrajectorySample& s : Trajectory({seg}).sample(0.25))
        line["points"].push_back({{"x", s.pose.x}, {"y", s.pose.y}, {"z", 0.05}});
      e["lines"].push_back(std::move(line));
    }
    for (const PathSegment& seg : r ? r.segments : std::vector<PathSegment>{})
      for (const Pose2& w : seg.waypoints)
        e["cubes"].push_back(footprint(w, v,
                                       seg.direction == Gear::Forward
                                           ? foxglove::color(0.1, 0.3, 0.95, 0.25)
                                           : foxglove::color(0.9, 0.1, 0.1, 0.25)));
    e["cubes"].push_back(footprint(start, v, foxglove::color(0.3, 0.3, 0.3, 0.5)));
    e["cubes"].push_back(footprint(goal, v, foxglove::color(0.6, 0.1, 0.8, 0.5)));
    json machine = foxglove::entity("machine", t, kBaseFrame);  // follows /tf
    machine["frame_locked"] = true;
    machine["cubes"].push_back(foxglove::cube(0.5 * (v.length_front - v.length_rear), 0.0, 0.0,
                                              v.length(), v.width, 1.0,
                                              foxglove::color(0.1, 0.6, 0.2, 0.8), 0.5));
    add(kPlan, t, {{"deletions", json::array()}, {"entities", {std::move(e), std::move(machine)}}});
  }

  void truePose(double t, const Pose2& p) {
    add(kTf, t,
        {{"timestamp", foxglove::time(t)},
         {"parent_frame_id", kMapFrame},
         {"child_frame_id", kBaseFrame},
         {"translation", {{"x", p.x}, {"y", p.y}, {"z", 0.0}}},
         {"rotation", foxglove::pose(0, 0, p.yaw)["orientation"]}});
    add(kMachine, t,
        {{"timestamp", foxglove::time(t)},
         {"frame_id", kMapFrame},
         {"pose", foxglove::pose(p.x, p.y, p.yaw)}});
  }

  void estimate(double t, const Pose2& p, const Eigen::Matrix3d& cov) {
    // (x, y, z, roll, pitch, yaw), row-major: the planar covariance in rows/columns 0, 1, 5.
    std::vector<double> c(36, 0.0);
    const int idx[3] = {0, 1, 5};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c[static_cast<std::size_t>(6 * idx[i] + idx[j])] = cov(i, j);
    add(kEstimate, t,
        {{"timestamp", foxglove::time(t)},
         {"frame_id", kMapFrame},
         {"body_frame_id", "base_link_estimate"},
         {"pose", foxglove::pose(p.x, p.y, p.yaw)},
         {"pose_covariance", c}});
  }

  void movers(double t, const std::vector<MoverState>& movers) {
    json entities = json::array();
    for (std::size_t i = 0; i < movers.size(); ++i) {
      const OrientedBox& b = movers[i].box;
      json e = foxglove::entity("mover/" + std::to_string(i), t, kMapFrame);
      e["cubes"].push_back(foxglove::cube(b.centre.x(), b.centre.y(), b.yaw, 2 * b.half_length,
                                          2 * b.half_width, 2.5,
                                          foxglove::color(1.0, 0.55, 0.0, 0.85), 1.25));
      entities.push_back(std::move(e));
    }
    add(kMovers, t, {{"deletions", json::array()}, {"entities", std::move(entities)}});
  }

  void box(const SiteEvent& ev) {
    const std::string id = "box/" + std::to_string(ev.box_id);
    json update = {{"deletions", json::array()}, {"entities", json::array()}};
    if (ev.add) {
      json e = foxglove::entity(id, ev.t, kMapFrame);
      e["cubes"].push_back(foxglove::cube(ev.box.x, ev.box.y, ev.box.yaw, ev.box.length,
                                          ev.box.width, 2.0, foxglove::color(0.45, 0.3, 0.15, 0.9),
                                          1.0));
      update["entities"].push_back(std::move(e));
    } else {
      update["deletions"].push_back({{"timestamp", foxglove::time(ev.t)}, {"type", 0}, {"id", id}});
    }
    add(kBoxes, ev.t, std::move(update));
    event(ev.t, kInfo,
          "box " + std::to_string(ev.box_id) +
              (ev.add ? fmt(" added at (%.2f, %.2f)", ev.box.x, ev.box.y) : " removed"));
  }

  void event(double t, int level, const std::string& text) {
    add(kEvents, t,
        {{"timestamp", foxglove::time(t)},
         {"level", level},
         {"message", text},
         {"name", "sitenav"},
         {"file", ""},
         {"line", 0}});
  }

  void finish() {
    std::stable_sort(messages_.begin(), messages_.end(),
                     [](const Message& a, const Message& b) { return a.t < b.t; });
    for (const Message& m : messages_) writer_.write(channels_[m.topic], m.t, m.data);
    writer_.finish();
  }

 private:
  struct Message {
    std::uint64_t t;
    int topic;
    std::string data;
  };
  void add(Topic topic, double t, const json& message) {
    const auto ns = static_cast<std::uint64_t>(std::llround(std::max(t, 0.0) * 1e9));
    messages_.push_back({ns, topic, message.dump()});
  }
  static json footprint(const Pose2& p, const VehicleParams& v, const json& colour) {
    const double mid = 0.5 * (v.length_front - v.length_rear);  // the rectangle's centre ahead
    return foxglove::cube(p.x + mid * std::cos(p.yaw), p.y + mid * std::sin(p.yaw), p.yaw,
                          v.length(), v.width, 0.05, colour, 0.025);
  }

  McapWriter writer_;
  std::vector<std::uint16_t> channels_;
  std::vector<Message> messages_;
};

PlanResult planOf(const Trajectory& t) {
  PlanResult p;
  p.status = PlanStatus::Ok;
  p.trajectory = t;
  return p;
}

std::string planText(const PlanResult& r) {
  return std::string("plan: ") + toString(r.status) + " (" + toString(r.reason) + "): " + r.message;
}

// The replans, the Navigator's state changes and the outcome of a run as /events.
void runEvents(FoxgloveLog& log, const SimResult& run, double t_end) {
  for (const ReplanRecord& rr : run.replan_records)
    log.event(rr.t, rr.ok ? kInfo : kWarning,
              "replan (" + std::string(toString(rr.cause)) + "): " + (rr.ok ? "ok" : "no plan") +
                  fmt(" in %.1f ms", rr.planning_time_ms) +
                  (rr.rejoined ? ", rejoins the plan" : ""));
  for (std::size_t i = 1; i < run.nav_states.size(); ++i) {  // each change of the Navigator's
    const auto& [t, state] = run.nav_states[i];              // state after the first
    log.event(t, state == "waiting" || state == "yielding" ? kWarning : kInfo,
              "navigation: " + state + " (was " + run.nav_states[i - 1].second + ")");
  }
  const bool good = run.status == SimStatus::Reached;
  log.event(t_end, good ? kInfo : kError,
            std::string("simulate: ") + toString(run.status) + ": " + run.message +
                fmt(" (final error %.3f m, %.2f deg)", run.final_position_error_m,
                    run.final_heading_error_deg));
}

}  // namespace

void writePlanMcap(const std::string& path, const PlanningMap& site, const PlanResult& plan,
                   const Pose2& start, const Pose2& goal) {
  FoxgloveLog log(path);
  log.map(site.original());
  log.plan(0.0, plan, site.vehicle(), start, goal);
  log.truePose(0.0, start);
  log.event(0.0, plan ? kInfo : kError, planText(plan));
  log.finish();
}

void writeRunMcap(const std::string& path, const Scenario& sc, const PreparedRun& prepared,
                  const SimResult& run) {
  if (run.trace.empty() && run.status != SimStatus::NoPath)
    throw InputError(path, "the run has no trace to log (one run with its trace only)");
  FoxgloveLog log(path);
  log.map(prepared.planning_map->original());
  // A changing site: the Navigator's plans, the first (when it planned at once) at 0 and each
  // replan's at its time; a static site: the scenario's plan.
  const auto ok_replans = static_cast<std::size_t>(std::count_if(
      run.replan_records.begin(), run.replan_records.end(), [](const auto& r) { return r.ok; }));
  const bool navigated = prepared.navigation != nullptr;
  const bool first_driven = navigated && run.plans.size() > ok_replans;
  log.plan(0.0, first_driven ? planOf(run.plans.front()) : prepared.plan, sc.vehicle, sc.start,
           sc.goal);
  log.event(0.0, prepared.plan ? kInfo : kError, planText(prepared.plan));
  std::size_t next = first_driven ? 1 : 0;
  for (const ReplanRecord& rr : run.replan_records)
    if (navigated && rr.ok && next < run.plans.size())
      log.plan(rr.t, planOf(run.plans[next++]), sc.vehicle, sc.start, sc.goal);
  for (std::size_t i = 0; i < run.trace.size(); ++i) {
    const TraceRow& row = run.trace[i];
    log.truePose(row.t, {row.x, row.y, row.yaw});
    if (i < run.estimates.size())
      log.estimate(row.t, run.estimates[i],
                   i < run.estimate_covariances.size() ? run.estimate_covariances[i]
                                                       : Eigen::Matrix3d::Zero().eval());
    if (!sc.dynamics.movers.empty()) {
      std::vector<MoverState> movers;
      for (const Mover& m : sc.dynamics.movers) movers.push_back(moverAt(m, row.t));
      log.movers(row.t, movers);
    }
  }
  const double t_end = run.trace.empty() ? 0.0 : run.trace.back().t;
  for (const SiteEvent& ev : sc.dynamics.events)
    if (ev.t <= t_end) log.box(ev);
  runEvents(log, run, t_end);
  log.finish();
}

std::vector<FoxgloveTopic> foxgloveTopics() {
  std::vector<FoxgloveTopic> out;
  for (const auto& [topic, type] : kTopics)
    out.push_back({topic, type, foxglove::schema(type).dump()});
  return out;
}

}  // namespace sitenav::io
