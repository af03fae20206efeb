// `sitenav plan`: lattice plan + verified B-spline trajectory (paper section II, issue 4).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "sitenav/core/parallel.hpp"
#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/foxglove_log.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/numbers.hpp"
#include "sitenav/io/plan_json.hpp"
#include "sitenav/io/query_csv.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/render/canvas.hpp"

namespace sitenav::cli {

namespace {

struct PlanOptions {
  std::string map, start, goal, vehicle, config, output, image, queries, csv, time_budget, mcap;
  std::optional<std::string> threads;  ///< --threads: batch workers (unset: every core)
  bool cells = false;                  ///< --start / --goal in map cells (column, row from the top)
};

void drawPlan(const std::string& path, const PlanningMap& pm, const PlanResult& r,
              const Pose2& start, const Pose2& goal) {
  const VehicleParams& v = pm.vehicle();
  std::vector<Vec2> pts;
  auto addPose = [&](const Pose2& p) {
    for (const Vec2& c : v.footprint(p)) pts.push_back(c);
  };
  addPose(start);
  addPose(goal);
  const auto samples = r.trajectory.sample(0.25);
  for (const auto& s : samples) pts.push_back(s.pose.position());
  for (const auto& seg : r.segments)
    for (const auto& w : seg.waypoints) pts.push_back(w.position());
  const double margin = std::max(3.0 * v.length(), 10.0 * pm.original().resolution());
  render::View view = render::View::around(pts, margin, 0.0);
  // Stay on the map where it is smaller than the box.
  const GridMap& m = pm.original();
  const Vec2 mlo = m.origin(), mhi = m.origin() + Vec2(m.width(), m.height()) * m.resolution();
  view.min = view.min.cwiseMax(mlo);
  view.max = view.max.cwiseMin(mhi);
  if (!(view.max.x() > view.min.x() && view.max.y() > view.min.y())) view = render::View::of(m);
  const double span = std::max(view.max.x() - view.min.x(), view.max.y() - view.min.y());
  view.pixels_per_metre = std::clamp(1400.0 / span, 1.0, 400.0);
  char line[256];
  std::vector<std::string> cap;
  if (r)
    std::snprintf(line, sizeof line, "plan: %s  %.1f m  %d gear change(s)  (%s)",
                  toString(r.status), r.stats.length_m, r.stats.direction_changes,
                  toString(r.strategy));
  else  // no length to show: the status and the reason, the message below
    std::snprintf(line, sizeof line, "plan: %s (%s)", toString(r.status), toString(r.reason));
  cap.emplace_back(line);
  if (r) {
    std::snprintf(line, sizeof line, "max |k| %.3f 1/m (limit %.3f)  min clearance %.2f m",
                  r.stats.max_abs_curvature, v.maxCurvature(), r.stats.min_clearance_m);
    cap.emplace_back(line);
  } else {
    cap.push_back(r.message);
  }
  // Title, legend and scale bar in bands around the map: none of them hides the start or target;
  // the caption wrapped to the picture's width, whole.
  const render::FittedCaption fitted = render::fitCaption(view, cap);
  render::Canvas canvas(path, view, fitted.frame);
  canvas.drawCellGrid(m);
  canvas.drawMap(m, &pm.grown(), &pm.blocks());
  // The footprint at each lattice waypoint (as in the paper's Figs. 12-14), light.
  const render::Color fwd_print{0.1, 0.3, 0.95, 0.35}, back_print{0.9, 0.1, 0.1, 0.35};
  bool any_forward = false, any_backward = false;
  for (const auto& seg : r.segments) {
    (seg.direction == Gear::Forward ? any_forward : any_backward) = true;
    for (const auto& w : seg.waypoints)
      canvas.drawPose(w, v, seg.direction == Gear::Forward ? fwd_print : back_print, 1.0);
  }
  if (!samples.empty()) canvas.drawSamples(samples, 3.0);
  canvas.drawWaypoints(r.segments, 3.0);
  canvas.drawPose(start, v, render::colors::kStart, 2.5);
  canvas.drawPose(goal, v, render::colors::kTarget, 2.5);
  canvas.drawCaption(fitted.lines);
  using render::Swatch;
  std::vector<render::LegendEntry> legend = render::mapLegend(true, true, pm.blockSize());
  legend.insert(legend.end(), {{"forward (spline, waypoints)", render::colors::kForward},
                               {"backward (spline, waypoints)", render::colors::kBackward}});
  if (any_forward) legend.push_back({"footprint at forward waypoint", fwd_print, Swatch::Pose});
  if (any_backward) legend.push_back({"footprint at backward waypoint", back_print, Swatch::Pose});
  legend.insert(legend.end(), {{"start pose", render::colors::kStart, Swatch::Pose},
                               {"target pose", render::colors::kTarget, Swatch::Pose}});
  if (canvas.pixelsPerMetre() * m.resolution() >= 8.0) {  // drawCellGrid's threshold
    std::snprintf(line, sizeof line, "cell grid (%g m)", m.resolution());
    legend.push_back({line, render::colors::kCellGrid});
  }
  canvas.drawLegend(legend);
  canvas.drawScaleBar();
  canvas.finish();
}

struct Site {
  VehicleParams vehicle;
  std::shared_ptr<const PlanningMap> map;
  std::unique_ptr<Planner> planner;
};

// The site prepared once: vehicle, planner settings, map, grown and block maps.
Site prepareSite(const PlanOptions& o) {
  Site site;
  if (!o.vehicle.empty()) site.vehicle = loadVehicleFile(o.vehicle);
  PlannerConfig config;  // unset margins are the machine's (PlannerConfig, TrajectoryConfig)
  TrajectoryConfig tconfig;
  if (!o.config.empty()) loadPlannerSettingsFile(o.config, config, tconfig);
  if (!o.time_budget.empty()) {
    double s = 0.0;
    if (!parseDecimal(o.time_budget, s) || !(s > 0.0 && s <= 3600.0))
      throw InputError("--time-budget",
                       "must be a number of seconds in (0, 3600], got '" + o.time_budget + "'");
    config.time_budget_s = s;
  }
  GridMap map = loadMap(o.map);
  try {  // the library's one way in (the README's Embedding example does the same)
    site.planner = std::make_unique<Planner>(std::move(map), site.vehicle, config, tconfig);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.config.empty() ? o.map : o.config, e.what());
  }
  site.map = site.planner->mapPtr();
  return site;
}

// Plans every query on `threads` workers sharing one planner (plan() is safe to call at once;
// each call's planning time is its own wall time). A row is written as soon as it and every row
// before it are done: the file is in query order, as one thread writes it. Returns the ok count.
std::size_t planRows(const Planner& planner, const std::vector<io::PlanQuery>& queries, int threads,
                     std::ostream& out) {
  const bool progress = ::isatty(STDERR_FILENO) == 1;
  const std::size_t n = queries.size();
  std::vector<std::string> rows(n);
  std::vector<char> done(n, 0);
  std::size_t written = 0, ok = 0;
  std::mutex mutex;  // rows, done, written, ok, `out` and stderr
  parallelFor(static_cast<int>(n), threads, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    const PlanResult r = planner.plan(queries[i].start, queries[i].goal);
    std::string row = io::planCsvRow(i, r);
    const std::lock_guard<std::mutex> lock(mutex);
    ok += r ? 1 : 0;
    rows[i] = std::move(row);
    done[i] = 1;
    for (; written < n && done[written]; ++written) {
      out << rows[written] << '\n';
      std::string().swap(rows[written]);
      if (progress) std::fprintf(stderr, "\r%zu/%zu queries", written + 1, n);
    }
  });
  if (progress) std::fputc('\n', stderr);
  return ok;
}

