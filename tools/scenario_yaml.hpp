#pragma once
// Writing generated scenarios as YAML (tools only): a pose node and the template with its map
// and poses put in, emitted with full precision so that `sitenav simulate` drives the same run.
#include <yaml-cpp/yaml.h>

#include <string>

#include "sitenav/core/pose.hpp"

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

}  // namespace sitenav::tools
