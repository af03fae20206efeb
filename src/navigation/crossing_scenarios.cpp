#include "sitenav/navigation/crossing_scenarios.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "generator_util.hpp"
#include "sitenav/navigation/crossing_choice.hpp"

namespace sitenav {

namespace {

constexpr std::array<std::pair<CrossingFamily, const char*>, 6> kNames{{
    {CrossingFamily::Shuttle, "shuttle"},
    {CrossingFamily::Pair, "pair"},
    {CrossingFamily::Corner, "corner"},
    {CrossingFamily::ParkedStart, "parked_start"},
    {CrossingFamily::TwoLanes, "two_lanes"},
    {CrossingFamily::Fast, "fast"},
}};

using detail::Draw;

/// A lane: the polyline its trucks drive (from wall to wall) and their rectangle.
struct Lane {
  std::vector<Vec2> path;
  double half_length = 4.0, half_width = 1.5;
};

/// [m] from the footprint at `p` to the lane's swept area.
double laneDistance(const Pose2& p, const Lane& lane, const VehicleParams& v) {
  const OrientedBox fp = footprintBox(p, v);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < lane.path.size(); ++i)
    d = std::min(d, distance(fp, sweptAlong(lane.path[i - 1], lane.path[i], lane.half_length,
                                            lane.half_width)));
  return d;
}

/// A straight lane from the bottom wall to the top one through (x, H/2), tilted by `tilt` [rad]
/// from north; its trucks' rectangles reach into the walls at the turning points.
Lane straightLane(double x, double tilt, double H, double half_length, double half_width,
                  Draw& draw) {
  Lane lane;
  lane.half_length = half_length;
  lane.half_width = half_width;
  const Vec2 u(std::sin(tilt), std::cos(tilt));
  const double reach = half_length * std::cos(tilt);  // the rectangle's end beyond its centre
  const double y0 = 1.0 + reach * draw(0.2, 0.9), y1 = H - 1.0 - reach * draw(0.2, 0.9);
  const Vec2 mid(x, 0.5 * H);
  lane.path = {mid + (y0 - 0.5 * H) / u.y() * u, mid + (y1 - 0.5 * H) / u.y() * u};
  return lane;
}

Mover truckOn(const Lane& lane, double speed, Draw& draw) {
  Mover m;
  m.length = 2.0 * lane.half_length;
  m.width = 2.0 * lane.half_width;
  m.speed = speed;
  m.loop = true;
  m.path = lane.path;
  double total = 0.0;
  for (std::size_t i = 1; i < lane.path.size(); ++i)
    total += (lane.path[i] - lane.path[i - 1]).norm();
  m.start_t = draw(0.0, 2.0 * total / speed);
  // Some sites give their trucks a limit above the speed they drive.
  if (draw(0.0, 1.0) < 0.3) m.max_speed = speed * draw(1.05, 1.3);
  return m;
}

/// A pose in [x0, x1] x [y0, y1] at least 4 m (footprint to swept area) outside every lane,
/// clear of the fence; nullopt after many tries.
std::optional<Pose2> poseOutside(double x0, double x1, double y0, double y1,
                                 const std::vector<Lane>& lanes, const GridMap& map,
                                 const VehicleParams& vehicle, Draw& draw) {
  for (int tries = 0; tries < 200; ++tries) {
    const Pose2 p{draw(x0, x1), draw(y0, y1), draw(-kPi, kPi)};
    bool ok = true;
    for (const Lane& l : lanes) ok = ok && laneDistance(p, l, vehicle) >= 4.0;
    const OrientedBox fp = footprintBox(p, vehicle);
    ok = ok && !touchedCell(
                   map, OrientedBox{fp.centre, fp.yaw, fp.half_length + 1.5, fp.half_width + 1.5});
    if (ok) return p;
  }
  return std::nullopt;
}

/// Piles that stay, clear of the lanes (3 m) and of start and target (15 m).
void addPiles(LiveScenario& sc, const std::vector<Lane>& lanes, const VehicleParams& vehicle,
              Draw& draw) {
  const double W = sc.map.width() * sc.map.resolution(), H = sc.map.height() * sc.map.resolution();
  for (int n = static_cast<int>(draw(0.0, 4.0)); n > 0; --n) {
    const SiteBox b{draw(6.0, W - 6.0), draw(6.0, H - 6.0), draw(-kPi, kPi), draw(3.0, 8.0),
                    draw(2.0, 6.0)};
    const OrientedBox ob = toOrientedBox(b);
    bool clear = distance(ob, footprintBox(sc.start, vehicle)) > 15.0 &&
                 distance(ob, footprintBox(sc.goal, vehicle)) > 15.0;
    for (const Lane& l : lanes)
      for (std::size_t i = 1; i < l.path.size(); ++i)
        clear = clear && distance(ob, sweptAlong(l.path[i - 1], l.path[i], l.half_length,
                                                 l.half_width)) > 3.0;
    if (clear)
      for (const Cell& c : cellsInside(sc.map, b)) sc.map.set(c, true);
  }
}

/// The trucks of the family on its lanes.
std::vector<Mover> drawTrucks(CrossingFamily family, const std::vector<Lane>& lanes, Draw& draw) {
  std::vector<Mover> movers;
  const bool fast = family == CrossingFamily::Fast;
  for (const Lane& l : lanes)
    movers.push_back(truckOn(l, fast ? draw(4.0, 5.0) : draw(1.5, 2.5), draw));
  if (family == CrossingFamily::Pair)
    movers.push_back(truckOn(lanes.front(), draw(1.5, 2.5), draw));
  if (family == CrossingFamily::ParkedStart) {
    // Parked somewhere on the lane, it starts after a while: to shuttle, or to park at an end.
    Mover& m = movers.front();
    const Lane& l = lanes.front();
    const Vec2 park = l.path[0] + draw(0.15, 0.85) * (l.path[1] - l.path[0]);
    const bool up = draw(0.0, 1.0) < 0.5;
    m.path = {park, up ? l.path[1] : l.path[0], up ? l.path[0] : l.path[1]};
    m.loop = draw(0.0, 1.0) < 0.6;
    if (!m.loop) m.path.pop_back();
    m.start_t = draw(15.0, 60.0);
  }
  return movers;
}

/// [s] what a lane's gap must last for `vehicle`: 30 s for Thor (a 9 m machine at 1 m/s crosses a
/// 3 m lane with margins in about 15 s), longer in proportion for a machine that takes longer to
/// cross (its length, and a crossing speed of at most 0.8 m/s, the default backward cruise).
double gapNeed(const VehicleParams& vehicle) {
  const auto crossing = [](const VehicleParams& v) {
    const double speed = std::min({0.8, v.max_speed_forward, v.max_speed_backward});
    return (6.0 + v.length_front + v.length_rear) / std::max(0.1, speed) + 4.0;
  };
  return 30.0 * std::max(1.0, crossing(vehicle) / crossing(VehicleParams{}));
}

/// Lane i leaves a gap: somewhere at least 10 m from its ends, its trucks keep 4 m away for
/// `need_s` in the first 300 s.
bool leavesGap(const std::vector<Lane>& lanes, std::size_t i, const std::vector<Mover>& movers,
               double need_s) {
  Mover lane;
  lane.path = lanes[i].path;
  lane.width = 2.0 * lanes[i].half_width;
  lane.length = 2.0 * lanes[i].half_length;
  std::vector<MoverPath> on_it;
  // The first lane carries the pair's or the parked truck's movers besides its own.
  for (std::size_t k = 0; k < movers.size(); ++k)
    if (k == i || (i == 0 && k >= lanes.size())) on_it.emplace_back(movers[k]);
  GapConfig gap;
  gap.clearance_m = 4.0;
  gap.window_s = 300.0;
  gap.need_s = need_s;
  const LaneGaps g = laneGaps(MoverPath(lane), 0.0, gap, on_it);
  for (std::size_t k = 0; k < g.s.size(); ++k)
    if (g.s[k] >= 10.0 && g.s[k] <= g.length - 10.0 && g.longest[k] >= need_s) return true;
  return false;
}

}  // namespace

