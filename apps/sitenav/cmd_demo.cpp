// `sitenav demo`: the embedded default — the built-in construction site, its obstacles grown
// for Thor, the block map and a holonomic route per task (demo_route.png), then each task
// planned (demo_plan_<name>.png) and driven in closed loop with exact localization
// (demo_sim_<name>.png), drawn like the paper's Figs. 12-14, with a summary table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/demo_site.hpp"
#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/render/canvas.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// drawSite draws the cell grid where a cell is at least this wide [px].
constexpr double kCellGridPx = 10.0;

/// Draws the legend (with the cell grid's entry when it is drawn), the caption and the scale bar in
/// the bands of the picture's frame (render::Frame::standard), so none of them hides part of the
/// site.
void decorate(render::Canvas& c, const GridMap& site, std::vector<render::LegendEntry> legend,
              const std::vector<std::string>& caption) {
  if (c.pixelsPerMetre() * site.resolution() >= kCellGridPx)
    legend.push_back({"cell grid", render::colors::kCellGrid});
  c.drawLegend(legend);
  c.drawCaption(caption);
  c.drawScaleBar();
}

/// A view around the given points with whole pixels per cell, about 1400 px on the long side.
render::View zoomed(const std::vector<Vec2>& points, const GridMap& site) {
  render::View v = render::View::around(points, 12.0);
  // Snap to the cell grid so the cells stay crisp and equally wide.
  const double res = site.resolution();
  v.min = site.origin() + ((v.min - site.origin()) / res).array().floor().matrix() * res;
  v.max = site.origin() + ((v.max - site.origin()) / res).array().ceil().matrix() * res;
  const double longest = std::max(v.max.x() - v.min.x(), v.max.y() - v.min.y());
  const double px_per_cell = std::clamp(std::floor(1400.0 / longest * res), 2.0, 40.0);
  v.pixels_per_metre = px_per_cell / res;
  return v;
}

std::vector<Vec2> footprintCorners(const VehicleParams& v, const Pose2& p) {
  const auto fp = v.footprint(p);
  return {fp.begin(), fp.end()};
}

/// The site's map layers (paper Fig. 12), with the cell grid when the cells are large.
void drawSite(render::Canvas& c, const PlanningMap& pm) {
  c.drawCellGrid(pm.original(), render::colors::kCellGrid, kCellGridPx);
  c.drawMap(pm.original(), &pm.grown(), &pm.blocks());
}

/// What the demo learns about one task.
struct TaskOutcome {
  std::string name;
  PlanStatus plan_status = PlanStatus::NoPath;
  double length_m = 0.0;
  int direction_changes = 0;
  double planning_ms = 0.0;
  SimResult sim;
};

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

