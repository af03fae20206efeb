#pragma once
/// \file The peer benchmark's families across machines and resolutions (issue 28 point 5), all
/// seeded and generated in code: indoor floors (rooms, corridors, doorways) and the ROS maps of
/// ../shared/data/ros_maps for a 0.5 m robot at 0.05 m; tight parking lots (parked cars, 90-degree
/// and parallel bays, one-lane aisles) for a 4 m car; generated yards for the 12 m truck and for
/// Thor at several cell sizes. Every query's start and goal footprint is clear of the map by the
/// OMPL checker's inflation margin (a query that no planner could even start is not posed).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "footprint_grid.hpp"
#include "problems.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"

namespace sitenav::peers {

/// Fills the closed box [x0, x1] x [y0, y1] (world metres) with `value`, clipped to the map.
inline void paintBox(GridMap& g, double x0, double y0, double x1, double y1, bool value = true) {
  const Cell a = g.worldToCell(std::min(x0, x1), std::min(y0, y1));
  const Cell b = g.worldToCell(std::max(x0, x1) - 1e-9, std::max(y0, y1) - 1e-9);
  for (int j = std::max(0, a.j); j <= std::min(g.height() - 1, b.j); ++j)
    for (int i = std::max(0, a.i); i <= std::min(g.width() - 1, b.i); ++i) g.set(i, j, value);
}

/// Which poses a family may pose: the footprint at both ends clear of the map by `margin` (the
/// OMPL checker's inflation, so that every planner can at least start).
class PoseFilter {
 public:
  PoseFilter(const GridMap& map, const VehicleParams& v, double margin) : grid_(map, v, margin) {}
  bool clear(const Pose2& p) const { return !grid_.collides(p); }

