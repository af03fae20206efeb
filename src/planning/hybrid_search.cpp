#include "sitenav/planning/hybrid_search.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>

#include "sitenav/grid/region_growing.hpp"
#include "sitenav/planning/heuristic.hpp"

namespace sitenav {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  Pose2 pose;
  double g = 0.0;
  double clearance = std::numeric_limits<double>::quiet_NaN();  // as curveIsClearFrom measured it
  int gear = 0;         // gear of the motion that reached it (0: the start)
  int parent = -1;
  std::int8_t prim = -1;  // index into the primitive table
  bool closed = false;
};

struct Primitive {
  Steer steer;
  Gear gear;
};

// The 2-D part of the heuristic: route length [m] from every cell of the checker's map to the
// goal cell, on the map grown by the largest disc (about the rear axle) inside the footprint.
// A pose whose footprint is clear has its axle farther than r_in from every obstacle square, so
// its cell centre is farther than r_in - (sqrt 2 / 2 - 1 / 2) res from every obstacle centre:
// disc growth by g cells with g res below that never blocks a cell a valid pose can occupy.
class RouteField {
 public:
  RouteField(const FootprintChecker& checker, const Pose2& goal) {
    const GridMap& map = checker.map();
    const VehicleParams& v = checker.vehicle();
    res_ = map.resolution();
    const double r_in = std::max(0.0, std::min({0.5 * v.width, v.length_rear, v.length_front}));
    const int grow = std::max(0, static_cast<int>(std::ceil((r_in - 0.2072 * res_) / res_)) - 1);
    const GridMap grown = grow > 0 ? regionGrowing(map, grow, GrowthShape::Disc) : map;
    mask_.assign(grown);
    map_ = &map;
    const Cell gc = map.worldToCell(goal.position());
    if (!map.inside(gc) || !mask_.free[mask_.index(gc.i, gc.j)]) return;  // no 2-D information
    TwoQueueDistanceField solver;
    solver.compute(mask_, mask_.index(gc.i, gc.j), dist_);
  }
  /// Lower-bound-like route length [m] from the cell of p; kInf where the 2-D route is blocked;
  /// 0 without information.
  double at(const Vec2& p) const {
    if (dist_.empty()) return 0.0;
    const Cell c = map_->worldToCell(p);
    if (!map_->inside(c)) return kInf;
    const float d = dist_[mask_.index(c.i, c.j)];
    if (!std::isfinite(d)) return kInf;
    // Two cells of slack: the exact axle positions lie anywhere in their cells.
    return std::max(0.0, (static_cast<double>(d) - 2.0) * res_);
  }

 private:
  const GridMap* map_ = nullptr;
  double res_ = 1.0;
  PaddedMask mask_;
  std::vector<float> dist_;
};

