#include "sitenav/navigation/live_scenarios.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "generator_util.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planning_map.hpp"

namespace sitenav {

namespace {

constexpr std::array<std::pair<LiveFamily, const char*>, 6> kNames{{
    {LiveFamily::PileOnRoute, "pile_on_route"},
    {LiveFamily::ClosedDetour, "closed_detour"},
    {LiveFamily::ClosedNoDetour, "closed_no_detour"},
    {LiveFamily::ClosedReopened, "closed_reopened"},
    {LiveFamily::MoverCrossing, "mover_crossing"},
    {LiveFamily::MoverAlong, "mover_along"},
}};

using detail::Draw;
using detail::fill;

struct Passage {
  double y = 0.0, width = 0.0;  ///< [m] centre and width
};

/// The pose at arc length `s` along the whole trajectory.
Pose2 poseAlong(const Trajectory& t, double s) {
  for (const TrajectorySegment& seg : t.segments()) {
    if (s <= seg.curve.length()) return seg.poseAt(s);
    s -= seg.curve.length();
  }
  return t.segments().back().poseAt(t.segments().back().curve.length());
}

}  // namespace

namespace detail {
/// The route the machine would take on the static site (the default planner).
Trajectory plannedRoute(const GridMap& map, const Pose2& start, const Pose2& goal,
                        const VehicleParams& vehicle) {
  PlannerConfig pc;
  TrajectoryConfig tc;
  applyVehicleMargins(vehicle, pc, tc);
  pc.time_budget_s = 30.0;  // the generator must not depend on the machine's load
  auto pm = std::make_shared<const PlanningMap>(map, vehicle, pc);
  const PlanResult r = Planner(pm, pc, tc).plan(start, goal);
  return r ? r.trajectory : Trajectory{};
}

}  // namespace detail

const char* toString(LiveFamily f) {
  for (const auto& [k, n] : kNames)
    if (k == f) return n;
  return "unknown";
}

std::optional<LiveFamily> liveFamilyFromString(const std::string& s) {
  for (const auto& [k, n] : kNames)
    if (s == n) return k;
  return std::nullopt;
}

namespace {

/// The yard's wall across it (at x = xw, 3 m thick) and its passages.
struct Wall {
  double xw = 0.0;  ///< [m]
  std::vector<Passage> passages;
};

/// The wall with one passage or two, a few piles that stay, the start and the goal, into `sc`.
Wall buildYard(LiveFamily family, Draw& draw, double W, double H, LiveScenario& sc) {
  Wall wall;
  const double xw = wall.xw = std::round(draw(0.4, 0.6) * W);
  const bool two = family == LiveFamily::PileOnRoute || family == LiveFamily::ClosedDetour ||
                   family == LiveFamily::MoverCrossing || family == LiveFamily::MoverAlong;
  std::vector<Passage>& passages = wall.passages;
  if (two) {
    passages.push_back({draw(0.2, 0.35) * H, draw(12.0, 18.0)});
    passages.push_back({draw(0.65, 0.8) * H, draw(12.0, 18.0)});
  } else {
    passages.push_back({draw(0.35, 0.65) * H, draw(12.0, 18.0)});
  }
  double y = 0.0;
  for (const Passage& p : passages) {
    fill(sc.map, xw, y, xw + 2.0, p.y - 0.5 * p.width - 0.5);
    y = p.y + 0.5 * p.width + 0.5;
  }
  fill(sc.map, xw, y, xw + 2.0, H);
  // A few piles that stay (material, containers), clear of the passages, start and goal.
  sc.start = Pose2{draw(18.0, 28.0), draw(0.3, 0.7) * H, draw(-0.5, 0.5)};
  sc.goal = Pose2{W - draw(22.0, 32.0), draw(0.3, 0.7) * H, draw(-0.5, 0.5)};
  for (int n = static_cast<int>(draw(2.0, 6.0)); n > 0; --n) {
    const double cx = draw(10.0, W - 10.0), cy = draw(8.0, H - 8.0), hw = draw(2.0, 5.0),
                 hh = draw(2.0, 5.0);
    bool clear = (Vec2(cx, cy) - sc.start.position()).norm() > 22.0 &&
                 (Vec2(cx, cy) - sc.goal.position()).norm() > 22.0 && std::abs(cx - xw) > 14.0;
    if (clear) fill(sc.map, cx - hw, cy - hh, cx + hw, cy + hh);
  }
  return wall;
}

/// The passage the route takes: where it crosses the wall.
Passage usedPassage(const Trajectory& route, const Wall& wall) {
  const double length = route.length();
  Passage used = wall.passages.front();
  for (double s = 0.0; s <= length; s += 0.5) {
    const Pose2 p = poseAlong(route, s);
    if (std::abs(p.x - (wall.xw + 1.0)) < 0.5) {
      for (const Passage& q : wall.passages)
        if (std::abs(p.y - q.y) < std::abs(p.y - used.y)) used = q;
      break;
    }
  }
  return used;
}

SiteEvent siteEvent(double t, const SiteBox& b, int id, bool add) {
  SiteEvent e;
  e.t = t;
  e.add = add;
  e.box = b;
  e.box_id = id;
  return e;
}

/// The family's boxes (a pile on the route, the passage closed) into `sc`.
void addBoxes(LiveFamily family, Draw& draw, const Trajectory& route, const Wall& wall,
              LiveScenario& sc) {
  const double length = route.length(), xw = wall.xw;
  SiteDynamics& d = sc.dynamics;
  if (family == LiveFamily::PileOnRoute) {
    const double t = draw(3.0, 15.0);
    // Ahead of where the machine can be by then, before the wall (a pile in the passage would be
    // ClosedDetour).
    const double s = std::clamp(draw(1.4 * t + 20.0, 1.4 * t + 45.0), 0.0, length - 25.0);
    const Pose2 p = poseAlong(route, s);
    if (std::abs(p.x - xw) < 12.0) return;  // too near the wall: a quiet site instead
    d.events.push_back(
        siteEvent(t, SiteBox{p.x, p.y, p.yaw, draw(6.0, 12.0), draw(8.0, 14.0)}, 0, true));
    return;
  }
  const Passage used = usedPassage(route, wall);
  const SiteBox fence{xw + 1.0, used.y, 0.0, 5.0, used.width + 3.0};
  // Closed long before the machine can get there (it drives at most 1.4 m/s).
  const double reach_t = std::max(0.0, (xw - sc.start.x - 15.0) / 1.4);
  const double t = std::min(draw(3.0, 15.0), 0.5 * reach_t);
  d.events.push_back(siteEvent(t, fence, 0, true));
  if (family == LiveFamily::ClosedReopened)
    d.events.push_back(siteEvent(t + draw(40.0, 100.0), fence, 0, false));
  sc.path_exists = family != LiveFamily::ClosedNoDetour;
}

/// The family's mover (crossing the route, or driving along it) into `sc`.
void addMover(LiveFamily family, Draw& draw, const Trajectory& route, const Wall& wall, double H,
              LiveScenario& sc) {
  Mover m;
  if (family == LiveFamily::MoverCrossing) {
    m.speed = draw(1.0, 3.0);
    m.start_t = draw(0.0, 20.0);
    m.loop = true;
    const double x = draw(0.3, 0.8) * (wall.xw - sc.start.x) + sc.start.x;
    m.path = {Vec2(x, 5.0), Vec2(x, H - 5.0)};
    sc.dynamics.movers.push_back(m);
    return;
  }
  const double length = route.length();
  m.speed = draw(0.6, 0.9);
  m.start_t = 0.0;
  const double s0 = draw(25.0, 35.0), run = std::min(draw(30.0, 50.0), length - s0 - 20.0);
  for (double s = s0; s <= s0 + run; s += 5.0) m.path.push_back(poseAlong(route, s).position());
  const Pose2 last = poseAlong(route, s0 + run);
  const double side = draw(0.0, 1.0) < 0.5 ? 1.0 : -1.0;  // turns off to a side and parks
  m.path.push_back(last.position() + 18.0 * side * Vec2(-std::sin(last.yaw), std::cos(last.yaw)));
  if (m.path.size() >= 2) sc.dynamics.movers.push_back(m);
}

}  // namespace

LiveScenario generateLiveScenario(LiveFamily family, std::uint64_t seed) {
  Draw draw(seed * 8 + static_cast<std::uint64_t>(family));
  const double W = std::round(draw(160.0, 260.0)), H = std::round(draw(70.0, 110.0));
  LiveScenario sc{GridMap(static_cast<int>(W), static_cast<int>(H), 1.0), {}, {}, {}, true};
  const Wall wall = buildYard(family, draw, W, H, sc);
  const Trajectory route = detail::plannedRoute(sc.map, sc.start, sc.goal);
  if (route.empty()) return sc;  // no route on the static site: the generator's caller counts it
  if (family == LiveFamily::MoverCrossing || family == LiveFamily::MoverAlong)
    addMover(family, draw, route, wall, H, sc);
  else
    addBoxes(family, draw, route, wall, sc);
  return sc;
}

}  // namespace sitenav