 private:
  FootprintGrid grid_;
};

/// `per_map` start/goal pairs from generateQueries (same grown-map region, footprint free),
/// keeping only pairs whose footprints the filter accepts. Query ids `<map id>_q<k>`, ranks
/// interleaved over `n_maps` maps (map `map_index`).
inline std::vector<Query> regionQueries(const GridMap& map, const std::string& id,
                                        const VehicleParams& v, const PlannerConfig& config,
                                        double margin, int per_map, double min_dist,
                                        double max_dist, std::uint64_t seed, int map_index,
                                        int n_maps) {
  const PlanningMap pm(map, v, config);
  const PoseFilter filter(map, v, margin);
  std::vector<Query> out;
  const auto pairs =
      generateQueries(pm, static_cast<std::size_t>(3 * per_map), min_dist, max_dist, seed);
  for (const auto& [s, g] : pairs) {
    if (static_cast<int>(out.size()) >= per_map) break;
    if (!filter.clear(s) || !filter.clear(g)) continue;
    const int k = static_cast<int>(out.size());
    out.push_back({id + "_q" + std::to_string(k), s, g, k * n_maps + map_index});
  }
  return out;
}

// --- indoor floors ------------------------------------------------------------------------------

/// One generated floor (metres; 0.12 m walls): a W x H building (16-28 m x 12-20 m) crossed by a
/// horizontal and a vertical corridor 1.2-1.8 m wide; the four quadrants are cut into rooms
/// 2.5-5 m wide, each with a doorway 0.8-1.1 m wide onto its corridor and, sometimes, one into
/// its neighbour; 0-3 pieces of furniture (0.4-1.2 m boxes) per room, none within 1.2 m of a
/// doorway.
inline GridMap indoorFloor(std::uint64_t seed, double res) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double W = U(16.0, 28.0), H = U(12.0, 20.0), t = 0.12;
  GridMap g(static_cast<int>(std::ceil(W / res)), static_cast<int>(std::ceil(H / res)), res);
  paintBox(g, 0, 0, W, t);
  paintBox(g, 0, H - t, W, H);
  paintBox(g, 0, 0, t, H);
  paintBox(g, W - t, 0, W, H);
  const double cw = U(1.2, 1.8), yc = U(0.35, 0.55) * H;  // horizontal corridor [yc, yc + cw]
  const double vw = U(1.2, 1.8), xc = U(0.3, 0.7) * W;    // vertical corridor [xc, xc + vw]
  std::vector<Vec2> doors;                                // doorway centres (no furniture near)
  std::vector<std::array<double, 4>> rooms;               // x0, y0, x1, y1 (inside the walls)
  // One band of rooms between y0 and y1 along the x range [xa, xb]; the corridor wall is at
  // y_wall (y0 or y1).
  auto band = [&](double xa, double xb, double y0, double y1, double y_wall) {
    double x = xa;
    while (xb - x > 1.5) {
      double w = U(2.5, 5.0);
      if (xb - (x + w) < 2.0) w = xb - x;  // no sliver room at the end
      const double x1 = x + w;
      if (x1 < xb) paintBox(g, x1 - t / 2, y0, x1 + t / 2, y1);  // the wall to the next room
      paintBox(g, x, y_wall - t / 2, x1, y_wall + t / 2);        // the corridor wall
      const double dw = U(0.8, 1.1);
      const double dc = U(x + 0.3 + dw / 2, std::max(x + 0.3 + dw / 2, x1 - 0.3 - dw / 2));
      paintBox(g, dc - dw / 2, y_wall - t, dc + dw / 2, y_wall + t, false);
      doors.emplace_back(dc, y_wall);
      if (x1 < xb && U(0.0, 1.0) < 0.4 && y1 - y0 > 2.0) {  // a door into the next room
        const double dy = U(y0 + 0.3 + dw / 2, y1 - 0.3 - dw / 2);
        paintBox(g, x1 - t, dy - dw / 2, x1 + t, dy + dw / 2, false);
        doors.emplace_back(x1, dy);
      }
      rooms.push_back({x + t, y0 + t, x1 - t, y1 - t});
      x = x1;
    }
  };
  band(t, xc, t, yc, yc);
  band(xc + vw, W - t, t, yc, yc);
  band(t, xc, yc + cw, H - t, yc + cw);
  band(xc + vw, W - t, yc + cw, H - t, yc + cw);
  // The vertical corridor's walls (between the rooms and the corridor, doorways left open where
  // the horizontal corridor crosses).
  paintBox(g, xc - t / 2, t, xc + t / 2, yc);
  paintBox(g, xc + vw - t / 2, t, xc + vw + t / 2, yc);
  paintBox(g, xc - t / 2, yc + cw, xc + t / 2, H - t);
  paintBox(g, xc + vw - t / 2, yc + cw, xc + vw + t / 2, H - t);
  for (const auto& r : rooms) {
    const int n = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int k = 0; k < n; ++k) {
      const double bw = U(0.4, 1.2), bh = U(0.4, 1.2);
      if (r[2] - r[0] < bw + 0.2 || r[3] - r[1] < bh + 0.2) continue;
      const double bx = U(r[0], r[2] - bw), by = U(r[1], r[3] - bh);
      bool near_door = false;
      for (const Vec2& d : doors)
        near_door = near_door || (std::max(bx - d.x(), std::max(0.0, d.x() - bx - bw)) < 1.2 &&
                                  std::max(by - d.y(), std::max(0.0, d.y() - by - bh)) < 1.2);
      if (!near_door) paintBox(g, bx, by, bx + bw, by + bh);
    }
  }
  return g;
}

/// `n_maps` generated floors, `per_map` queries each, 2 m to the floor's diagonal apart.
inline std::vector<MapCase> indoorFloors(int n_maps, int per_map, std::uint64_t seed,
                                         const VehicleParams& v, const PlannerConfig& config,
                                         double res, double margin) {
  std::vector<MapCase> out;
  for (int k = 0; k < n_maps; ++k) {
    MapCase mc;
    const std::uint64_t s = seed * 1000 + static_cast<std::uint64_t>(k);
    mc.id = "floor" + std::to_string(k);
    mc.family = "indoor_floor";
    mc.map = std::make_shared<GridMap>(indoorFloor(s, res));
    const double diag = std::hypot(mc.map->width(), mc.map->height()) * res;
    mc.queries =
        regionQueries(*mc.map, mc.id, v, config, margin, per_map, 2.0, diag, s + 7, k, n_maps);
    out.push_back(std::move(mc));
  }
  return out;
}

