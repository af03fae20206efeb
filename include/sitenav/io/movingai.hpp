#pragma once
/// \file MovingAI grid benchmark files (https://movingai.com/benchmarks/formats.html):
/// `.map` maps and `.scen` scenario lists. See docs/FORMATS.md.
#include <cstddef>
#include <string>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/io/map_io.hpp"

namespace sitenav {

/// One query of a `.scen` file. Coordinates as in the file: x = column, y = row from the TOP.
struct ScenarioLine {
  int bucket = 0;
  std::string map;     ///< map file name as written
  int map_width = 0;   ///< [cells]
  int map_height = 0;  ///< [cells]
  int start_x = 0, start_y = 0;
  int goal_x = 0, goal_y = 0;
  double optimal_length = 0.0;  ///< [cells] 8-connected, costs 1 and sqrt(2), no corner cutting
  std::size_t line = 0;         ///< 1-based line number in the file
};

/// Parses a `.scen` text (`version 1` first, then 9 fields a line). \throws InputError with the
/// line number on a bad line.
std::vector<ScenarioLine> parseScen(const std::string& text, const std::string& source_name);
/// Loads a `.scen` file. \throws InputError
std::vector<ScenarioLine> loadScen(const std::string& path);

/// Parses a MovingAI `.map` text (resolution 1 m, origin 0; file row 0 is the top and becomes
/// the grid's row height-1). \throws InputError naming `source_name`.
GridMap parseMovingAiMap(const std::string& text, const std::string& source_name,
                         const MapLoadOptions& options = {});

/// The grid cell of a MovingAI coordinate (x column, y row from the top) on a map of that height.
inline Cell movingAiCell(const GridMap& map, int x, int y) { return {x, map.height() - 1 - y}; }

}  // namespace sitenav