// `--threads N`: 1..256 workers; unset, every core.
int batchThreads(const std::optional<std::string>& text) {
  if (!text) return workerThreads(0);
  return static_cast<int>(parseIntegerOption("--threads", *text, 1, 256));
}

// `--queries Q.csv --csv OUT.csv`: every query on the site prepared once, a row each.
int runBatch(const PlanOptions& o) {
  requireOption("--csv", o.csv);
  if (!o.start.empty() || !o.goal.empty() || !o.output.empty() || !o.image.empty() ||
      !o.mcap.empty())
    throw InputError("--queries", "cannot be combined with --start, --goal, -o, --image or --mcap");
  if (o.cells) throw InputError("--cells", "goes with --start and --goal, not with --queries");
  const int threads = batchThreads(o.threads);
  const std::vector<io::PlanQuery> queries = io::loadQueryCsv(o.queries);
  const Site site = prepareSite(o);
  std::ofstream out(o.csv);
  if (!out) throw InputError(o.csv, "cannot write file");
  out << io::planCsvHeader() << '\n';
  const std::size_t ok = planRows(*site.planner, queries, threads, out);
  out.close();
  if (!out) throw InputError(o.csv, "write error");
  std::printf("%zu queries: %zu ok, %zu failed\n", queries.size(), ok, queries.size() - ok);
  return 0;
}