/// The ROS maps of `dir` at `res` (others are skipped, named on stderr), `total` queries spread
/// over them; none when the folder is absent.
inline std::vector<MapCase> rosMaps(const std::string& dir, int total, std::uint64_t seed,
                                    const VehicleParams& v, const PlannerConfig& config, double res,
                                    double margin) {
  std::vector<std::string> yamls;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "indoor: no ROS maps in %s (skipped)\n", dir.c_str());
    return {};
  }
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") yamls.push_back(e.path().string());
  std::sort(yamls.begin(), yamls.end());
  std::vector<std::pair<std::string, std::shared_ptr<GridMap>>> maps;
  for (const auto& y : yamls) {
    auto m = std::make_shared<GridMap>(loadRosMap(y));
    const std::string stem = std::filesystem::path(y).stem().string();
    if (std::abs(m->resolution() - res) > 1e-9) {
      std::fprintf(stderr, "indoor: %s is at %.3g m, not %.3g m (skipped)\n", stem.c_str(),
                   m->resolution(), res);
      continue;
    }
    maps.emplace_back(stem, std::move(m));
  }
  std::vector<MapCase> out;
  const int n = static_cast<int>(maps.size());
  for (int k = 0; k < n; ++k) {
    MapCase mc;
    mc.id = "ros_" + maps[k].first;
    mc.family = "indoor_ros";
    mc.map = maps[k].second;
    const int per_map = total / n + (k < total % n ? 1 : 0);
    const double diag = std::hypot(mc.map->width(), mc.map->height()) * res;
    mc.queries = regionQueries(*mc.map, mc.id, v, config, margin, per_map, 1.5, 0.8 * diag,
                               seed * 1000 + 500 + static_cast<std::uint64_t>(k), k, n);
    out.push_back(std::move(mc));
  }
  return out;
}

// --- parking lots -------------------------------------------------------------------------------

/// A bay of a generated lot: the rectangle [x0, x1] x [y0, y1]; `open_dir` the side it is
/// entered from (+1: from above, -1: from below, 90-degree bays), parallel bays along x.
struct Bay {
  double x0, y0, x1, y1;
  int open_dir;
  bool parallel;
  bool free;
  double aisle_y;  ///< centre line of the aisle it opens onto
};

/// A generated lot and its bays.
struct ParkingLot {
  GridMap map;
  std::vector<Bay> bays;
  double aisle_x0 = 0.0, aisle_x1 = 0.0;  ///< x range of the aisles' straight part
};

/// One tight lot (metres): a walled W x H area; from the bottom wall up a row of parallel bays
/// (5.6-6.4 m x 2.2-2.5 m), a one-lane aisle 4-5 m wide, two back-to-back rows of
/// 90-degree bays (2.4-2.7 m x 4.8-5.3 m) split by a 0.15 m kerb, a second aisle, a row of
/// 90-degree bays against the top wall with 0.4 m pillars at every third bay line; end aisles
/// 5-6 m wide join the aisles. 60-85 % of the bays hold a parked car (3.9-4.8 m x 1.7-1.9 m,
/// placed with jitter), at least two per row stay free.
inline ParkingLot parkingLot(std::uint64_t seed, double res) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double wall = 0.2, bay_w = U(2.4, 2.7), bay_d = U(4.8, 5.3), end = U(5.0, 6.0);
  const double a1 = U(4.0, 5.0), a2 = U(4.0, 5.0), par_len = U(5.6, 6.4), par_d = U(2.2, 2.5);
  const double kerb = 0.15, fill = U(0.6, 0.85);
  const int n = std::uniform_int_distribution<int>(6, 10)(rng);
  const double bx0 = wall + end, bx1 = bx0 + n * bay_w;
  const double W = bx1 + end + wall;
  const double y_par = wall, y_a1 = y_par + par_d, y_r1 = y_a1 + a1, y_k = y_r1 + bay_d,
               y_r2 = y_k + kerb, y_a2 = y_r2 + bay_d, y_r3 = y_a2 + a2, y_top = y_r3 + bay_d;
  const double H = y_top + wall;
  ParkingLot lot{
      GridMap(static_cast<int>(std::ceil(W / res)), static_cast<int>(std::ceil(H / res)), res),
      {},
      bx0 - end / 2,
      bx1 + end / 2};
  GridMap& g = lot.map;
  paintBox(g, 0, 0, W, wall);
  paintBox(g, 0, H - wall, W, H);
  paintBox(g, 0, 0, wall, H);
  paintBox(g, W - wall, 0, W, H);
  paintBox(g, bx0, y_k, bx1, y_r2);  // the kerb between the back-to-back rows
  auto row = [&](double y0, double y1, int open_dir, double aisle_y) {
    for (int k = 0; k < n; ++k)
      lot.bays.push_back(
          {bx0 + k * bay_w, y0, bx0 + (k + 1) * bay_w, y1, open_dir, false, true, aisle_y});
  };
  row(y_r1, y_k, -1, y_a1 + a1 / 2);
  row(y_r2, y_a2, +1, y_r3 - a2 / 2);
  row(y_r3, y_top, -1, y_r3 - a2 / 2);
  const int n_par = static_cast<int>((bx1 - bx0) / par_len);
  for (int k = 0; k < n_par; ++k)
    lot.bays.push_back(
        {bx0 + k * par_len, y_par, bx0 + (k + 1) * par_len, y_a1, +1, true, true, y_a1 + a1 / 2});
  for (int k = 0; k <= n; k += 3)  // pillars on the top row's bay lines, at its back
    paintBox(g, bx0 + k * bay_w - 0.2, y_top - 0.6, bx0 + k * bay_w + 0.2, y_top - 0.2);
  // Parked cars; the first two bays drawn free in each row stay free.
  std::vector<int> free_left(4, 2);
  for (std::size_t b = 0; b < lot.bays.size(); ++b) {
    Bay& bay = lot.bays[b];
    const int r = bay.parallel ? 3 : static_cast<int>(b) / n;
    const bool park = U(0.0, 1.0) < fill;
    if (!park && free_left[r] > 0) {
      --free_left[r];
      continue;
    }
    if (!park && U(0.0, 1.0) < 0.5) continue;  // beyond the two, free at half the rate
    bay.free = false;
    const double len = U(3.9, 4.8), wid = U(1.7, 1.9);
    const double cx = 0.5 * (bay.x0 + bay.x1), cy = 0.5 * (bay.y0 + bay.y1);
    if (bay.parallel) {
      const double jx = U(-0.3, 0.3), jy = U(-0.1, 0.1);
      paintBox(g, cx + jx - len / 2, cy + jy - wid / 2, cx + jx + len / 2, cy + jy + wid / 2);
    } else {
      const double jx = U(-0.12, 0.12), jy = U(-0.2, 0.2);
      paintBox(g, cx + jx - wid / 2, cy + jy - len / 2, cx + jx + wid / 2, cy + jy + len / 2);
    }
  }
  return lot;
}

