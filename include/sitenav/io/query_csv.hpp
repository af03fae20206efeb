#pragma once
/// \file The batch query file of `sitenav plan --queries Q.csv` and its result table
/// (docs/FORMATS.md): Q.csv has the header `sx,sy,syaw_deg,gx,gy,gyaw_deg` and one query per line
/// (plain decimals, metres and degrees); OUT.csv has the header
/// `index,status,reason,length_m,planning_time_ms,strategy` followed by more columns (the last is
/// `message`), one row per query in input order.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/planning/planner.hpp"

namespace sitenav::io {

/// The header line a query file must start with.
inline constexpr const char* kQueryCsvHeader = "sx,sy,syaw_deg,gx,gy,gyaw_deg";
/// At most this many queries in one file.
inline constexpr std::size_t kMaxQueries = 1'000'000;

struct PlanQuery {
  Pose2 start;  ///< yaw in radians
  Pose2 goal;
  std::size_t line = 0;  ///< 1-based line in the file
};

/// Parses the text of a query file. \throws InputError naming `source` and the line.
std::vector<PlanQuery> parseQueryCsv(const std::string& text, const std::string& source);
/// Reads a query file (bounded, see file_limits::kTable). \throws InputError
std::vector<PlanQuery> loadQueryCsv(const std::string& path);

/// The header of the result table: index,status,reason,length_m,planning_time_ms,strategy,
/// expansions,direction_changes,min_clearance_m,message.
std::string planCsvHeader();
/// One row of the result table for query `index`: length_m and min_clearance_m are empty when
/// the query failed; the message is the last field, always quoted (RFC 4180).
std::string planCsvRow(std::size_t index, const PlanResult& result);
/// `text` as one quoted CSV field (inner quotes doubled, line breaks as spaces).
std::string csvField(std::string_view text);

}  // namespace sitenav::io
