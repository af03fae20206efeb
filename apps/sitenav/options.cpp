#include <cmath>
#include <cstdint>
#include <sstream>

#include "commands.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/numbers.hpp"

namespace sitenav::cli {

namespace {
using pose_limits::kMaxCoordinate;
using pose_limits::kMaxYawDeg;
}  // namespace

std::vector<double> parseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v = 0.0;
    std::size_t b = 0, e = item.size();
    while (b < e && (item[b] == ' ' || item[b] == '\t')) ++b;
    while (e > b && (item[e - 1] == ' ' || item[e - 1] == '\t')) --e;
    if (!parseDecimal(std::string_view(item).substr(b, e - b), v))
      throw InputError(
          option,
          "'" + item + "' is not a plain decimal number (e.g. 12.5, -3, 1e2) in '" + text + "'");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',')
    throw InputError(option, "trailing comma in '" + text + "'");
  return out;
}

namespace {
void checkCoordinates(const std::string& option, const std::vector<double>& v,
                      const std::string& text) {
  for (std::size_t i = 0; i < 2 && i < v.size(); ++i)
    if (std::abs(v[i]) > kMaxCoordinate)
      throw InputError(option, std::string(i == 0 ? "x" : "y") + " out of range in '" + text +
                                   "' (|x|, |y| <= 1e7 m)");
}
}  // namespace

Vec2 parsePoint(const std::string& option, const std::string& text) {
  const auto v = parseNumbers(option, text);
  if (v.size() != 2) throw InputError(option, "expected x,y in metres, got '" + text + "'");
  checkCoordinates(option, v, text);
  return {v[0], v[1]};
}

Pose2 parsePose(const std::string& option, const std::string& text) {
  const auto v = parseNumbers(option, text);
  if (v.size() != 3) throw InputError(option, "expected x,y,yaw_deg, got '" + text + "'");
  checkCoordinates(option, v, text);
  if (std::abs(v[2]) > kMaxYawDeg)
    throw InputError(option, "yaw out of range in '" + text + "' (degrees in [-360, 360])");
  return {v[0], v[1], normalizeAngle(deg2rad(v[2]))};
}

Vec2 cellToWorld(const std::string& option, const std::string& text, const Vec2& cell,
                 const GridMap& map) {
  if (cell.x() != std::floor(cell.x()) || cell.y() != std::floor(cell.y()))
    throw InputError(
        option, "with --cells x and y are whole cell numbers (column, row from the top), got '" +
                    text + "'");
  const auto col = static_cast<long long>(cell.x()), row = static_cast<long long>(cell.y());
  if (col < 0 || row < 0 || col >= map.width() || row >= map.height())
    throw InputError(option, "cell " + std::to_string(col) + "," + std::to_string(row) +
                                 " lies outside the map (columns 0.." +
                                 std::to_string(map.width() - 1) + ", rows 0.." +
                                 std::to_string(map.height() - 1) + " from the top)");
  // Row r from the top is grid row height-1-r from the bottom (docs/FORMATS.md, "Conventions").
  return map.cellCenter(static_cast<int>(col), map.height() - 1 - static_cast<int>(row));
}

std::int64_t parseIntegerOption(const std::string& option, const std::string& text, std::int64_t lo,
                                std::int64_t hi) {
  std::int64_t v = 0;
  if (!parseInteger(text, lo, hi, v))
    throw InputError(option, "must be an integer >= " + std::to_string(lo) + " (at most " +
                                 std::to_string(hi) + "), got '" + text + "'");
  return v;
}

std::uint64_t parseSeedOption(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  if (!parseUnsigned(text, UINT64_MAX, v))
    throw InputError(option, "must be an integer in [0, 18446744073709551615], got '" + text + "'");
  return v;
}

void requireOption(const std::string& option, const std::string& value) {
  if (value.empty()) throw InputError(option, "is required (see --help)");
}

}  // namespace sitenav::cli