const char* toString(CrossingFamily f) {
  for (const auto& [k, n] : kNames)
    if (k == f) return n;
  return "unknown";
}

std::optional<CrossingFamily> crossingFamilyFromString(const std::string& s) {
  for (const auto& [k, n] : kNames)
    if (s == n) return k;
  return std::nullopt;
}

LiveScenario generateCrossingScenario(CrossingFamily family, std::uint64_t seed,
                                      const CrossingSiteOptions& options) {
  Draw draw(seed * 16 + 7 + static_cast<std::uint64_t>(family));
  // Fast trucks drive long haul roads: their lanes are longer.
  const bool fast = family == CrossingFamily::Fast;
  const double W = std::round(draw(60.0, 110.0)),
               H = std::round(fast ? draw(90.0, 150.0) : draw(50.0, 90.0));
  const double res = options.resolution_m;
  LiveScenario sc{
      GridMap(static_cast<int>(std::lround(W / res)), static_cast<int>(std::lround(H / res)), res),
      {},
      {},
      {},
      true};
  detail::fill(sc.map, 0, 0, W, 0.5);  // the fence
  detail::fill(sc.map, 0, H - 0.5, W, H);
  detail::fill(sc.map, 0, 0, 0.5, H);
  detail::fill(sc.map, W - 0.5, 0, W, H);
  const double hl = 0.5 * draw(7.0, 10.0), hw = 0.5 * draw(2.5, 3.2);
  const double tilt = draw(0.0, 1.0) < 0.5 ? 0.0 : draw(-0.35, 0.35);
  std::vector<Lane> lanes;
  // Where the start (left of the lanes) and the target (right of them) are drawn.
  double left_x1 = 0.0, right_x0 = 0.0, right_y1 = H - 2.0;
  if (family == CrossingFamily::TwoLanes) {
    const double x1 = draw(0.28, 0.4) * W, x2 = std::min(x1 + draw(16.0, 30.0), 0.78 * W);
    lanes.push_back(straightLane(x1, tilt, H, hl, hw, draw));
    lanes.push_back(straightLane(x2, draw(-0.2, 0.2), H, hl, hw, draw));
    left_x1 = x1;
    right_x0 = x2;
  } else if (family == CrossingFamily::Corner) {
    // An L from the bottom wall up to the corner, then to the right wall: the target is in the
    // corner's inside.
    const double xc = draw(0.35, 0.55) * W, yc = draw(0.45, 0.65) * H;
    Lane l;
    l.half_length = hl;
    l.half_width = hw;
    l.path = {Vec2(xc, 1.0 + hl * draw(0.2, 0.9)), Vec2(xc, yc),
              Vec2(W - 1.0 - hl * draw(0.2, 0.9), yc)};
    lanes.push_back(l);
    left_x1 = xc;
    right_x0 = xc;
    right_y1 = yc;
  } else {
    const double x = draw(0.35, 0.65) * W;
    lanes.push_back(straightLane(x, tilt, H, hl, hw, draw));
    left_x1 = right_x0 = x;
  }
  const double lane_reach = hl + 2.0;
  const VehicleParams& v = options.vehicle;
  const auto start = poseOutside(2.0, left_x1 - lane_reach, 2.0, H - 2.0, lanes, sc.map, v, draw);
  const auto goal =
      poseOutside(right_x0 + lane_reach, W - 2.0, 2.0, right_y1, lanes, sc.map, v, draw);
  if (!start || !goal) {
    sc.path_exists = false;
    return sc;
  }
  sc.start = *start;
  sc.goal = *goal;
  addPiles(sc, lanes, v, draw);
  // Trucks drawn until every lane leaves a gap (the machine must be able to cross somewhere).
  for (int tries = 0; tries < 20; ++tries) {
    sc.dynamics.movers = drawTrucks(family, lanes, draw);
    bool gaps = true;
    for (std::size_t i = 0; i < lanes.size(); ++i)
      gaps = gaps && leavesGap(lanes, i, sc.dynamics.movers, gapNeed(v));
    if (gaps) break;
    if (tries == 19) sc.path_exists = false;
  }
  if (!sc.path_exists) return sc;
  sc.path_exists = !detail::plannedRoute(sc.map, sc.start, sc.goal, v).empty();
  return sc;
}

}  // namespace sitenav
