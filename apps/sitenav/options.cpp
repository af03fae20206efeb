#include <cmath>
#include <sstream>

#include "commands.hpp"
#include "sitenav/io/error.hpp"

namespace sitenav::cli {

std::vector<double> parseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw InputError(option, "'" + item + "' is not a number in '" + text + "'");
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size()) throw InputError(option, "'" + item + "' is not a number in '" + text + "'");
    if (!std::isfinite(v)) throw InputError(option, "'" + item + "' is not finite");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',') throw InputError(option, "trailing comma in '" + text + "'");
  return out;
}

Vec2 parsePoint(const std::string& option, const std::string& text) {
  const auto v = parseNumbers(option, text);
  if (v.size() != 2) throw InputError(option, "expected x,y in metres, got '" + text + "'");
  return {v[0], v[1]};
}

Pose2 parsePose(const std::string& option, const std::string& text) {
  const auto v = parseNumbers(option, text);
  if (v.size() != 3) throw InputError(option, "expected x,y,yaw_deg, got '" + text + "'");
  return {v[0], v[1], normalizeAngle(deg2rad(v[2]))};
}

}  // namespace sitenav::cli
