#pragma once
// The JSON Schemas of the Foxglove message types sitenav logs, and the JSON of their parts
// (internal to sitenav_io; docs/FORMATS.md, "MCAP logs"). Written from Foxglove's message
// definitions: each schema describes the fields sitenav writes, with Foxglove's type name as
// its title and `contentEncoding: base64` on byte fields (how a JSON reader finds them).
#include <nlohmann/json.hpp>
#include <string>

#include "sitenav/core/pose.hpp"

namespace sitenav::io::foxglove {

using nlohmann::json;

/// foxglove.Grid, foxglove.SceneUpdate, foxglove.FrameTransform, foxglove.PoseInFrame,
/// foxglove.Odometry, foxglove.Log: the schema of `name` (one of these).
json schema(const std::string& name);

/// {sec, nsec} of `t` [s] (>= 0).
json time(double t);
/// foxglove.Pose of a planar pose at height z: position and the yaw as a quaternion.
json pose(double x, double y, double yaw, double z = 0.0);
json color(double r, double g, double b, double a = 1.0);
/// A foxglove.SceneEntity with every primitive list present (empty unless filled later).
json entity(const std::string& id, double t, const std::string& frame_id);
/// A foxglove.CubePrimitive: a box centred at (x, y, z) with heading yaw.
json cube(double x, double y, double yaw, double length, double width, double height,
          const json& colour, double z);
/// Base64 (RFC 4648) of bytes, for the byte fields of JSON-encoded messages.
std::string base64(const std::string& bytes);

}  // namespace sitenav::io::foxglove
