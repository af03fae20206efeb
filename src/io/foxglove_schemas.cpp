#include "foxglove_schemas.hpp"

#include <cmath>
#include <stdexcept>

namespace sitenav::io::foxglove {
namespace {

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}, {"minimum", 0}}; }
json string() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }

json object(const std::string& title, json properties) {
  json required = json::array();
  for (const auto& [key, value] : properties.items()) required.push_back(key);
  return {{"title", title},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", std::move(required)}};
}

json arrayOf(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

json timeSchema() {
  json t = object("time", {{"sec", integer()}, {"nsec", integer()}});
  t["properties"]["nsec"]["maximum"] = 999999999;
  return t;
}
json vector3() {
  return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}});
}
json quaternion() {
  return object("foxglove.Quaternion",
                {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json poseSchema() {
  return object("foxglove.Pose", {{"position", vector3()}, {"orientation", quaternion()}});
}
json colorSchema() {
  return object("foxglove.Color",
                {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}

json sceneUpdate() {
  const json cubeSchema =
      object("foxglove.CubePrimitive",
             {{"pose", poseSchema()}, {"size", vector3()}, {"color", colorSchema()}});
  json line =
      object("foxglove.LinePrimitive", {{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}},
                                        {"pose", poseSchema()},
                                        {"thickness", number()},
                                        {"scale_invariant", boolean()},
                                        {"points", arrayOf(vector3())},
                                        {"color", colorSchema()},
                                        {"colors", arrayOf(colorSchema())},
                                        {"indices", arrayOf(integer())}});
  const json text = object("foxglove.TextPrimitive", {{"pose", poseSchema()},
                                                      {"billboard", boolean()},
                                                      {"font_size", number()},
                                                      {"scale_invariant", boolean()},
                                                      {"color", colorSchema()},
                                                      {"text", string()}});
  json entity =
      object("foxglove.SceneEntity",
             {{"timestamp", timeSchema()},
              {"frame_id", string()},
              {"id", string()},
              {"lifetime", object("duration", {{"sec", integer()}, {"nsec", integer()}})},
              {"frame_locked", boolean()},
              {"metadata",
               arrayOf(object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}}))},
              {"cubes", arrayOf(cubeSchema)},
              {"lines", arrayOf(line)},
              {"texts", arrayOf(text)}});
  for (const char* unused : {"arrows", "spheres", "cylinders", "triangles", "models"})
    entity["properties"][unused] = {{"type", "array"}};  // always empty in sitenav's logs
  const json deletion =
      object("foxglove.SceneEntityDeletion", {{"timestamp", timeSchema()},
                                              {"type", {{"type", "integer"}, {"enum", {0, 1}}}},
                                              {"id", string()}});
  return object("foxglove.SceneUpdate",
                {{"deletions", arrayOf(deletion)}, {"entities", arrayOf(entity)}});
}

json grid() {
  const json field = object("foxglove.PackedElementField",
                            {{"name", string()}, {"offset", integer()}, {"type", integer()}});
  return object("foxglove.Grid",
                {{"timestamp", timeSchema()},
                 {"frame_id", string()},
                 {"pose", poseSchema()},
                 {"column_count", integer()},
                 {"cell_size", object("foxglove.Vector2", {{"x", number()}, {"y", number()}})},
                 {"row_stride", integer()},
                 {"cell_stride", integer()},
                 {"fields", arrayOf(field)},
                 {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}});
}

}  // namespace

json schema(const std::string& name) {
  if (name == "foxglove.Grid") return grid();
  if (name == "foxglove.SceneUpdate") return sceneUpdate();
  if (name == "foxglove.FrameTransform")
    return object(name, {{"timestamp", timeSchema()},
                         {"parent_frame_id", string()},
                         {"child_frame_id", string()},
                         {"translation", vector3()},
                         {"rotation", quaternion()}});
  if (name == "foxglove.PoseInFrame")
    return object(name,
                  {{"timestamp", timeSchema()}, {"frame_id", string()}, {"pose", poseSchema()}});
  if (name == "foxglove.Odometry") {
    json covariance = arrayOf(number());
    covariance["minItems"] = covariance["maxItems"] = 36;
    return object(name, {{"timestamp", timeSchema()},
                         {"frame_id", string()},
                         {"body_frame_id", string()},
                         {"pose", poseSchema()},
                         {"pose_covariance", std::move(covariance)}});
  }
  if (name == "foxglove.Log") {
    json level = {{"type", "integer"}, {"enum", {0, 1, 2, 3, 4, 5}}};
    return object(name, {{"timestamp", timeSchema()},
                         {"level", std::move(level)},
                         {"message", string()},
                         {"name", string()},
                         {"file", string()},
                         {"line", integer()}});
  }
  throw std::invalid_argument("foxglove::schema: no schema " + name);
}

json time(double t) {
  const double whole = std::floor(std::max(t, 0.0));
  auto nsec = static_cast<long long>(std::llround((std::max(t, 0.0) - whole) * 1e9));
  auto sec = static_cast<long long>(whole);
  if (nsec >= 1'000'000'000) ++sec, nsec -= 1'000'000'000;
  return {{"sec", sec}, {"nsec", nsec}};
}

json pose(double x, double y, double yaw, double z) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation",
           {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(0.5 * yaw)}, {"w", std::cos(0.5 * yaw)}}}};
}

json color(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json entity(const std::string& id, double t, const std::string& frame_id) {
  json e = {{"timestamp", time(t)},
            {"frame_id", frame_id},
            {"id", id},
            {"lifetime", {{"sec", 0}, {"nsec", 0}}},  // until replaced
            {"frame_locked", false},
            {"metadata", json::array()}};
  for (const char* list :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[list] = json::array();
  return e;
}

json cube(double x, double y, double yaw, double length, double width, double height,
          const json& colour, double z) {
  return {{"pose", pose(x, y, yaw, z)},
          {"size", {{"x", length}, {"y", width}, {"z", height}}},
          {"color", colour}};
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 0x3F] : '=';
  }
  return out;
}

}  // namespace sitenav::io::foxglove
