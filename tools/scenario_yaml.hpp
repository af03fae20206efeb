#pragma once
// Writing generated scenarios as YAML (tools only): a pose node and the template with its map
// and poses put in, emitted with full precision so that `sitenav simulate` drives the same run.
#include <yaml-cpp/yaml.h>

#include <string>

#include "sitenav/core/pose.hpp"
#include "sitenav/navigation/live_scenarios.hpp"

namespace sitenav::tools {

inline YAML::Node poseNode(const Pose2& p) {
  YAML::Node q;
  q["x"] = p.x;
  q["y"] = p.y;
  q["yaw_deg"] = rad2deg(p.yaw);
  return q;
}

/// A copy of `tmpl` with `map`, `start` and `goal` set.
inline YAML::Node withPoses(const YAML::Node& tmpl, const std::string& map, const Pose2& start,
                            const Pose2& goal) {
  YAML::Node n = YAML::Clone(tmpl);
  n["map"] = map;
  n["start"] = poseNode(start);
  n["goal"] = poseNode(goal);
  return n;
}

inline std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << n;
  return e.c_str();
}

/// The template with the site's poses, map path and dynamics put in, as YAML text (a scenario
/// `sitenav simulate` runs).
inline std::string liveScenarioText(const YAML::Node& tmpl, const LiveScenario& s,
                                    const std::string& map) {
  YAML::Node n = withPoses(tmpl, map, s.start, s.goal);
  YAML::Node events(YAML::NodeType::Sequence);
  for (const SiteEvent& e : s.dynamics.events) {
    YAML::Node ev;
    ev["t"] = e.t;
    if (e.add) {
      YAML::Node b;
      b["x"] = e.box.x;
      b["y"] = e.box.y;
      b["yaw_deg"] = rad2deg(e.box.yaw);
      b["length"] = e.box.length;
      b["width"] = e.box.width;
      ev["add_box"] = b;
    } else {
      ev["remove_box"] = e.box_id;
    }
    events.push_back(ev);
  }
  if (events.size() > 0) n["events"] = events;
  YAML::Node movers(YAML::NodeType::Sequence);
  for (const Mover& m : s.dynamics.movers) {
    YAML::Node y;
    y["length"] = m.length;
    y["width"] = m.width;
    y["speed"] = m.speed;
    y["start_t"] = m.start_t;
    y["loop"] = m.loop;
    if (m.max_speed > 0.0) y["max_speed"] = m.max_speed;
    if (m.plan_known) y["plan_known"] = true;
    YAML::Node path(YAML::NodeType::Sequence);
    for (const Vec2& p : m.path) {
      YAML::Node pt(YAML::NodeType::Sequence);
      pt.push_back(p.x());
      pt.push_back(p.y());
      path.push_back(pt);
    }
    y["path"] = path;
    movers.push_back(y);
  }
  if (movers.size() > 0) n["movers"] = movers;
  return emit(n);
}

}  // namespace sitenav::tools
