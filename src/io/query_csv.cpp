#include "sitenav/io/query_csv.hpp"

#include <cmath>
#include <cstdio>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/io/read_file.hpp"

namespace sitenav::io {

std::vector<PlanQuery> parseQueryCsv(const std::string& text, const std::string& source) {
  const auto lines = detail::splitLinesAtMost(text, kMaxQueries + 1, source);
  std::size_t k = 0;
  if (lines.empty() || detail::trim(lines[0]) != kQueryCsvHeader)
    throw InputError(source, "line 1: expected the header '" + std::string(kQueryCsvHeader) +
                                 "', got " +
                                 detail::quote(lines.empty() ? std::string_view() : lines[0], 60));
  static constexpr const char* kNames[] = {"sx", "sy", "syaw_deg", "gx", "gy", "gyaw_deg"};
  std::vector<PlanQuery> out;
  for (k = 1; k < lines.size(); ++k) {
    if (detail::trim(lines[k]).empty()) continue;
    const auto fail = [&](const std::string& what) {
      return InputError(source, "line " + std::to_string(k + 1) + ": " + what);
    };
    const auto f = detail::splitFields(lines[k], ',');
    if (f.size() != 6)
      throw fail("expected 6 fields (sx,sy,syaw_deg,gx,gy,gyaw_deg), got " +
                 std::to_string(f.size()));
    double v[6];
    for (int i = 0; i < 6; ++i) {
      if (!parseDecimal(f[static_cast<std::size_t>(i)], v[i]))
        throw fail(std::string("field '") + kNames[i] + "' is not a plain decimal number: " +
                   detail::quote(f[static_cast<std::size_t>(i)]));
      const bool yaw = i == 2 || i == 5;
      const double limit = yaw ? pose_limits::kMaxYawDeg : pose_limits::kMaxCoordinate;
      if (std::abs(v[i]) > limit)
        throw fail(std::string("field '") + kNames[i] + "' out of range (" +
                   (yaw ? "degrees in [-360, 360]" : "|x|, |y| <= 1e7 m") + ")");
    }
    PlanQuery q;
    q.start = {v[0], v[1], normalizeAngle(deg2rad(v[2]))};
    q.goal = {v[3], v[4], normalizeAngle(deg2rad(v[5]))};
    q.line = k + 1;
    out.push_back(q);
  }
  return out;
}

std::vector<PlanQuery> loadQueryCsv(const std::string& path) {
  return parseQueryCsv(readFileBytes(path, file_limits::kTable), path);
}

std::string planCsvHeader() {
  return "index,status,reason,length_m,planning_time_ms,strategy,expansions,direction_changes,"
         "min_clearance_m,message";
}

std::string csvField(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';  // RFC 4180: a quote inside a quoted field is doubled
    out += (c == '\n' || c == '\r') ? ' ' : c;  // one row per query
  }
  return out + '"';
}

std::string planCsvRow(std::size_t index, const PlanResult& r) {
  // A failed query has no length and no clearance: those fields are empty, not 0 (which would
  // read as a zero-length plan in contact).
  char length[32] = "", clearance[32] = "";
  if (r) {
    std::snprintf(length, sizeof length, "%.3f", r.stats.length_m);
    std::snprintf(clearance, sizeof clearance, "%.3f", r.stats.min_clearance_m);
  }
  char buf[320];
  std::snprintf(buf, sizeof buf, "%zu,%s,%s,%s,%.3f,%s,%zu,%d,%s,", index, toString(r.status),
                toString(r.reason), length, r.stats.planning_time_ms, toString(r.strategy),
                r.stats.expansions, r.stats.direction_changes, clearance);
  return buf + csvField(r.message);
}

}  // namespace sitenav::io