/// The car's rear-axle pose that centres its footprint at `c` with heading `yaw`.
inline Pose2 centredPose(const VehicleParams& v, const Vec2& c, double yaw) {
  const double off = 0.5 * (v.length_front - v.length_rear);
  return Pose2{c.x() - off * std::cos(yaw), c.y() - off * std::sin(yaw), normalizeAngle(yaw)};
}

/// `n_maps` lots, `per_map` queries each in turn of six kinds: into a free 90-degree bay nose
/// first (forward arrival) or tail first (reverse arrival), out of one parked nose-in or
/// tail-in, into and out of a free parallel bay; the aisle pose on the bay's aisle, 5-12 m
/// along it, heading either way.
inline std::vector<MapCase> parkingLots(int n_maps, int per_map, std::uint64_t seed,
                                        const VehicleParams& v, double res, double margin) {
  static constexpr const char* kKinds[] = {"in_nose",  "in_tail", "out_nose",
                                           "out_tail", "par_in",  "par_out"};
  std::vector<MapCase> out;
  for (int m = 0; m < n_maps; ++m) {
    const std::uint64_t s = seed * 1000 + static_cast<std::uint64_t>(m);
    auto lot = std::make_shared<ParkingLot>(parkingLot(s, res));
    const PoseFilter filter(lot->map, v, margin);
    std::mt19937_64 rng(s + 11);
    auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    MapCase mc;
    char rs[32];
    std::snprintf(rs, sizeof rs, "%g", res);
    mc.id = "lot" + std::to_string(m) + "_" + rs;
    mc.family = "parking";
    for (int q = 0, tries = 0; q < per_map && tries < 200 * per_map; ++tries) {
      // The kinds in turn (shifted by one per lot), a parallel kind replaced by the
      // 90-degree one where the lot has no free parallel bay.
      int kind = (q + m) % 6;
      auto freeBays = [&](bool parallel) {
        std::vector<const Bay*> cand;
        for (const Bay& b : lot->bays)
          if (b.free && b.parallel == parallel) cand.push_back(&b);
        return cand;
      };
      std::vector<const Bay*> cand = freeBays(kind >= 4);
      if (cand.empty() && kind >= 4) {
        kind -= 4;
        cand = freeBays(false);
      }
      if (cand.empty()) break;
      const bool parallel = kind >= 4;
      const Bay& b = *cand[std::uniform_int_distribution<std::size_t>(0, cand.size() - 1)(rng)];
      const Vec2 c(0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1));
      const bool tail = kind == 1 || kind == 3;
      double bay_yaw = parallel ? (U(0, 1) < 0.5 ? 0.0 : kPi)
                                : (b.open_dir > 0 ? -kPi / 2 : kPi / 2);  // nose to the back
      if (tail) bay_yaw += kPi;
      const Pose2 in_bay = centredPose(v, c, bay_yaw);
      const double dx = (U(0, 1) < 0.5 ? -1.0 : 1.0) * U(5.0, 12.0);
      const double ax = std::clamp(c.x() + dx, lot->aisle_x0, lot->aisle_x1);
      const Pose2 in_aisle = centredPose(v, Vec2(ax, b.aisle_y), U(0, 1) < 0.5 ? 0.0 : kPi);
      if (!filter.clear(in_bay) || !filter.clear(in_aisle)) continue;
      const bool into = kind == 0 || kind == 1 || kind == 4;
      mc.queries.push_back({mc.id + "_q" + std::to_string(q) + "_" + kKinds[kind],
                            into ? in_aisle : in_bay, into ? in_bay : in_aisle, q * n_maps + m});
      ++q;
    }
    mc.map = std::shared_ptr<const GridMap>(lot, &lot->map);
    out.push_back(std::move(mc));
  }
  return out;
}