int runPlan(const PlanOptions& o) {
  requireOption("--map", o.map);
  if (!o.queries.empty()) return runBatch(o);
  if (!o.csv.empty()) throw InputError("--csv", "needs --queries");
  if (o.threads) throw InputError("--threads", "needs --queries");
  requireOption("--start", o.start);
  requireOption("--goal", o.goal);
  if (!o.image.empty()) {
    const std::string ext = std::filesystem::path(o.image).extension().string();
    if (ext != ".png" && ext != ".svg")
      throw InputError("--image", "'" + o.image + "': the picture must be a .png or .svg file");
  }
  Pose2 start = parsePose("--start", o.start);
  Pose2 goal = parsePose("--goal", o.goal);
  const Site site = prepareSite(o);
  if (o.cells) {
    const GridMap& m = site.map->original();
    const Vec2 s = cellToWorld("--start", o.start, start.position(), m);
    const Vec2 g = cellToWorld("--goal", o.goal, goal.position(), m);
    start = {s.x(), s.y(), start.yaw};
    goal = {g.x(), g.y(), goal.yaw};
  }
  requireOnMap(site.map->original(), start.position(), "--start", o.map);
  requireOnMap(site.map->original(), goal.position(), "--goal", o.map);
  const VehicleParams& vehicle = site.vehicle;
  const PlanResult r = site.planner->plan(start, goal);
  if (!o.output.empty()) writePlanJson(o.output, r);
  if (!o.image.empty()) drawPlan(o.image, *site.map, r, start, goal);
  if (!o.mcap.empty()) io::writePlanMcap(o.mcap, *site.map, r, start, goal);
  std::printf("status %s\nreason %s\n%s\n", toString(r.status), toString(r.reason),
              r.message.c_str());
  if (r) {
    std::printf("segments %zu (", r.trajectory.segments().size());
    for (std::size_t i = 0; i < r.trajectory.segments().size(); ++i)
      std::printf("%s%s", i ? " " : "", toString(r.trajectory.segments()[i].direction));
    std::printf(
        ")\nlength %.2f m\ndirection changes %d\nmax |curvature| %.4f 1/m (limit %.4f)\n"
        "min clearance %.2f m\n",
        r.stats.length_m, r.stats.direction_changes, r.stats.max_abs_curvature,
        vehicle.maxCurvature(), r.stats.min_clearance_m);
  }
  std::printf("strategy %s\nexpansions %zu\nrepairs %d\ntrivial %s\nplanning time %.2f ms\n",
              toString(r.strategy), r.stats.expansions, r.stats.repairs,
              r.stats.trivial ? "yes" : "no", r.stats.planning_time_ms);
  if (!r) {
    std::cerr << "sitenav plan: " << toString(r.status) << ": " << r.message << '\n';
    return r.status == PlanStatus::InvalidInput ? 2 : 1;
  }
  return 0;
}

}  // namespace

void addPlanCommand(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand(
      "plan", "Plan a drivable, verified B-spline trajectory from a start to a target pose");
  sub->add_option("--map", opts->map,
                  "Site map: ROS map_server .yaml, MovingAI .map or .grid (required)");
  sub->add_option("--start", opts->start,
                  "Start pose x,y,yaw_deg (rear axle, world metres; required)");
  sub->add_option("--goal", opts->goal, "Target pose x,y,yaw_deg (required)");
  sub->add_option("--vehicle", opts->vehicle,
                  "Vehicle YAML (default: built-in Thor, vehicles/thor.yaml)");
  sub->add_option("--config", opts->config,
                  "Planner YAML (PlannerConfig keys, optional trajectory: {...})");
  sub->add_flag(
      "--cells", opts->cells,
      "--start/--goal x,y are map cells: column, row from the top (MovingAI), the cell centre");
  sub->add_option("-o,--output", opts->output, "Write plan.json (docs/FORMATS.md)");
  sub->add_option("--image", opts->image, "Draw the plan (.png or .svg)");
  sub->add_option("--mcap", opts->mcap,
                  "Foxglove log of the plan (MCAP, JSON; /map /plan /tf /machine /events ...)");
  sub->add_option("--time-budget", opts->time_budget,
                  "One deadline for each query [s] (default 1, config key time_budget_s)");
  sub->add_option(
      "--queries", opts->queries,
      "Batch: query CSV (header sx,sy,syaw_deg,gx,gy,gyaw_deg), the site prepared once");
  sub->add_option("--csv", opts->csv,
                  "Batch: result CSV (index,status,reason,length_m,planning_time_ms,strategy,...)");
  sub->add_option("--threads", opts->threads,
                  "Batch: worker threads sharing the prepared site, 1..256 (default: all cores); "
                  "the rows are those of one thread");
  sub->callback([opts, &run] { run = [opts] { return runPlan(*opts); }; });
}

}  // namespace sitenav::cli