// One search at the configured resolution (config.cell_m and step_m set).
HybridSearchResult searchOnce(const FootprintChecker& checker, const CurveRules& rules,
                              const Pose2& start, const Pose2& goal,
                              const HybridSearchConfig& config,
                              const std::function<bool()>& cancel) {
  const auto t0 = Clock::now();
  HybridSearchResult res;
  auto fail = [&](PlanStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    return res;
  };
  const GridMap& map = checker.map();
  const double cell = *config.cell_m, step = *config.step_m;
  const bool finite = std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.yaw) &&
                      std::isfinite(goal.x) && std::isfinite(goal.y) && std::isfinite(goal.yaw);
  if (!finite) return fail(PlanStatus::InvalidInput, "hybrid search: non-finite start or goal");
  if (map.empty() || !(cell > 0.0) || !(step > 0.0) || config.headings < 4 ||
      config.headings > 4096 || !(rules.radius > 0.0) || !std::isfinite(rules.radius) ||
      config.shot_interval < 1)
    return fail(PlanStatus::InvalidInput, "hybrid search: invalid configuration");

  // Primitives: forward (and backward) x left / straight / right.
  std::vector<Primitive> prims;
  for (Gear gr : {Gear::Forward, Gear::Backward}) {
    if (gr == Gear::Backward && !rules.allow_backward) continue;
    for (Steer st : {Steer::Left, Steer::Straight, Steer::Right}) prims.push_back({st, gr});
  }
  auto primitive = [&](const Pose2& from, const Primitive& p) {
    CurvePath c;
    c.start = from;
    c.radius = rules.radius;
    c.pieces = {{p.steer, p.gear, step}};
    return c;
  };

  // No 2-D route from the start cell to the goal cell on the conservatively grown map proves
  // that no valid pose path exists either (the axle would have to cross a blocked cell).
  const RouteField route(checker, goal);
  if (!std::isfinite(route.at(start.position())))
    return fail(PlanStatus::NoPath, "hybrid search: no route for the rear axle from the start to "
                                    "the goal on the map grown by the footprint's inner disc");
  auto heuristic = [&](const Pose2& p) {
    double h = route.at(p.position());
    if (!std::isfinite(h)) return kInf;
    const std::optional<CurvePath> free = rules.allow_backward
                                              ? shortestReedsShepp(p, goal, rules.radius)
                                              : shortestDubins(p, goal, rules.radius);
    if (free) h = std::max(h, free->length());
    return h;
  };

  const Vec2 origin = map.origin();
  const int H = config.headings;
  auto keyOf = [&](const Pose2& p, int gear) -> std::uint64_t {
    const auto ix = static_cast<std::int64_t>(std::floor((p.x - origin.x()) / cell)) + (1 << 20);
    const auto iy = static_cast<std::int64_t>(std::floor((p.y - origin.y()) / cell)) + (1 << 20);
    int ih = static_cast<int>(std::lround(normalizeAngle(p.yaw) / (2.0 * kPi) * H)) % H;
    if (ih < 0) ih += H;
    return (static_cast<std::uint64_t>(ix) << 36) ^ (static_cast<std::uint64_t>(iy) << 14) ^
           (static_cast<std::uint64_t>(ih) << 1) ^ static_cast<std::uint64_t>(gear < 0 ? 1 : 0);
  };

  std::vector<Node> nodes;
  std::unordered_map<std::uint64_t, int> index;  // closed-set cell -> best node
  using Entry = std::pair<double, int>;          // (f, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  nodes.push_back({start, 0.0, std::numeric_limits<double>::quiet_NaN(), 0, -1, -1, false});
  index[keyOf(start, 0)] = 0;
  open.push({heuristic(start), 0});

  auto finish = [&](int last, CurvePath shot) {
    std::vector<int> chain;
    for (int n = last; n >= 0; n = nodes[n].parent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    res.anchors.push_back({start, 0, 0.0});
    for (std::size_t k = 1; k < chain.size(); ++k) {
      const Node& n = nodes[chain[k]];
      res.curves.push_back(primitive(nodes[n.parent].pose, prims[n.prim]));
      res.anchors.push_back({n.pose, n.gear, n.g});
    }
    const Node& n = nodes[last];
    res.cost = n.g + curveCost(shot, n.gear, rules);
    const int arrive = shot.pieces.empty() ? n.gear : sign(shot.pieces.back().gear);
    if (!shot.pieces.empty()) res.curves.push_back(std::move(shot));
    res.anchors.push_back({goal, arrive, res.cost});
    res.status = PlanStatus::Ok;
    res.message = "hybrid search: " + std::to_string(res.expansions) + " expansions, " +
                  std::to_string(res.curves.size()) + " curves";
    return res;
  };

  const double shot_radius = config.shot_radius_steps * step;
  // The cheapest solution so far: the node it leaves from and its shot.
  double best_cost = kInf;
  int best_node = -1;
  CurvePath best_shot;
  std::size_t first_found = 0;  // expansions when the first solution was found
  while (!open.empty()) {
    const auto [f, ni] = open.top();
    if (best_node >= 0 && (f * (1.0 + config.solution_slack) >= best_cost ||
                           res.expansions >= first_found + config.improve_expansions))
      return finish(best_node, std::move(best_shot));
    open.pop();
    if (nodes[ni].closed) continue;
    nodes[ni].closed = true;
    ++res.expansions;
    if (res.expansions % 64 == 0) {
      if (cancel && cancel()) return fail(PlanStatus::BudgetExhausted, "hybrid search: cancelled");
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      if (el > config.max_time_s) {
        if (best_node >= 0) return finish(best_node, std::move(best_shot));
        return fail(PlanStatus::BudgetExhausted, "hybrid search: time budget used up after " +
                                                     std::to_string(res.expansions) + " expansions");
      }
    }
    if (res.expansions > config.max_expansions) {
      if (best_node >= 0) return finish(best_node, std::move(best_shot));
      return fail(PlanStatus::BudgetExhausted, "hybrid search: expansion budget used up");
    }
    const Node cur = nodes[ni];
    const double h = f - cur.g;
    // The analytic shot (connectPoses: Dubins in either gear and the shortest Reeds-Shepp words).
    if (h <= shot_radius || res.expansions % static_cast<std::size_t>(config.shot_interval) == 1) {
      // Only shots cheaper than the best solution so far are worth checking.
      if (auto shot = connectPoses(cur.pose, cur.gear, goal, best_cost - cur.g, checker, rules)) {
        const int arrive = shot->pieces.empty() ? cur.gear : sign(shot->pieces.back().gear);
        const double total = cur.g + curveCost(*shot, cur.gear, rules);
        if ((!config.arrival || arrive == sign(*config.arrival)) && total < best_cost) {
          if (best_node < 0) first_found = res.expansions;
          best_cost = total;
          best_node = ni;
          best_shot = std::move(*shot);
        }
      }
    }
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const CurvePath c = primitive(cur.pose, prims[pi]);
      Pose2 end = c.poseAt(step);
      end.yaw = normalizeAngle(end.yaw);
      const int gear = sign(prims[pi].gear);
      const std::uint64_t key = keyOf(end, gear);
      const double g = cur.g + curveCost(c, cur.gear, rules);
      const auto it = index.find(key);
      if (it != index.end() && (nodes[it->second].closed || nodes[it->second].g <= g + 1e-9))
        continue;
      double c_end = 0.0;
      if (!curveIsClearFrom(c, checker, rules, cur.clearance, &c_end)) continue;
      const double hn = heuristic(end);
      if (!std::isfinite(hn)) continue;
      if (it != index.end()) {
        nodes[it->second] = {end, g, c_end, gear, ni, static_cast<std::int8_t>(pi), false};
        open.push({g + hn, it->second});
      } else {
        nodes.push_back({end, g, c_end, gear, ni, static_cast<std::int8_t>(pi), false});
        const int id = static_cast<int>(nodes.size()) - 1;
        index.emplace(key, id);
        open.push({g + hn, id});
      }
    }
  }
  if (best_node >= 0) return finish(best_node, std::move(best_shot));
  return fail(PlanStatus::NoPath, "hybrid search: no path after " +
                                      std::to_string(res.expansions) + " expansions");
}

}  // namespace

