#pragma once
/// \file The CLI's subcommands. Each registers itself on the app and, when chosen, stores a
/// runner that returns the exit code (0 success, 1 the job failed, 2 bad input).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"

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
/// Splits on commas and parses finite doubles. \throws InputError naming `option`.
std::vector<double> parseNumbers(const std::string& option, const std::string& text);

}  // namespace sitenav::cli
