// `sitenav simulate SCENARIO.yaml`: plans the scenario's drive, then drives it in closed loop
// (paper section IV) and writes result.json (docs/FORMATS.md) and optionally a picture like the
// paper's Figs. 11-14: planned path (blue forward, red backward), driven rear-axle path (pink),
// footprints at start, target and final pose. `--runs N > 1` runs the seeded Monte Carlo.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/foxglove_log.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/monte_carlo_json.hpp"
#include "sitenav/io/result_json.hpp"
#include "sitenav/io/scenario_io.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/render/canvas.hpp"
#include "sitenav/simulation/monte_carlo.hpp"
#include "sitenav/simulation/run_setup.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string runs_text, seed_text, threads_text;
  int runs = 1;
  std::uint64_t seed = 0;
  bool seed_given = false;
  int threads = 0;
  std::string output;
  std::string image;
  std::string mcap;
};

std::string secondsText(double t) {
  return std::to_string(static_cast<int>(std::lround(t))) + " s";
}

// A changing site: the boxes (with the time they appear, and go), the movers' paths and, of one
// run, the lane stretches the route kept off, where the machine held for movers, the closest
// approach to one and what the machine hit.
void drawChanges(render::Canvas& c, const io::Scenario& sc, const SimResult* run) {
  const SiteDynamics& dyn = sc.dynamics;
  namespace col = render::colors;
  for (const SiteEvent& e : dyn.events) {
    if (!e.add) continue;
    const OrientedBox b = toOrientedBox(e.box);
    c.drawBox(b, col::kSiteBox, col::kSiteBoxFill, 2.0);
    std::string label = "t " + secondsText(e.t);
    for (const SiteEvent& r : dyn.events)
      if (!r.add && r.box_id == e.box_id) label += " - " + secondsText(r.t);
    c.drawText(b.centre, label, col::kSiteBox, 13);
  }
  if (run)
    for (const SiteBox& b : run->avoided_stretches)
      c.drawBox(toOrientedBox(b), col::kNoCrossing, col::kNoCrossing, 1.0);
  for (std::size_t i = 0; i < dyn.movers.size(); ++i) {
    const Mover& m = dyn.movers[i];
    c.drawPolyline(m.path, col::kMover, 2.0);
    c.drawText(m.path.front(), "mover " + std::to_string(i), col::kMover, 12);
  }
  if (!run) return;
  for (const YieldRecord& y : run->yield_records) {
    if (!y.hold_pose) continue;
    c.drawPose(*y.hold_pose, sc.vehicle, col::kHold, 1.5);
    c.drawText(y.hold_pose->position(),
               "hold " + secondsText(y.t_start) + " - " + secondsText(y.t_end) + " (" +
                   toString(y.reason) + ")",
               col::kHold, 12);
  }
  const auto moverBox = [&](int i, double t) {
    return moverAt(dyn.movers[static_cast<std::size_t>(i)], t).box;
  };
  const MoverApproach& a = run->closest_mover_approach;
  if (a.mover >= 0 && !run->collision) {
    c.drawBox(moverBox(a.mover, a.t), col::kContact, col::kMoverFill, 1.5);
    char text[96];
    std::snprintf(text, sizeof text, "closest: %.2f m to mover %d at t %.1f s", a.distance_m,
                  a.mover, a.t);
    c.drawText(moverBox(a.mover, a.t).centre, text, col::kContact, 12);
  }
  if (run->collision) {
    const CollisionRecord& k = *run->collision;
    if (k.with == ContactWith::Mover)
      c.drawBox(moverBox(k.index, k.t), col::kContact, col::kMoverFill, 3.0);
    c.drawPose(k.pose, sc.vehicle, col::kContact, 3.0);
    char text[96];
    std::snprintf(text, sizeof text, "hit %s %d at t %.1f s", toString(k.with), k.index, k.t);
    c.drawText(k.pose.position(), text, col::kContact, 14);
  }
}

