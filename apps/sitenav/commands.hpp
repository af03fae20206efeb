#pragma once
/// \file The CLI's subcommands. Each registers itself on the app and, when chosen, stores a
/// runner that returns the exit code (0 success, 1 the job failed, 2 bad input).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav::cli {

using Runner = std::function<int()>;

void addRouteCommand(CLI::App& app, Runner& run);
void addPlanCommand(CLI::App& app, Runner& run);
void addSimulateCommand(CLI::App& app, Runner& run);
void addDemoCommand(CLI::App& app, Runner& run);

/// Parses "x,y" (world metres). \throws InputError naming `option`.
Vec2 parsePoint(const std::string& option, const std::string& text);
/// Parses "x,y,yaw_deg" into a pose (yaw in radians). \throws InputError naming `option`.
Pose2 parsePose(const std::string& option, const std::string& text);
/// `--cells`: a point given in map cells, x = column counted from the left, y = row counted from
/// the TOP of the map as its file shows it (MovingAI's convention, also the image rows of a ROS
/// map and the text rows of a .grid), both whole numbers; the result is that cell's centre in
/// world metres. `cell` is the parsed x,y of `text`. \throws InputError naming `option` for a
/// fraction or a cell outside the map.
Vec2 cellToWorld(const std::string& option, const std::string& text, const Vec2& cell,
                 const GridMap& map);
/// Splits on commas and parses plain decimals (sitenav/io/numbers.hpp). \throws InputError
std::vector<double> parseNumbers(const std::string& option, const std::string& text);
/// A decimal integer option in [lo, hi]. \throws InputError naming `option`.
std::int64_t parseIntegerOption(const std::string& option, const std::string& text, std::int64_t lo,
                                std::int64_t hi);
/// A seed: a decimal integer in [0, 2^64 - 1]. \throws InputError naming `option`.
std::uint64_t parseSeedOption(const std::string& option, const std::string& text);
/// \throws InputError "OPTION is required" when `value` is empty. Required options are checked
/// here, after parsing, so that CLI11 names a misspelt option first (`--star`) instead of the
/// required one it hides (`--start`).
void requireOption(const std::string& option, const std::string& value);

}  // namespace sitenav::cli
