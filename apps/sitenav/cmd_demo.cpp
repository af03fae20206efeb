// `sitenav demo`: the embedded default — the built-in construction site, its obstacles grown
// for Thor, the block map, and a holonomic route per demo task, drawn like the paper's Fig. 12.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/block_map.hpp"
#include "sitenav/grid/demo_site.hpp"
#include "sitenav/grid/region_growing.hpp"
#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/render/canvas.hpp"

namespace sitenav::cli {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kSafetyMargin = 0.25;  // [m] the planner's default margin (PlannerConfig)
constexpr int kBlockSize = 4;           // [cells] Thor at 1 m cells (about 0.8 R_min)

/// The whole site plus a band on top for the caption and one on the right for the legend, so
/// neither hides part of the site.
render::View pictureView(const GridMap& site) {
  render::View v = render::View::of(site);
  v.max += Vec2(34.0, 7.0);
  return v;
}

int runDemo(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    throw InputError("--out-dir", "cannot create folder '" + out_dir + "': " + ec.message());
  }
  const VehicleParams thor;
  auto t0 = Clock::now();
  const GridMap site = demoSite();
  const double site_ms = msSince(t0);
  t0 = Clock::now();
  const int growth = defaultGrowth(thor.width, kSafetyMargin, site.resolution());
  const GridMap grown = regionGrowing(site, growth);
  const GridMap blocks = makeBlockMap(grown, kBlockSize);
  const double grow_ms = msSince(t0);

  std::printf("sitenav demo: built-in construction site\n");
  std::printf("  map         %d x %d cells of %.2f m (%.0f m x %.0f m), %zu obstacle cells\n",
              site.width(), site.height(), site.resolution(), site.width() * site.resolution(),
              site.height() * site.resolution(), site.occupiedCount());
  std::printf("  growth      %d cells (width %.2f m / 2 + margin %.2f m): %zu grown cells\n",
              growth, thor.width, kSafetyMargin, grown.occupiedCount() - site.occupiedCount());
  std::printf("  block map   %d x %d blocks of %d cells, %zu occupied\n", blocks.width(),
              blocks.height(), kBlockSize, blocks.occupiedCount());
  std::printf("  time        site %.2f ms, growing + blocks %.2f ms\n\n", site_ms, grow_ms);

  const std::string route_png = (fs::path(out_dir) / "demo_route.png").string();
  render::Canvas canvas(route_png, pictureView(site));
  canvas.drawMap(site, &grown, &blocks);

  std::printf("  %-14s %-10s %10s %12s %10s\n", "task", "status", "length_m", "expansions",
              "time_ms");
  RouteSearch search(grown);
  bool all_ok = true;
  const render::Color route_colors[] = {render::colors::kForward, {0.55, 0.1, 0.75}};
  int k = 0;
  for (const DemoTask& task : demoTasks()) {
    t0 = Clock::now();
    const RouteResult r =
        search.findPath(grown.worldToCell(task.start.position()), grown.worldToCell(task.goal.position()));
    const double ms = msSince(t0);
    all_ok = all_ok && static_cast<bool>(r);
    std::printf("  %-14s %-10s %10.1f %12zu %10.3f\n", task.name, toString(r.status),
                r.length * grown.resolution(), r.expansions, ms);
    std::vector<Vec2> line;
    line.reserve(r.cells.size());
    for (const Cell& c : r.cells) line.push_back(grown.cellCenter(c));
    const render::Color& color = route_colors[k++ % 2];
    canvas.drawPolyline(line, color, 3.0);
    canvas.drawPose(task.start, thor, render::colors::kStart, 2.0);
    canvas.drawPose(task.goal, thor, render::colors::kTarget, 2.0);
  }
  canvas.drawLegend({{"original obstacle", render::colors::kObstacle},
                     {"grown (region growing)", render::colors::kGrown},
                     {"occupied block (4 m)", render::colors::kBlock},
                     {"route long_drive", route_colors[0]},
                     {"route parallel_move", route_colors[1]},
                     {"start pose", render::colors::kStart},
                     {"target pose", render::colors::kTarget}});
  canvas.drawCaption({"sitenav demo - holonomic routes on the grown map",
                      "200 m x 120 m site, 1 m cells, growth " + std::to_string(growth) + " cells"});
  canvas.drawScaleBar();
  canvas.finish();
  std::printf("\n  picture     %s\n", route_png.c_str());
  return all_ok ? 0 : 1;
}

}  // namespace

void addDemoCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "demo", "The embedded default: a built-in construction site, routed and drawn");
  auto out_dir = std::make_shared<std::string>("out");
  sub->add_option("--out-dir", *out_dir, "Folder for the pictures (created if missing)")
      ->capture_default_str();
  sub->callback([&run, out_dir] { run = [out_dir] { return runDemo(*out_dir); }; });
}

}  // namespace sitenav::cli