void changesLegend(std::vector<render::LegendEntry>& legend, const SiteDynamics& dyn,
                   const SimResult* run) {
  using render::Swatch;
  namespace col = render::colors;
  if (std::any_of(dyn.events.begin(), dyn.events.end(), [](const SiteEvent& e) { return e.add; }))
    legend.push_back({"box (appears at t, goes at t)", col::kSiteBox, Swatch::Area});
  if (!dyn.movers.empty()) legend.push_back({"mover's path", col::kMover});
  if (!run) return;
  if (!run->avoided_stretches.empty())
    legend.push_back({"lane stretch not crossed (short gaps)", col::kNoCrossing, Swatch::Area});
  if (std::any_of(run->yield_records.begin(), run->yield_records.end(),
                  [](const YieldRecord& y) { return y.hold_pose.has_value(); }))
    legend.push_back({"held for a mover", col::kHold, Swatch::Pose});
  if (run->collision)
    legend.push_back({"contact (what was hit)", col::kContact, Swatch::Pose});
  else if (run->closest_mover_approach.mover >= 0)
    legend.push_back({"mover at the closest approach", col::kContact, Swatch::Area});
}

// One run (with its estimate and GPS fixes when localization is noisy) or, with several runs,
// every driven path overlaid as in the paper's Figs. 15-19, with each run's final position.
void drawRuns(const std::string& path, const PlanningMap& pm, const PlanResult& plan,
              const io::Scenario& sc, const std::vector<const SimResult*>& runs,
              const std::string& caption) {
  const bool single = runs.size() == 1;
  std::vector<Vec2> box{sc.start.position(), sc.goal.position()};
  for (const Mover& m : sc.dynamics.movers) box.insert(box.end(), m.path.begin(), m.path.end());
  // Every plan driven (a changing site), else the one plan.
  std::vector<std::vector<TrajectorySample>> plans;
  if (single && !runs.front()->plans.empty()) {
    for (const Trajectory& t : runs.front()->plans) plans.push_back(t.sample(0.25));
  } else {
    plans.push_back(plan.trajectory.sample(0.25));
  }
  for (const auto& samples : plans)
    for (const auto& s : samples) box.push_back(s.pose.position());
  std::vector<std::vector<Vec2>> driven(runs.size());
  std::vector<Vec2> finals;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    driven[i].reserve(runs[i]->trace.size());
    for (const TraceRow& t : runs[i]->trace) driven[i].emplace_back(t.x, t.y);
    if (!runs[i]->trace.empty()) finals.push_back(runs[i]->final_pose.position());
    box.insert(box.end(), driven[i].begin(), driven[i].end());
  }
  render::View view = render::View::around(box, 15.0, 8.0);
  // About 1000 px across the drive; the caption, legend and scale bar go in bands around it.
  const Vec2 extent = view.max - view.min;
  view.pixels_per_metre = std::clamp(1000.0 / std::max(extent.x(), extent.y()), 3.0, 24.0);
  const render::FittedCaption fitted = render::fitCaption(view, {sc.source, caption});
  render::Canvas c(path, view, fitted.frame);
  c.drawCellGrid(pm.original(), render::colors::kCellGrid, 10.0);
  c.drawMap(pm.original(), &pm.grown(), &pm.blocks());
  const bool noisy = sc.simulation.localization != LocalizationMode::Exact;
  if (single && noisy) {
    std::vector<Vec2> fixes, estimated;
    for (const GpsFix& f : runs.front()->gps_fixes) fixes.push_back(f.position);
    for (const Pose2& p : runs.front()->estimates) estimated.push_back(p.position());
    c.drawPoints(fixes, render::colors::kGps, 1.5);
    c.drawPolyline(estimated, render::colors::kEstimate, 1.0);
  }
  drawChanges(c, sc, single ? runs.front() : nullptr);
  // Earlier plans thinner: the last one is what the machine drove to the end.
  for (std::size_t i = 0; i < plans.size(); ++i)
    c.drawSamples(plans[i], i + 1 == plans.size() ? 4.0 : 2.0);
  render::Color path_color = render::colors::kDriven;
  if (!single) path_color.a = 0.5;
  for (const auto& d : driven) c.drawPolyline(d, path_color, single ? 2.0 : 1.0);
  c.drawPose(sc.start, sc.vehicle, render::colors::kStart, 2.5);
  c.drawPose(sc.goal, sc.vehicle, render::colors::kTarget, 2.5);
  if (single && !runs.front()->trace.empty())
    c.drawPose(runs.front()->final_pose, sc.vehicle, render::colors::kFinal, 2.0);
  if (!single) c.drawPoints(finals, render::colors::kFinal, 2.0);
  using render::Swatch;
  std::vector<render::LegendEntry> legend = render::mapLegend(true, true, pm.blockSize());
  if (c.shadedOutside())
    legend.push_back({"outside the map", render::colors::kOutside, Swatch::Area});
  legend.insert(legend.end(), {{"planned forward", render::colors::kForward},
                               {"planned backward", render::colors::kBackward},
                               {single ? "driven (rear axle)" : "driven, every run", path_color},
                               {"start pose", render::colors::kStart, Swatch::Pose},
                               {"target pose", render::colors::kTarget, Swatch::Pose},
                               {single ? "final pose" : "final positions", render::colors::kFinal,
                                single ? Swatch::Pose : Swatch::Dot}});
  changesLegend(legend, sc.dynamics, single ? runs.front() : nullptr);
  if (plans.size() > 1) legend.push_back({"earlier plans (thin)", render::colors::kForward});
  if (single && noisy) {
    legend.push_back({"estimated (localization)", render::colors::kEstimate});
    legend.push_back({"GPS fixes", render::colors::kGps, Swatch::Dot});
  }
  if (c.pixelsPerMetre() * pm.original().resolution() >= 10.0)
    legend.push_back({"cell grid", render::colors::kCellGrid});
  c.drawLegend(legend);
  c.drawCaption(fitted.lines);
  c.drawScaleBar();
  c.finish();
}

