// `sitenav route`: one holonomic route between two world points, or a MovingAI batch.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "sitenav/grid/region_growing.hpp"
#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"
#include "sitenav/render/canvas.hpp"

namespace sitenav::cli {

namespace {

struct RouteOptions {
  std::string map;
  std::string from, to;
  std::string image;
  std::string scen;
  std::string csv;
  std::string growth_text;
  int growth = 0;
  bool cells = false;  ///< --from / --to in map cells (column, row from the top)
};

/// The relative tolerance of the MovingAI comparison (issue: |diff| <= 1e-4 relative).
constexpr double kLengthTolerance = 1e-4;

bool lengthMatches(double length, double optimum) {
  return std::abs(length - optimum) <= kLengthTolerance * std::max(optimum, 1.0);
}

void drawRoute(const RouteOptions& o, const GridMap& original, const GridMap& grid,
               const RouteResult& r, const Vec2& from, const Vec2& to) {
  char line[256];
  if (r)
    std::snprintf(line, sizeof line, "route: %.2f m, %zu cells, %zu expansions",
                  r.length * grid.resolution(), r.cells.size(), r.expansions);
  else
    std::snprintf(line, sizeof line, "route: none (%s)", toString(r.status));
  const std::vector<std::string> caption{
      line, o.map + (o.growth > 0 ? ", growth " + std::to_string(o.growth) : "")};
  const render::View view = render::View::of(original);
  const render::FittedCaption fitted = render::fitCaption(view, caption);
  render::Canvas canvas(o.image, view, fitted.frame);
  canvas.drawMap(original, o.growth > 0 ? &grid : nullptr);
  if (r) {
    std::vector<Vec2> pts;
    pts.reserve(r.cells.size());
    for (const Cell& c : r.cells) pts.push_back(grid.cellCenter(c));
    canvas.drawPolyline(pts, render::colors::kForward, 3.0);
  }
  canvas.drawPoints({from}, render::colors::kStart, 5.0);
  canvas.drawPoints({to}, render::colors::kTarget, 5.0);
  std::vector<render::LegendEntry> legend = render::mapLegend(o.growth > 0, false);
  legend.insert(legend.end(), {{"route (8-connected)", render::colors::kForward},
                               {"from", render::colors::kStart, render::Swatch::Dot},
                               {"to", render::colors::kTarget, render::Swatch::Dot}});
  canvas.drawLegend(legend);
  canvas.drawCaption(fitted.lines);
  canvas.drawScaleBar();
  canvas.finish();
}

int runSingle(const RouteOptions& o, const GridMap& original, const GridMap& grid) {
  if (!o.scen.empty() || !o.csv.empty())
    throw InputError("--scen/--csv", "cannot be combined with --from/--to");
  Vec2 from = parsePoint("--from", o.from);
  Vec2 to = parsePoint("--to", o.to);
  if (o.cells) {
    from = cellToWorld("--from", o.from, from, original);
    to = cellToWorld("--to", o.to, to, original);
  }
  requireOnMap(grid, from, "--from", o.map);
  requireOnMap(grid, to, "--to", o.map);
  const Cell a = grid.worldToCell(from), b = grid.worldToCell(to);
  RouteSearch search(grid);
  const RouteResult r = search.findPath(a, b);
  if (!o.image.empty()) drawRoute(o, original, grid, r, from, to);
  if (!r) {
    std::cerr << "sitenav route: no route: " << toString(r.status) << '\n';
    return 1;
  }
  std::printf("length %.6f m\ncells %zu\nexpansions %zu\n", r.length * grid.resolution(),
              r.cells.size(), r.expansions);
  return 0;
}

int runScen(const RouteOptions& o, const GridMap& grid) {
  if (!o.from.empty() || !o.to.empty() || !o.image.empty())
    throw InputError("--scen", "cannot be combined with --from/--to/--image");
  if (o.cells)
    throw InputError("--cells", "goes with --from and --to; a .scen file is in cells already");
  const auto lines = loadScen(o.scen);
  for (const auto& s : lines)
    if (s.map_width != grid.width() || s.map_height != grid.height())
      throw InputError(
          o.scen, "line " + std::to_string(s.line) + ": map size " + std::to_string(s.map_width) +
                      " x " + std::to_string(s.map_height) + " differs from " + o.map + " (" +
                      std::to_string(grid.width()) + " x " + std::to_string(grid.height()) + ")");
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) throw InputError(o.csv, "cannot write file");
    csv << "index,startx,starty,goalx,goaly,length,expansions,time_us\n";
  }
  const bool progress = ::isatty(STDERR_FILENO) == 1;
  RouteSearch search(grid);
  std::size_t matched = 0;
  double total_us = 0.0;
  char buf[256];
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const auto& s = lines[k];
    const Cell a = movingAiCell(grid, s.start_x, s.start_y),
               b = movingAiCell(grid, s.goal_x, s.goal_y);
    const auto t0 = std::chrono::steady_clock::now();
    const RouteResult r = search.findPath(a, b);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    total_us += us;
    const double length = r ? r.length : -1.0;
    // GPPC scenario files mark a pair without a route by an optimum of 0 with start != goal.
    const bool expect_none = s.optimal_length == 0.0 && !(a == b);
    if (r ? !expect_none && lengthMatches(length, s.optimal_length) : expect_none) ++matched;
    if (csv.is_open()) {
      // Unreachable: length -1.
      std::snprintf(buf, sizeof buf, "%zu,%d,%d,%d,%d,%.8f,%zu,%.2f\n", k, s.start_x, s.start_y,
                    s.goal_x, s.goal_y, length, r.expansions, us);
      csv << buf;
    }
    if (progress && (k % 200 == 0 || k + 1 == lines.size()))
      std::fprintf(stderr, "\r%zu/%zu", k + 1, lines.size());
  }
  if (progress) std::fputc('\n', stderr);
  if (csv.is_open()) {
    csv.close();
    if (!csv) throw InputError(o.csv, "write error");
  }
  std::printf("matched %zu of %zu lengths (within %g relative)\nmean %.1f us per query\n", matched,
              lines.size(), kLengthTolerance,
              lines.empty() ? 0.0 : total_us / static_cast<double>(lines.size()));
  return matched == lines.size() ? 0 : 1;
}

}  // namespace