HybridSearchResult hybridSearch(const FootprintChecker& checker, const CurveRules& rules,
                                const Pose2& start, const Pose2& goal,
                                const HybridSearchConfig& config,
                                const std::function<bool()>& cancel) {
  HybridSearchConfig c = config;
  const VehicleParams& v = checker.vehicle();
  c.cell_m = config.cell_m.value_or(std::max(checker.map().resolution(), 0.1 * v.minTurningRadius()));
  c.step_m = config.step_m.value_or(1.5 * std::sqrt(2.0) * *c.cell_m);
  if (config.refinements < 0 || !(config.refinement_factor > 0.0 && config.refinement_factor < 1.0)) {
    HybridSearchResult r;
    r.status = PlanStatus::InvalidInput;
    r.message = "hybrid search: invalid configuration";
    return r;
  }
  std::size_t expansions = 0;
  for (int level = 0;; ++level) {
    HybridSearchResult r = searchOnce(checker, rules, start, goal, c, cancel);
    expansions += r.expansions;
    // Only a search that exhausted its space at this resolution is worth repeating finer (not
    // the 2-D proof, which holds at every resolution, and not a budget stop).
    if (r.status != PlanStatus::NoPath || r.expansions == 0 || level >= config.refinements) {
      r.expansions = expansions;
      if (level > 0) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " (refined %d time(s): cell %.3g m, step %.3g m)", level,
                      *c.cell_m, *c.step_m);
        r.message += buf;
      }
      return r;
    }
    c.cell_m = *c.cell_m * config.refinement_factor;
    c.step_m = *c.step_m * config.refinement_factor;
  }
}

}  // namespace sitenav
