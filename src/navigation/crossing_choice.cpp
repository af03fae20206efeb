#include "sitenav/navigation/crossing_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sitenav {

namespace {

struct Free {
  double longest = 0.0;                                    ///< [s]
  double first = std::numeric_limits<double>::infinity();  ///< [s] start of the first long one
};

/// The runs of true in `free` (seconds at `step` a sample) from sample `from` on: the longest and
/// the start of the first at least `need` long; with `open_end` (the movers stand for good at the
/// window's end) a run that reaches it lasts for ever.
Free freeRuns(const std::vector<bool>& free, double step, bool open_end, std::size_t from,
              double need) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Free out;
  double run = 0.0;
  for (std::size_t k = 0; k < free.size(); ++k) {
    run = free[k] ? run + step : 0.0;
    if (k < from) continue;
    const double usable = std::min(run, static_cast<double>(k - from + 1) * step);
    const bool last = k + 1 == free.size();
    const double length = last && open_end && free[k] ? kInf : usable;
    out.longest = std::max(out.longest, length);
    if (length >= need && !std::isfinite(out.first))
      out.first = static_cast<double>(k + 1) * step - std::min(usable, need);
  }
  return out;
}

}  // namespace

LaneGaps laneGaps(const MoverPath& lane, double t, const GapConfig& config,
                  const std::vector<MoverPath>& occupants) {
  LaneGaps out;
  const Mover& m = lane.mover();
  if (m.path.size() < 2 || !(config.time_step_s > 0.0) || !(config.spacing_m > 0.0)) return out;
  const std::vector<MoverPath> alone{lane};
  const std::vector<MoverPath>& movers = occupants.empty() ? alone : occupants;
  const auto steps = static_cast<std::size_t>(std::ceil(config.window_s / config.time_step_s));
  // Every mover's rectangle at every step: a point is free when all keep away.
  std::vector<std::vector<BoxAxes>> boxes(movers.size());
  bool open_end = true;
  const double t_end = t + static_cast<double>(steps) * config.time_step_s;
  for (std::size_t i = 0; i < movers.size(); ++i) {
    for (std::size_t k = 0; k <= steps; ++k)
      boxes[i].push_back(movers[i].axesAt(t + static_cast<double>(k) * config.time_step_s));
    const Mover& o = movers[i].mover();
    open_end = open_end && !o.loop && t_end > o.start_t && movers[i].where(t_end).standing;
  }
  std::vector<bool> free(steps + 1);
  double acc = 0.0;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    for (double s = 0.0; len > 0.0 && s < len; s += config.spacing_m) {
      const Vec2 p = a + s * (b - a) / len;
      for (std::size_t k = 0; k <= steps; ++k) {
        free[k] = true;
        for (const auto& mover : boxes)
          free[k] = free[k] && distance(p, mover[k]) > config.clearance_m;
      }
      const double speed = std::max(1e-9, config.machine_speed);
      const double arrive = (p - config.machine).norm() / speed;
      const Free f = freeRuns(free, config.time_step_s, open_end,
                              static_cast<std::size_t>(arrive / config.time_step_s), config.need_s);
      out.s.push_back(acc + s);
      out.longest.push_back(f.longest);
      out.arrival.push_back(f.first + (config.goal - p).norm() / speed);
    }
    acc += len;
  }
  out.length = acc;
  return out;
}

namespace {

std::optional<double> bestAmong(const LaneGaps& gaps, double end_margin,
                                const std::vector<double>& tried, double spacing, bool with_room) {
  std::optional<double> soonest, longest;
  double arrival = std::numeric_limits<double>::infinity(), gap = -1.0;
  for (std::size_t k = 0; k < gaps.s.size(); ++k) {
    const double s = gaps.s[k];
    if (s < end_margin || s > gaps.length - end_margin) continue;
    if (with_room && k < gaps.roomy.size() && !gaps.roomy[k]) continue;
    if (!std::all_of(tried.begin(), tried.end(),
                     [&](double x) { return std::abs(x - s) > spacing; }))
      continue;
    if (gaps.arrival[k] < arrival) {
      arrival = gaps.arrival[k];
      soonest = s;
    }
    // Ties (two points free for good) go to the one nearer the lane's middle.
    const double g = std::min(gaps.longest[k], 1e6) - 1e-6 * std::abs(s - 0.5 * gaps.length);
    if (g > gap) {
      gap = g;
      longest = s;
    }
  }
  return soonest ? soonest : longest;
}

}  // namespace

std::optional<double> bestCrossing(const LaneGaps& gaps, double end_margin,
                                   const std::vector<double>& tried, double spacing) {
  const auto roomy = bestAmong(gaps, end_margin, tried, spacing, true);
  return roomy ? roomy : bestAmong(gaps, end_margin, tried, spacing, false);
}

std::pair<Vec2, Vec2> lanePoint(const Mover& m, double s) {
  double acc = 0.0;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    if (len > 0.0 && (s <= acc + len || i + 1 == m.path.size())) {
      const Vec2 u = (b - a) / len;
      return {a + (s - acc) * u, u};
    }
    acc += len;
  }
  return {m.path.empty() ? Vec2::Zero() : m.path.front(), Vec2::UnitX()};
}

void markRoom(LaneGaps& gaps, const Mover& lane, double axle_off, double room,
              const std::function<double(const Pose2&)>& clearance) {
  gaps.roomy.assign(gaps.s.size(), true);
  for (std::size_t k = 0; k < gaps.s.size(); ++k) {
    const auto [p, u] = lanePoint(lane, gaps.s[k]);
    const Vec2 n(-u.y(), u.x());
    for (const double side : {-1.0, 1.0}) {
      // Square to the lane, heading away from it, its rear just out of the corridor.
      const Vec2 axle = p + side * axle_off * n;
      if (!(clearance(Pose2{axle.x(), axle.y(), std::atan2(side * n.y(), side * n.x())}) >= room))
        gaps.roomy[k] = false;
    }
  }
}

std::vector<SiteBox> laneStretch(const Mover& m, double s0, double s1, double width) {
  std::vector<SiteBox> out;
  double acc = 0.0;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    // The first and the last piece reach on beyond the polyline's ends (before 0, after its
    // length): the mover's rectangle does at its turning points.
    const double lo = i == 1 ? s0 : std::max(s0, acc);
    const double hi = i + 1 == m.path.size() ? s1 : std::min(s1, acc + len);
    if (len > 0.0 && hi > lo) {
      const Vec2 u = (b - a) / len;
      const OrientedBox r = sweptAlong(a + (lo - acc) * u, a + (hi - acc) * u, 0.0, 0.5 * width);
      out.push_back(SiteBox{r.centre.x(), r.centre.y(), r.yaw, 2.0 * r.half_length, width});
    }
    acc += len;
  }
  return out;
}

std::vector<SiteBox> crossingGate(const Mover& m, double s, double half_width, double band,
                                  double length) {
  std::vector<SiteBox> out;
  double acc = 0.0;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    if (len > 0.0 && (s <= acc + len || i + 1 == m.path.size())) {
      const Vec2 u = (b - a) / len, n(-u.y(), u.x());
      for (const double edge : {s - half_width, s + half_width})
        for (const double side : {-1.0, 1.0}) {
          const Vec2 c = a + (edge - acc) * u + side * (band + 0.5 * length) * n;
          out.push_back(SiteBox{c.x(), c.y(), std::atan2(n.y(), n.x()), length, 1.0});
        }
      return out;
    }
    acc += len;
  }
  return out;
}

}  // namespace sitenav