int runDemo(const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    throw InputError("--out-dir", "cannot create folder '" + out_dir + "'" +
                                      (ec ? ": " + ec.message() : std::string(": not a folder")));
  }
  const fs::path dir(out_dir);
  const VehicleParams thor;
  const PlannerConfig config;

  // --- the site, grown and blocked (paper section II) -----------------------------------------
  auto t0 = Clock::now();
  const auto shared_map = std::make_shared<const PlanningMap>(demoSite(), thor, config);
  const PlanningMap& pm = *shared_map;
  const double prep_ms = msSince(t0);
  const GridMap& site = pm.original();
  const GridMap& grown = pm.grown();
  std::printf("sitenav demo: built-in construction site\n");
  std::printf("  map        %d x %d cells of %.2f m (%.0f m x %.0f m), %zu obstacle cells\n",
              site.width(), site.height(), site.resolution(), site.width() * site.resolution(),
              site.height() * site.resolution(), site.occupiedCount());
  std::printf("  growth     %d cells (width %.2f m / 2 + margin %.2f m): %zu grown cells\n",
              pm.growth(), thor.width, config.safetyMargin(thor),
              grown.occupiedCount() - site.occupiedCount());
  std::printf("  block map  %d x %d blocks of %d cells, %zu occupied\n", pm.blocks().width(),
              pm.blocks().height(), pm.blockSize(), pm.blocks().occupiedCount());
  std::printf("  time       growing + block map %.2f ms\n\n", prep_ms);

  const auto tasks = demoTasks();
  std::vector<std::string> pictures;

  // --- holonomic routes on the grown map (foundation issue) -----------------------------------
  {
    const std::string png = (dir / "demo_route.png").string();
    const render::View view = render::View::of(site);
    render::Canvas canvas(png, view, render::Frame::standard(2));
    drawSite(canvas, pm);
    std::printf("  %-14s %-10s %10s %12s %10s\n", "route", "status", "length_m", "expansions",
                "time_ms");
    RouteSearch search(grown);
    const render::Color route_colors[] = {render::colors::kForward, {0.0, 0.55, 0.55}};
    auto legend = render::mapLegend(true, true, pm.blockSize());
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const DemoTask& task = tasks[k];
      t0 = Clock::now();
      const RouteResult r = search.findPath(grown.worldToCell(task.start.position()),
                                            grown.worldToCell(task.goal.position()));
      const double ms = msSince(t0);
      std::printf("  %-14s %-10s %10.1f %12zu %10.3f\n", task.name, toString(r.status),
                  r.length * grown.resolution(), r.expansions, ms);
      std::vector<Vec2> line;
      for (const Cell& c : r.cells) line.push_back(grown.cellCenter(c));
      const render::Color& color = route_colors[k % 2];
      canvas.drawPolyline(line, color, 3.0);
      canvas.drawPose(task.start, thor, render::colors::kStart, 2.0);
      canvas.drawPose(task.goal, thor, render::colors::kTarget, 2.0);
      legend.push_back({std::string("route ") + task.name, color});
    }
    legend.push_back({"start pose", render::colors::kStart, render::Swatch::Pose});
    legend.push_back({"target pose", render::colors::kTarget, render::Swatch::Pose});
    decorate(canvas, site, legend,
             {"sitenav demo: holonomic 8-connected routes on the grown map",
              fmt("%.0f m x ", site.width() * site.resolution()) +
                  fmt("%.0f m site, ", site.height() * site.resolution()) +
                  fmt("%.2g m cells, growth ", site.resolution()) + std::to_string(pm.growth()) +
                  " cells, blocks of " + std::to_string(pm.blockSize()) + " cells"});
    canvas.finish();
    pictures.push_back(png);
    std::printf("\n");
  }

  // --- plan and drive every task ----------------------------------------------------------------
  t0 = Clock::now();
  const Planner planner(shared_map, config);
  const double planner_ms = msSince(t0);
  std::printf("  planner    prepared in %.1f ms (footprint checker, fallback block maps)\n\n",
              planner_ms);
  std::vector<TaskOutcome> outcomes;
  for (const DemoTask& task : tasks) {
    TaskOutcome out;
    out.name = task.name;
    const PlanResult plan = planner.plan(task.start, task.goal);
    const Trajectory& trajectory = plan.trajectory;
    out.planning_ms = plan.stats.planning_time_ms;
    out.plan_status = plan.status;
    out.length_m = plan.stats.length_m;
    out.direction_changes = plan.stats.direction_changes;
    const std::vector<TrajectorySample> samples =
        trajectory.empty() ? std::vector<TrajectorySample>{} : trajectory.sample(0.1);

    // The region both pictures of the task show: the path and the two footprints.
    std::vector<Vec2> region = footprintCorners(thor, task.start);
    for (const Vec2& p : footprintCorners(thor, task.goal)) region.push_back(p);
    for (const auto& s : samples) region.push_back(s.pose.position());

    {  // plan picture: spline forward blue / backward red, footprints along it (Fig. 14)
      const std::string png = (dir / ("demo_plan_" + out.name + ".png")).string();
      const render::View view = zoomed(region, site);
      render::Canvas c(png, view, render::Frame::standard(2));
      drawSite(c, pm);
      // Footprints along the path (about 20 over its length, at least 6 m apart) and at every
      // gear change, so the swept area and the manoeuvre can be read off the picture.
      const render::Color ghost{0.3, 0.3, 0.3, 0.5};
      const double spacing = std::max(6.0, out.length_m / 20.0);
      double next_s = spacing;
      for (std::size_t k = 1; k < samples.size(); ++k) {
        const bool gear_change = samples[k].segment != samples[k - 1].segment;
        if (gear_change) {
          c.drawPolygon(footprintCorners(thor, samples[k].pose), {0.3, 0.3, 0.3, 0.9},
                        {0.5, 0.5, 0.5, 0.12}, 1.5);
        } else if (samples[k].s >= next_s && out.length_m - samples[k].s > 0.5 * spacing) {
          c.drawPolygon(footprintCorners(thor, samples[k].pose), ghost, {0, 0, 0, 0}, 1.0);
          next_s = samples[k].s + spacing;
        }
      }
      // The lattice path the spline was made from (thin), then the trajectory itself.
      for (const PathSegment& seg : plan.segments) {
        std::vector<Vec2> pts;
        for (const Pose2& p : seg.waypoints) pts.push_back(p.position());
        render::Color col =
            seg.direction == Gear::Forward ? render::colors::kForward : render::colors::kBackward;
        col.a = 0.4;
        c.drawPolyline(pts, col, 1.5);
      }
      c.drawSamples(samples, 3.0);
      c.drawWaypoints(plan.segments, 3.0);
      c.drawPose(task.start, thor, render::colors::kStart, 2.5);
      c.drawPose(task.goal, thor, render::colors::kTarget, 2.5);
      auto legend = render::mapLegend(true, true, pm.blockSize());
      legend.push_back({"trajectory forward", render::colors::kForward});
      legend.push_back({"trajectory backward", render::colors::kBackward});
      legend.push_back({"lattice path (A*)", {0.1, 0.3, 0.95, 0.4}});
      legend.push_back({fmt("footprint every %.0f m", spacing), ghost, render::Swatch::Pose});
      legend.push_back({"footprint at gear change", {0.3, 0.3, 0.3}, render::Swatch::Pose});
      legend.push_back({"start pose", render::colors::kStart, render::Swatch::Pose});
      legend.push_back({"target pose", render::colors::kTarget, render::Swatch::Pose});
      decorate(c, site, legend,
               {"plan " + out.name + ": " + toString(plan.status),
                fmt("%.1f m, ", out.length_m) + std::to_string(out.direction_changes) +
                    " direction changes, " + fmt("%.1f ms", out.planning_ms)});
      c.finish();
      pictures.push_back(png);
    }

    // --- closed loop with exact localization (paper section IV, first series) ----------------
    if (plan && !trajectory.empty()) {
      SimulationProblem problem;
      problem.map = &site;
      problem.trajectory = trajectory;
      problem.start = task.start;
      problem.goal = task.goal;
      problem.vehicle = thor;
      problem.planning_time_ms = out.planning_ms;
      SimulationConfig sim_config;
      sim_config.localization = LocalizationMode::Exact;
      out.sim = simulate(problem, sim_config);
    } else {
      out.sim = noPathResult(plan.message, out.planning_ms);
    }

    {  // drive picture: planned path, driven path pink, start / target / final footprints
      const std::string png = (dir / ("demo_sim_" + out.name + ".png")).string();
      std::vector<Vec2> driven;
      driven.reserve(out.sim.trace.size());
      for (const TraceRow& r : out.sim.trace) driven.emplace_back(r.x, r.y);
      std::vector<Vec2> box = region;
      box.insert(box.end(), driven.begin(), driven.end());
      const render::View view = zoomed(box, site);
      render::Canvas c(png, view, render::Frame::standard(2));
      drawSite(c, pm);
      // The plan wide below, the driven path narrow on top: both stay visible where they agree.
      c.drawSamples(samples, 4.0);
      c.drawPolyline(driven, render::colors::kDriven, 2.0);
      // Final pose below the target, the target thinner on top: both outlines stay visible
      // when the machine arrives on the mark.
      c.drawPose(task.start, thor, render::colors::kStart, 2.5);
      if (!out.sim.trace.empty()) c.drawPose(out.sim.final_pose, thor, render::colors::kFinal, 3.0);
      c.drawPose(task.goal, thor, render::colors::kTarget, 1.5);
      auto legend = render::mapLegend(true, true, pm.blockSize());
      legend.push_back({"planned forward", render::colors::kForward});
      legend.push_back({"planned backward", render::colors::kBackward});
      legend.push_back({"driven (rear axle)", render::colors::kDriven});
      legend.push_back({"start pose", render::colors::kStart, render::Swatch::Pose});
      legend.push_back({"target pose", render::colors::kTarget, render::Swatch::Pose});
      legend.push_back({"final pose", render::colors::kFinal, render::Swatch::Pose});
      decorate(c, site, legend,
               {"drive " + out.name + " (exact localization): " + toString(out.sim.status),
                fmt("final error %.3f m, ", out.sim.final_position_error_m) +
                    fmt("%.2f deg, ", out.sim.final_heading_error_deg) +
                    fmt("min clearance %.2f m, ", out.sim.min_clearance_m) +
                    fmt("%.0f s", out.sim.duration_s)});
      c.finish();
      pictures.push_back(png);
    }
    outcomes.push_back(std::move(out));
  }

  // --- summary ---------------------------------------------------------------------------------
  std::printf("  %-14s %-10s %-14s %9s %8s %9s %11s %11s %10s\n", "task", "plan", "drive",
              "length_m", "changes", "plan_ms", "final_err_m", "heading_deg", "clear_m");
  bool all_reached = true;
  for (const TaskOutcome& o : outcomes) {
    const bool ran = o.sim.status != SimStatus::NoPath;
    all_reached = all_reached && o.sim.status == SimStatus::Reached;
    std::printf("  %-14s %-10s %-14s %9.1f %8d %9.1f ", o.name.c_str(), toString(o.plan_status),
                toString(o.sim.status), o.length_m, o.direction_changes, o.planning_ms);
    if (ran) {
      std::printf("%11.3f %11.2f %10.2f\n", o.sim.final_position_error_m,
                  o.sim.final_heading_error_deg, o.sim.min_clearance_m);
    } else {
      std::printf("%11s %11s %10s\n", "-", "-", "-");
    }
  }
  std::printf("\n  pictures:\n");
  for (const std::string& p : pictures) std::printf("    %s\n", p.c_str());
  std::printf("\n  %s\n",
              all_reached ? "every task reached its target" : "NOT every task reached its target");
  return all_reached ? 0 : 1;
}

}  // namespace

void addDemoCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("demo",
                                 "The embedded default: a built-in construction site, planned, "
                                 "driven in simulation and drawn");
  auto out_dir = std::make_shared<std::string>("out");
  sub->add_option("--out-dir", *out_dir, "Folder for the pictures (created if missing)")
      ->capture_default_str();
  sub->callback([&run, out_dir] { run = [out_dir] { return runDemo(*out_dir); }; });
}

}  // namespace sitenav::cli
