#pragma once
/// \file The peer benchmark's problem sets, all seeded and regenerable from the command line:
/// generated construction sites, the parallel moves of the paper's Figs. 13-14, and the 20 TPCAP
/// parking cases. Every planner sees exactly these maps, poses and vehicle.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/planner.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"
#include "tpcap.hpp"

namespace sitenav::peers {

struct Query {
  std::string id;  ///< unique within the set
  Pose2 start;
  Pose2 goal;
  /// Position in the set's run order, interleaved over maps (query 0 of every map first), so
  /// that "the first N queries" of a budget subset are spread over all maps.
  int rank = 0;
};

/// One map and the queries planned on it (the per-map preparation of every planner is shared
/// by its queries and timed apart from them).
struct MapCase {
  std::string id;
  std::shared_ptr<const GridMap> map;
  std::vector<Query> queries;
  /// The family it belongs to (the CSV's `family` column; empty: the set's name).
  std::string family;
  /// [m] OMPL motion-check spacing on this map (0: the set's ompl_check_step).
  double ompl_check_step = 0.0;
};

struct ProblemSet {
  std::string name;  ///< "sites", "parallel", "tpcap"
  VehicleParams vehicle;
  PlannerConfig sitenav_config;   ///< sitenav's lattice configuration for this set
  TrajectoryConfig sitenav_traj;  ///< sitenav's trajectory configuration for this set
  /// Extra sitenav configurations logged under their own planner name (a tuning sweep shown
  /// beside the chosen configuration, so that "we tried" is measured, not claimed).
  struct SitenavVariant {
    std::string name;
    PlannerConfig config;
    TrajectoryConfig traj;
  };
  std::vector<SitenavVariant> sitenav_variants;
  double ompl_check_step = 0.1;  ///< [m] OMPL motion-check spacing
  std::vector<MapCase> maps;
  std::size_t queryCount() const {
    std::size_t n = 0;
    for (const auto& m : maps) n += m.queries.size();
    return n;
  }
};

/// Fills a closed axis-aligned box of the world with obstacle cells.
inline void fillBox(GridMap& g, double x0, double y0, double x1, double y1) {
  const Cell a = g.worldToCell(x0, y0);
  const Cell b = g.worldToCell(x1 - 1e-9, y1 - 1e-9);
  for (int j = a.j; j <= b.j; ++j)
    for (int i = a.i; i <= b.i; ++i) g.set(i, j, true);
}

/// The parallel moves of Figs. 13-14: the machine stands in a fenced yard with an obstacle (a
/// material pile) a few metres in front of its footprint; the target is 5 m to its left, parallel
/// (Fig. 13) or rotated by 180 degrees (Fig. 14). `variants` scenes per move, seeded: the gap to
/// the pile (2-5 m), the pile's depth and width, and the sub-cell start position vary, so that
/// neither planner is judged on one lucky cell layout. 1 m cells, as the paper's sites.
inline std::vector<MapCase> parallelMoves(int variants, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(2.0, 5.0), depth(2.0, 4.0), extra(3.0, 8.0),
      sub(0.0, 1.0);
  std::vector<MapCase> out;
  const double res = 1.0;
  for (int v = 0; v < variants; ++v) {
    const double g = gap(rng), d = depth(rng), e_lo = extra(rng), e_hi = extra(rng);
    const double sx = sub(rng), sy = sub(rng);
    auto map = std::make_shared<GridMap>(80, 60, res);
    // Fence: a 1 m wall around the yard.
    fillBox(*map, 0, 0, 80, 1);
    fillBox(*map, 0, 59, 80, 60);
    fillBox(*map, 0, 0, 1, 60);
    fillBox(*map, 79, 0, 80, 60);
    const Pose2 start{30.0 + sx, 25.0 + sy, 0.0};
    const VehicleParams thor;
    // The pile starts `g` metres in front of the footprint and covers the lateral band of both
    // poses plus a few metres either side, so that driving straight on is not an option.
    const double px = start.x + thor.length_front + g;
    fillBox(*map, px, start.y - thor.width / 2 - e_lo, px + d,
            start.y + 5.0 + thor.width / 2 + e_hi);
    MapCase mc;
    mc.id = "parallel_v" + std::to_string(v);
    mc.map = map;
    mc.queries.push_back(
        {"fig13_v" + std::to_string(v), start, Pose2{start.x, start.y + 5.0, 0.0}, 2 * v});
    mc.queries.push_back(
        {"fig14_v" + std::to_string(v), start, Pose2{start.x, start.y + 5.0, kPi}, 2 * v + 1});
    out.push_back(std::move(mc));
  }
  return out;
}

/// Generated construction sites (the planner benchmark's generator): `n_sites` seeded sites
/// whose side cycles through 300, 500 and 1000 m, 1 m cells, `per_site` start/goal pairs each
/// 20-90 % of the side apart.
inline std::vector<MapCase> constructionSites(int n_sites, int per_site, std::uint64_t seed,
                                              const VehicleParams& vehicle,
                                              const PlannerConfig& config) {
  static constexpr double kSizes[] = {300.0, 500.0, 1000.0};
  std::vector<MapCase> out;
  for (int k = 0; k < n_sites; ++k) {
    SiteGeneratorConfig sc;
    sc.size_m = kSizes[k % 3];
    sc.seed = seed * 1000 + static_cast<std::uint64_t>(k);
    auto map = std::make_shared<GridMap>(generateSite(sc));
    const PlanningMap pm(*map, vehicle, config);
    const auto pairs = generateQueries(pm, static_cast<std::size_t>(per_site), 0.2 * sc.size_m,
                                       0.9 * sc.size_m, sc.seed + 7);
    MapCase mc;
    mc.id = "site" + std::to_string(k) + "_" + std::to_string(static_cast<int>(sc.size_m)) + "m";
    mc.map = map;
    for (std::size_t q = 0; q < pairs.size(); ++q)
      mc.queries.push_back({mc.id + "_q" + std::to_string(q), pairs[q].first, pairs[q].second,
                            static_cast<int>(q) * n_sites + k});
    out.push_back(std::move(mc));
  }
  return out;
}

/// The TPCAP passenger car (TPCAP rules / data README): wheelbase 2.8 m, front overhang 0.96 m,
/// rear overhang 0.929 m, width 1.942 m, 0.75 rad steering. vehicles/tpcap_car.yaml spells out
/// the same figures; the bench loads that file and checks it against these.
inline VehicleParams tpcapCar() {
  VehicleParams v;
  v.wheelbase = 2.8;
  v.length_front = 2.8 + 0.96;
  v.length_rear = 0.929;
  v.width = 1.942;
  v.max_steering = 0.75;
  return v;
}

}  // namespace sitenav::peers
