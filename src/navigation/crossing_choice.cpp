#include "sitenav/navigation/crossing_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sitenav {

namespace {

/// The longest run of true in `free` (seconds at `step` a sample); with `open_end` (the mover
/// stands for good at the window's end) a run that reaches the end lasts for ever.
double longestFree(const std::vector<bool>& free, double step, bool open_end,
                   std::size_t from) {
  double best = 0.0, run = 0.0;
  for (std::size_t k = 0; k < free.size(); ++k) {
    run = free[k] ? run + step : 0.0;
    if (k >= from) best = std::max(best, std::min(run, static_cast<double>(k - from + 1) * step));
  }
  return open_end && !free.empty() && free.back() ? std::numeric_limits<double>::infinity() : best;
}

}  // namespace

std::vector<SiteBox> shortGapStretches(const MoverPath& plan, double t,
                                       const GapStretchConfig& config,
                                       const std::vector<MoverPath>& occupants) {
  const Mover& m = plan.mover();
  std::vector<SiteBox> out;
  if (m.path.size() < 2 || !(config.time_step_s > 0.0) || !(config.spacing_m > 0.0)) return out;
  const auto steps = static_cast<std::size_t>(std::ceil(config.window_s / config.time_step_s));
  // Every mover's rectangle at every step: the lane's point is free when all keep away.
  const std::vector<MoverPath> alone{plan};
  const std::vector<MoverPath>& movers = occupants.empty() ? alone : occupants;
  std::vector<std::vector<OrientedBox>> boxes(movers.size());
  for (std::size_t k = 0; k <= steps; ++k) {
    const double at = t + static_cast<double>(k) * config.time_step_s;
    for (std::size_t i = 0; i < movers.size(); ++i) boxes[i].push_back(movers[i].at(at).box);
  }
  std::vector<bool> free(steps + 1);
  const double t_end = t + static_cast<double>(steps) * config.time_step_s;
  const bool open_end = !m.loop && t_end > m.start_t && plan.where(t_end).standing;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    if (!(len > 0.0)) continue;
    const Vec2 u = (b - a) / len;
    // Runs of short points along this piece, as [s0, s1] of arc length.
    double run_start = -1.0, last_short = -1.0;
    auto close = [&](double s1) {
      const Vec2 p0 = a + std::max(0.0, run_start - config.extend_m) * u,
                 p1 = a + std::min(len, s1 + config.extend_m) * u;
      const OrientedBox r = sweptAlong(p0, p1, 0.5 * config.spacing_m, 0.5 * m.width);
      out.push_back(SiteBox{r.centre.x(), r.centre.y(), r.yaw, 2.0 * r.half_length, m.width});
      run_start = -1.0;
    };
    for (double s = 0.0; s <= len + 1e-9; s += config.spacing_m) {
      const Vec2 p = a + s * u;
      for (std::size_t k = 0; k <= steps; ++k) {
        free[k] = true;
        for (const auto& mover : boxes) free[k] = free[k] && distance(p, mover[k]) > config.clearance_m;
      }
      const double arrive = (p - config.machine).norm() / std::max(1e-9, config.machine_speed);
      const auto from = static_cast<std::size_t>(arrive / config.time_step_s);
      const bool short_gap =
          longestFree(free, config.time_step_s, open_end, from) < config.need_s;
      if (short_gap && run_start < 0.0) run_start = s;
      if (short_gap) last_short = s;
      if (!short_gap && run_start >= 0.0) close(last_short);
    }
    if (run_start >= 0.0) close(last_short);
  }
  return out;
}

std::vector<SiteBox> laneStretch(const Mover& m, double s0, double s1) {
  std::vector<SiteBox> out;
  double acc = 0.0;
  for (std::size_t i = 1; i < m.path.size(); ++i) {
    const Vec2 a = m.path[i - 1], b = m.path[i];
    const double len = (b - a).norm();
    const double lo = std::max(s0, acc), hi = std::min(s1, acc + len);
    if (len > 0.0 && hi > lo) {
      const Vec2 u = (b - a) / len;
      const OrientedBox r = sweptAlong(a + (lo - acc) * u, a + (hi - acc) * u, 0.0, 0.5 * m.width);
      out.push_back(SiteBox{r.centre.x(), r.centre.y(), r.yaw, 2.0 * r.half_length, m.width});
    }
    acc += len;
  }
  return out;
}

}  // namespace sitenav