std::string runCaption(const io::Scenario& sc, const SimResult& r) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%s (%s): final %.3f m, %.2f deg; lateral RMS %.3f m, max %.3f m",
                toString(r.status), toString(sc.simulation.localization), r.final_position_error_m,
                r.final_heading_error_deg, r.rms_lateral_error_m, r.max_lateral_error_m);
  return line;
}

/// The most runs `--image` draws (each run's path is kept, thinned to 0.25 m).
constexpr int kMaxDrawnRuns = 1000;

int runSimulate(const SimulateOptions& opt) {
  if (!opt.image.empty()) {
    const std::string ext = std::filesystem::path(opt.image).extension().string();
    if (ext != ".png" && ext != ".svg")
      throw InputError("--image", "'" + opt.image + "': the picture must be a .png or .svg file");
    if (opt.runs > kMaxDrawnRuns)
      throw InputError("--image", "draws at most " + std::to_string(kMaxDrawnRuns) +
                                      " runs, --runs is " + std::to_string(opt.runs));
  }
  if (!opt.mcap.empty() && opt.runs > 1)
    throw InputError("--mcap", "logs one run: give --runs 1 (or leave --runs out)");
  io::Scenario sc = io::loadScenario(opt.scenario);
  if (opt.seed_given) sc.simulation.seed = opt.seed;
  PreparedRun prepared = io::prepareScenario(sc);
  const PlanResult& plan = prepared.plan;

  if (opt.runs > 1) {
    if (!plan) {
      std::cerr << "sitenav simulate: planning failed: " << toString(plan.status) << ": "
                << plan.message << '\n';
      return 1;
    }
    MonteCarloConfig mc;
    mc.runs = opt.runs;
    mc.seed = sc.simulation.seed;
    mc.threads = opt.threads;
    if (!opt.image.empty()) mc.trace_spacing_m = 0.25;
    // A person at a terminal sees one line rewritten in place; a log gets a line every tenth.
    auto progress =
        std::make_shared<ProgressReporter>(stderr, isatty(2) == 1, "sitenav simulate", "runs");
    mc.progress = [progress](int done, int total) { progress->update(done, total); };
    const MonteCarloResult res = driveRuns(sc, prepared, mc);
    if (!opt.output.empty()) io::writeMonteCarloJson(opt.output, res, mc.seed);
    const MonteCarloSummary& s = res.summary;
    if (!opt.image.empty()) {
      std::vector<const SimResult*> runs;
      for (const SimResult& r : res.runs) runs.push_back(&r);
      char line[256];
      std::snprintf(line, sizeof line,
                    "%d runs (%s): %d reached, final error p50 %.3f m p95 %.3f m, contacts %d",
                    s.runs, toString(sc.simulation.localization), s.reached,
                    s.final_position_error_m.p50, s.final_position_error_m.p95, s.contacts);
      drawRuns(opt.image, *prepared.planning_map, plan, sc, runs, line);
    }
    std::printf(
        "%d runs: success %.1f %%, final error p50 %.3f m p95 %.3f m, heading p95 %.2f deg, "
        "contacts %d\n",
        s.runs, 100.0 * s.success_rate, s.final_position_error_m.p50, s.final_position_error_m.p95,
        s.final_heading_error_deg.p95, s.contacts);
    return s.reached == s.runs ? 0 : 1;
  }

  const SimResult r = driveRun(sc, prepared, !opt.image.empty());
  if (!opt.output.empty()) io::writeResultJson(opt.output, r, true);
  if (!opt.mcap.empty()) io::writeRunMcap(opt.mcap, sc, prepared, r);
  if (!opt.image.empty())
    drawRuns(opt.image, *prepared.planning_map, plan, sc, {&r}, runCaption(sc, r));
  std::printf(
      "%s: final error %.3f m, %.2f deg; lateral RMS %.3f m, max %.3f m; clearance %.2f m; "
      "%.1f s, %.1f m; planning %.1f ms\n",
      toString(r.status), r.final_position_error_m, r.final_heading_error_deg,
      r.rms_lateral_error_m, r.max_lateral_error_m, r.min_clearance_m, r.duration_s, r.distance_m,
      r.planning_time_ms);
  if (r.status != SimStatus::Reached && !r.message.empty())
    std::cerr << "sitenav simulate: " << r.message << '\n';
  return r.status == SimStatus::Reached ? 0 : 1;
}

}  // namespace