// --- yards ----------------------------------------------------------------------------------

/// generateSite's yard for a machine `scale` times Thor's size (passages, roads and plots
/// scaled by it; >= 1), `size_m` across at `res`.
inline GridMap scaledYard(std::uint64_t seed, double size_m, double res, double scale) {
  SiteGeneratorConfig sc;
  sc.size_m = size_m;
  sc.resolution = res;
  sc.seed = seed;
  sc.min_passage_m *= scale;
  sc.plot_min_m *= scale;
  sc.plot_max_m *= scale;
  sc.road_min_m *= scale;
  sc.road_max_m *= scale;
  return generateSite(sc);
}

/// The footprint length of `v` over Thor's 9 m, at least 1 (the yard's scale for `v`).
inline double yardScale(const VehicleParams& v) {
  return std::max(1.0, (v.length_front + v.length_rear) / 9.0);
}

/// `n_maps` yards (250 and 350 m across in turn), at every cell size of `resolutions`, with the
/// same queries at every cell size: drawn on the coarsest map (generateQueries, 20-90 % of the
/// side apart) and kept where the filter accepts both poses at every cell size. Family name
/// `<family>`; the resolution is the map's.
inline std::vector<MapCase> yards(const std::string& family, int n_maps, int per_map,
                                  std::uint64_t seed, const VehicleParams& v,
                                  const PlannerConfig& config, std::vector<double> resolutions,
                                  const std::function<double(double)>& margin_at) {
  static constexpr double kSizes[] = {250.0, 350.0};
  std::sort(resolutions.begin(), resolutions.end(), std::greater<double>());
  std::vector<MapCase> out;
  for (int m = 0; m < n_maps; ++m) {
    const std::uint64_t s = seed * 1000 + static_cast<std::uint64_t>(m);
    const double size = kSizes[m % 2];
    std::vector<MapCase> at;  // one per cell size, coarsest first
    std::vector<PoseFilter> filters;
    for (const double res : resolutions) {
      MapCase mc;
      char rs[32];
      std::snprintf(rs, sizeof rs, "%g", res);
      mc.id = family + "_yard" + std::to_string(m) + "_" + std::to_string(int(size)) + "m_" + rs;
      mc.family = family;
      mc.map = std::make_shared<GridMap>(scaledYard(s, size, res, yardScale(v)));
      filters.emplace_back(*mc.map, v, margin_at(res));
      at.push_back(std::move(mc));
    }
    const auto qs =
        regionQueries(*at[0].map, "yard" + std::to_string(m), v, config, margin_at(resolutions[0]),
                      3 * per_map, 0.2 * size, 0.9 * size, s + 7, m, n_maps);
    int kept = 0;
    for (const Query& q : qs) {
      if (kept >= per_map) break;
      bool clear = true;
      for (const PoseFilter& f : filters) clear = clear && f.clear(q.start) && f.clear(q.goal);
      if (!clear) continue;
      for (std::size_t r = 0; r < at.size(); ++r) {
        char rs[32];
        std::snprintf(rs, sizeof rs, "%g", resolutions[r]);
        at[r].queries.push_back(
            {family + "_yard" + std::to_string(m) + "_q" + std::to_string(kept) + "_" + rs, q.start,
             q.goal, kept * n_maps + m});
      }
      ++kept;
    }
    for (auto& mc : at) out.push_back(std::move(mc));
  }
  return out;
}

}  // namespace sitenav::peers
