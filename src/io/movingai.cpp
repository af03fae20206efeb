// MovingAI `.map` and `.scen` files (https://movingai.com/benchmarks/formats.html).
#include "sitenav/io/movingai.hpp"

#include <cmath>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"

namespace sitenav {

using detail::quote;

GridMap parseMovingAiMap(const std::string& text, const std::string& src,
                         const MapLoadOptions& options) {
  const auto lines = detail::splitLinesAtMost(text, options.max_side + 1024, src);
  auto fail = [&](std::size_t k, const std::string& what) {
    return InputError(src, "line " + std::to_string(k + 1) + ": " + what);
  };
  int width = -1, height = -1;
  bool have_type = false;
  std::size_t k = 0;
  for (;; ++k) {
    if (k >= lines.size())
      throw InputError(src, "missing the 'map' line (MovingAI header: type, height, width, map)");
    const auto w = detail::words(lines[k]);
    if (w.empty()) continue;
    if (w[0] == "map" && w.size() == 1) break;
    if (w.size() != 2) throw fail(k, "expected 'key value' in the header, got " + quote(lines[k]));
    if (w[0] == "type") {
      have_type = true;  // only the octile grid exists in practice; the value is not used
    } else if (w[0] == "height" || w[0] == "width") {
      int v = 0;
      if (!detail::parseInt(w[1], v) || v <= 0)
        throw fail(k, "'" + std::string(w[0]) + "' needs a positive integer, got " + quote(w[1]));
      int& dst = w[0] == "height" ? height : width;
      if (dst != -1) throw fail(k, "duplicate '" + std::string(w[0]) + "'");
      dst = v;
    } else {
      throw fail(k, "unknown header key " + quote(w[0]));
    }
  }
  if (!have_type) throw InputError(src, "missing 'type' in the header");
  if (height < 0) throw InputError(src, "missing 'height' in the header");
  if (width < 0) throw InputError(src, "missing 'width' in the header");
  const auto uw = static_cast<std::size_t>(width), uh = static_cast<std::size_t>(height);
  detail::checkMapSize(uw, uh, options.max_cells, options.max_side, src);
  const std::size_t first = k + 1;
  std::size_t last = lines.size();
  while (last > first && detail::trim(lines[last - 1]).empty()) --last;
  if (last - first < uh)
    throw InputError(src, "truncated map: " + std::to_string(last - first) + " rows, header says " +
                              std::to_string(height));
  if (last - first > uh)
    throw fail(first + uh, "more rows than the header's height " + std::to_string(height));
  GridMap map(width, height, 1.0);
  auto& cells = map.mutableData();
  for (std::size_t r = 0; r < uh; ++r) {
    const std::string_view row = lines[first + r];
    if (row.size() != uw)
      throw fail(first + r, "row has " + std::to_string(row.size()) +
                                " characters, header says width " + std::to_string(width));
    const std::size_t j = uh - 1 - r;  // file row 0 is the top
    for (std::size_t i = 0; i < uw; ++i) {
      std::uint8_t v = 0;
      switch (row[i]) {
        case '.':
        case 'G':
        case 'S':
          v = 0;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          v = 1;
          break;
        default:
          throw fail(first + r, "column " + std::to_string(i + 1) + ": unknown terrain " +
                                    quote(std::string_view(&row[i], 1)));
      }
      cells[j * uw + i] = v;
    }
  }
  return map;
}

namespace {
std::vector<std::string_view> scenFields(std::string_view line) {
  // Fields are tab-separated (map names may hold spaces); fall back to any whitespace.
  if (line.find('\t') == std::string_view::npos) return detail::words(line);
  std::vector<std::string_view> out = detail::splitFields(line, '\t');
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}
}  // namespace

std::vector<ScenarioLine> parseScen(const std::string& text, const std::string& src) {
  const auto lines = detail::splitLinesAtMost(text, 2'000'000, src);
  std::vector<ScenarioLine> out;
  std::size_t k = 0;
  while (k < lines.size() && detail::trim(lines[k]).empty()) ++k;
  if (k >= lines.size()) throw InputError(src, "empty scenario file (expected 'version 1')");
  {
    const auto w = detail::words(lines[k]);
    double version = 0;
    if (w.size() != 2 || w[0] != "version" || !detail::parseDouble(w[1], version))
      throw InputError(
          src, "line " + std::to_string(k + 1) + ": expected 'version 1', got " + quote(lines[k]));
  }
  for (++k; k < lines.size(); ++k) {
    if (detail::trim(lines[k]).empty()) continue;
    auto fail = [&](const std::string& what) {
      return InputError(src, "line " + std::to_string(k + 1) + ": " + what);
    };
    const auto f = scenFields(lines[k]);
    if (f.size() != 9)
      throw fail(
          "expected 9 fields (bucket map width height startx starty goalx goaly optimal), got " +
          std::to_string(f.size()));
    ScenarioLine s;
    s.line = k + 1;
    s.map = std::string(f[1]);
    const char* names[] = {"bucket", "", "width", "height", "startx", "starty", "goalx", "goaly"};
    int* ints[] = {&s.bucket,  nullptr,    &s.map_width, &s.map_height,
                   &s.start_x, &s.start_y, &s.goal_x,    &s.goal_y};
    for (int q = 0; q < 8; ++q) {
      if (!ints[q]) continue;
      if (!detail::parseInt(f[static_cast<std::size_t>(q)], *ints[q]) || *ints[q] < 0)
        throw fail(std::string("field '") + names[q] + "' must be a non-negative integer, got " +
                   quote(f[static_cast<std::size_t>(q)]));
    }
    if (!detail::parseDouble(f[8], s.optimal_length) || s.optimal_length < 0.0)
      throw fail("field 'optimal_length' must be a non-negative number, got " + quote(f[8]));
    if (s.start_x >= s.map_width || s.goal_x >= s.map_width || s.start_y >= s.map_height ||
        s.goal_y >= s.map_height)
      throw fail("start or goal outside the " + std::to_string(s.map_width) + " x " +
                 std::to_string(s.map_height) + " map");
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ScenarioLine> loadScen(const std::string& path) {
  return parseScen(readFileBytes(path, file_limits::kTable), path);
}

}  // namespace sitenav