void addRouteCommand(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<RouteOptions>();
  auto* sub = app.add_subcommand(
      "route",
      "Shortest 8-connected route (no corner cutting) between two points, or a MovingAI batch");
  sub->add_option("--map", opts->map,
                  "Map: ROS map_server .yaml, MovingAI .map or ASCII .grid (required)");
  sub->add_option("--from", opts->from, "Start x,y [m]");
  sub->add_option("--to", opts->to, "Goal x,y [m]");
  sub->add_flag(
      "--cells", opts->cells,
      "--from/--to x,y are map cells: column, row from the top (MovingAI), the cell centre");
  sub->add_option("--image", opts->image, "Draw the map and route (.png or .svg)");
  sub->add_option("--growth", opts->growth_text,
                  "Region growing iterations before the search [cells], 0..1000");
  sub->add_option("--scen", opts->scen, "MovingAI .scen file: run every query (lengths in cells)");
  sub->add_option("--csv", opts->csv, "With --scen: per-query CSV output");
  sub->callback([opts, &run] {
    run = [opts] {
      RouteOptions& o = *opts;
      // Options first, so a bad value is reported before any file is read.
      requireOption("--map", o.map);
      if (!o.from.empty()) parsePoint("--from", o.from);
      if (!o.to.empty()) parsePoint("--to", o.to);
      if (!o.growth_text.empty())
        o.growth = static_cast<int>(parseIntegerOption("--growth", o.growth_text, 0, 1000));
      if (o.scen.empty() && (o.from.empty() || o.to.empty()))
        throw InputError("route", "needs --from and --to, or --scen");
      const GridMap original = loadMap(o.map);
      std::optional<GridMap> grown;
      if (o.growth > 0) grown = regionGrowing(original, o.growth);
      const GridMap& grid = grown ? *grown : original;
      return o.scen.empty() ? runSingle(o, original, grid) : runScen(o, grid);
    };
  });
}

}  // namespace sitenav::cli