void addSimulateCommand(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand(
      "simulate", "Plan a scenario's drive and follow it in closed loop (result.json, picture)");
  sub->add_option("scenario", opt->scenario, "Scenario YAML (docs/FORMATS.md; required)");
  sub->add_option("--runs", opt->runs_text, "Number of seeded runs, 1..100000 (> 1: Monte Carlo)");
  sub->add_option("--seed", opt->seed_text, "Base seed, 0..2^64-1 (overrides simulation.seed)");
  sub->add_option("--threads", opt->threads_text,
                  "Worker threads for --runs, 0..256 (0 = all cores)");
  sub->add_option("-o,--output", opt->output, "result.json to write");
  sub->add_option("--image", opt->image, "Picture of the run (.png or .svg)");
  sub->add_option("--mcap", opt->mcap,
                  "Foxglove log of the run (MCAP: /map /plan /tf /machine /estimate /movers "
                  "/boxes /events; one run)");
  sub->callback([&run, opt] {
    run = [opt] {
      SimulateOptions& o = *opt;
      requireOption("scenario", o.scenario);
      if (!o.runs_text.empty())
        o.runs = static_cast<int>(parseIntegerOption("--runs", o.runs_text, 1, 100'000));
      if (!o.threads_text.empty())
        o.threads = static_cast<int>(parseIntegerOption("--threads", o.threads_text, 0, 256));
      o.seed_given = !o.seed_text.empty();
      if (o.seed_given) o.seed = parseSeedOption("--seed", o.seed_text);
      return runSimulate(o);
    };
  });
}

}  // namespace sitenav::cli
