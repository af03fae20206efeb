// Map loading entry point, the ASCII `.grid` format and the ROS map writer.
#include "sitenav/io/map_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/movingai.hpp"

namespace sitenav {

using detail::quote;

namespace detail {

void checkMapGeometry(double resolution, double origin_x, double origin_y,
                      const std::string& source, const std::string& resolution_key,
                      const std::string& origin_key) {
  const auto num = shortestDecimal;
  if (!(resolution >= map_limits::kMinResolution && resolution <= map_limits::kMaxResolution))
    throw InputError(source, resolution_key + ": must be in [" + num(map_limits::kMinResolution) +
                                 ", " + num(map_limits::kMaxResolution) + "] m per cell, got " +
                                 num(resolution));
  if (!(std::abs(origin_x) <= map_limits::kMaxOriginAbs &&
        std::abs(origin_y) <= map_limits::kMaxOriginAbs))
    throw InputError(source, origin_key + ": x and y must lie within +-" +
                                 num(map_limits::kMaxOriginAbs) + " m, got " + num(origin_x) +
                                 ", " + num(origin_y));
}

std::vector<std::string_view> splitLinesAtMost(std::string_view text, std::size_t max_lines,
                                               const std::string& source) {
  std::vector<std::string_view> lines = splitLines(withoutBom(text), max_lines);
  if (lines.size() > max_lines)
    throw InputError(
        source, "more than " + std::to_string(max_lines) + " lines (the limit of this format)");
  return lines;
}

void checkMapSize(std::size_t w, std::size_t h, std::size_t max_cells, std::size_t max_side,
                  const std::string& source, const char* what) {
  const std::string size = std::to_string(w) + " x " + std::to_string(h);
  if (w > max_side || h > max_side)
    throw InputError(source, std::string(what) + " of " + size + " cells exceeds the limit of " +
                                 std::to_string(max_side) + " cells per side");
  if (h != 0 && w > max_cells / h)
    throw InputError(source, std::string(what) + " of " + size + " cells exceeds the limit of " +
                                 std::to_string(max_cells) + " cells");
}

}  // namespace detail

void requireOnMap(const GridMap& map, const Vec2& p, const std::string& what,
                  const std::string& map_name) {
  if (map.inside(map.worldToCell(p))) return;
  char at[96];
  std::snprintf(at, sizeof at, "(%g, %g)", p.x(), p.y());
  throw InputError(what, std::string(at) + " lies outside the map" +
                             (map_name.empty() ? "" : " " + map_name) + " (" + map.extentText() +
                             ")");
}

GridMap loadMap(const std::string& path, const MapLoadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return loadRosMap(path, options);
  const std::size_t limit = file_limits::textMap(options.max_cells);
  if (ext == ".map") return parseMovingAiMap(readFileBytes(path, limit), path, options);
  if (ext == ".grid") return parseAsciiGrid(readFileBytes(path, limit), path, options);
  throw InputError(path,
                   "unknown map format '" + ext +
                       "' (expected .yaml/.yml ROS map_server, .map MovingAI or .grid ASCII)");
}

// --- ASCII `.grid` ----------------------------------------------------------------------------

GridMap parseAsciiGrid(const std::string& text, const std::string& source_name,
                       const MapLoadOptions& options) {
  // Rows up to the side limit, and as many header and comment lines again.
  const auto lines = detail::splitLinesAtMost(text, 2 * options.max_side + 1024, source_name);
  auto fail = [&](std::size_t line_index, const std::string& what) -> InputError {
    return InputError(source_name, "line " + std::to_string(line_index + 1) + ": " + what);
  };
  if (lines.empty() || detail::trim(lines[0]) != "sitenav-grid")
    throw InputError(source_name, "line 1: expected 'sitenav-grid' (ASCII grid header)");
  double resolution = 1.0;
  Vec2 origin = Vec2::Zero();
  bool have_resolution = false, have_origin = false;
  std::size_t k = 1;
  for (;; ++k) {
    if (k >= lines.size()) throw InputError(source_name, "missing the 'map' line before the rows");
    const std::string_view line = detail::trim(lines[k]);
    if (line.empty() || line.front() == ';') continue;
    const auto w = detail::words(line);
    if (w[0] == "map") {
      if (w.size() != 1) throw fail(k, "'map' takes no value");
      break;
    }
    if (w[0] == "resolution") {
      if (have_resolution) throw fail(k, "duplicate 'resolution'");
      if (w.size() != 2 || !detail::parseDouble(w[1], resolution) || !(resolution > 0.0))
        throw fail(k, "'resolution' needs one positive number, got " + quote(line));
      detail::checkMapGeometry(resolution, 0.0, 0.0, source_name,
                               "line " + std::to_string(k + 1) + ": resolution", "origin");
      have_resolution = true;
    } else if (w[0] == "origin") {
      double x = 0, y = 0;
      if (have_origin) throw fail(k, "duplicate 'origin'");
      if (w.size() != 3 || !detail::parseDouble(w[1], x) || !detail::parseDouble(w[2], y))
        throw fail(k, "'origin' needs two numbers X Y, got " + quote(line));
      detail::checkMapGeometry(map_limits::kMinResolution, x, y, source_name, "resolution",
                               "line " + std::to_string(k + 1) + ": origin");
      origin = Vec2(x, y);
      have_origin = true;
    } else {
      throw fail(k, "unknown header key " + quote(w[0]) + " (expected resolution, origin or map)");
    }
  }
  // Rows: everything after `map` up to trailing blank lines.
  std::size_t first = k + 1, last = lines.size();
  while (last > first && detail::trim(lines[last - 1]).empty()) --last;
  const std::size_t height = last - first;
  std::size_t width = 0;
  if (height > 0) {
    width = lines[first].size();
    if (width == 0) throw fail(first, "empty map row");
    detail::checkMapSize(width, height, options.max_cells, options.max_side, source_name);
  }
  GridMap map(static_cast<int>(width), static_cast<int>(height), resolution, origin);
  auto& cells = map.mutableData();
  for (std::size_t r = 0; r < height; ++r) {
    const std::string_view row = lines[first + r];
    if (row.size() != width)
      throw fail(first + r, "row has " + std::to_string(row.size()) + " characters, expected " +
                                std::to_string(width) + " like the first row");
    const std::size_t j = height - 1 - r;  // top row first in the file, row 0 = bottom in the grid
    for (std::size_t i = 0; i < width; ++i) {
      const char c = row[i];
      std::uint8_t v = 0;
      if (c == '.')
        v = 0;
      else if (c == '#' || c == '@')
        v = 1;
      else
        throw fail(first + r, "column " + std::to_string(i + 1) + ": unexpected character " +
                                  quote(std::string_view(&row[i], 1)) +
                                  " (expected '.', '#' or '@')");
      cells[j * width + i] = v;
    }
  }
  return map;
}

using detail::shortestDecimal;

std::string toAsciiGrid(const GridMap& map) {
  std::string out = "sitenav-grid\nresolution " + shortestDecimal(map.resolution()) + "\norigin " +
                    shortestDecimal(map.origin().x()) + " " + shortestDecimal(map.origin().y()) +
                    "\nmap\n";
  out.reserve(out.size() + map.cellCount() + static_cast<std::size_t>(map.height()));
  for (int j = map.height() - 1; j >= 0; --j) {
    for (int i = 0; i < map.width(); ++i) out += map.occupied(i, j) ? '#' : '.';
    out += '\n';
  }
  return out;
}

// --- ROS writer -------------------------------------------------------------------------------

void saveRosMap(const GridMap& map, const std::string& yaml_path) {
  if (map.empty()) throw InputError(yaml_path, "cannot save an empty map");
  const std::filesystem::path yp(yaml_path);
  std::filesystem::path pgm = yp;
  pgm.replace_extension(".pgm");
  {
    std::ofstream out(pgm, std::ios::binary);
    if (!out) throw InputError(pgm.string(), "cannot write file");
    out << "P5\n# written by sitenav\n" << map.width() << ' ' << map.height() << "\n255\n";
    std::string row(static_cast<std::size_t>(map.width()), '\0');
    for (int j = map.height() - 1; j >= 0; --j) {  // PGM row 0 is the top
      for (int i = 0; i < map.width(); ++i)
        row[static_cast<std::size_t>(i)] = static_cast<char>(map.occupied(i, j) ? 0 : 254);
      out.write(row.data(), static_cast<std::streamsize>(row.size()));
    }
    if (!out) throw InputError(pgm.string(), "write error");
  }
  std::ofstream out(yp);
  if (!out) throw InputError(yaml_path, "cannot write file");
  std::string image_name;
  for (const char c : pgm.filename().string()) {
    if (c == '"' || c == '\\') image_name += '\\';
    image_name += c;
  }
  out << "image: \"" << image_name << "\"\n"
      << "mode: trinary\n"
      << "resolution: " << shortestDecimal(map.resolution()) << "\n"
      << "origin: [" << shortestDecimal(map.origin().x()) << ", "
      << shortestDecimal(map.origin().y()) << ", 0]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n";
  if (!out) throw InputError(yaml_path, "write error");
}

}  // namespace sitenav
