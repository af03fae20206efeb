#include "sitenav/planning/hybrid_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <unordered_map>

#include "planning/heuristic.hpp"

namespace sitenav {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
// [m] the approach line (buildApproaches) is checked in pieces of this length; room to turn.
constexpr double kApproachPiece = 4.0, kApproachRoom = 1.0;

struct Node {
  Pose2 pose;
  double g = 0.0;
  double clearance = std::numeric_limits<double>::quiet_NaN();  // as curveIsClearFrom measured it
  int gear = 0;  // gear of the motion that reached it (0: the start)
  int parent = -1;
  std::int8_t prim = -1;  // index into the primitive table
  bool closed = false;
  // g + weight x the whole heuristic, computed when the node first reaches the top of the open
  // queue (until then it is queued by the 2-D route part alone, a lower bound); NaN before.
  double f_full = std::numeric_limits<double>::quiet_NaN();
};

struct Primitive {
  Steer steer;
  Gear gear;
  Pose2 end;  // where it ends from the origin heading +x (poseAt of its curve)
};

// Wraps a sum of two angles in (-pi, pi] into (-pi, pi].
double wrapAngle(double a) { return a > kPi ? a - 2.0 * kPi : a <= -kPi ? a + 2.0 * kPi : a; }

// The 2-D part of the heuristic: route length [m] from every cell of the map to the goal cell,
// through the configuration space's axle cells (AxleCells: where the rear axle of a pose whose
// footprint is clear may lie), so no route proves that no valid path exists.
//
// The proof runs on a field of k x k map cells (k >= 1, at most kMaxRouteCells of them), which
// costs the same on any map: a coarse cell is free when any of its map cells is, so a route of
// the axle through free map cells passes through free coarse cells (a diagonal step with both
// orthogonal neighbours free stays so) and an unreachable coarse cell is still a proof. As a
// guide it is poor, though: a wall thinner than a coarse cell vanishes in it, and the search
// then floods the wrong side of the wall. With k > 1 the guide near the goal, where the search
// spends most of its states, is therefore the route on the map's own cells, swept from the goal
// up to kFineRadius (TwoQueueDistanceField's max_key: farther cells keep that bound, a lower
// bound, and then the larger of it and the coarse length guides).
class RouteField {
 public:
  static constexpr long kMaxRouteCells = 1L << 16;

  RouteField(const GridMap& map, const AxleCells& axle, const Pose2& start, const Pose2& goal)
      : map_(&map), axle_(&axle.mask()) {
    const double res = map.resolution();
    const long cells = static_cast<long>(map.width()) * map.height();
    k_ = std::max(
        1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(cells) / kMaxRouteCells))));
    GridMap coarse((map.width() + k_ - 1) / k_, (map.height() + k_ - 1) / k_, res * k_,
                   map.origin(), true);
    for (int cj = 0; cj < coarse.height(); ++cj)
      for (int ci = 0; ci < coarse.width(); ++ci) {
        bool found = false;
        for (int j = cj * k_; j < std::min(map.height(), (cj + 1) * k_) && !found; ++j)
          for (int i = ci * k_; i < std::min(map.width(), (ci + 1) * k_) && !found; ++i)
            found = axle_->free[axle_->index(i, j)];
        if (found) coarse.set(ci, cj, false);
      }
    mask_.assign(coarse);
    res_ = res * k_;
    const Cell gc = map.worldToCell(goal.position());
    if (!map.inside(gc) || !mask_.free[mask_.index(gc.i / k_, gc.j / k_)])
      return;  // no 2-D information
    TwoQueueDistanceField solver;
    solver.compute(mask_, mask_.index(gc.i / k_, gc.j / k_), dist_);
    if (k_ == 1 || !axle_->free[axle_->index(gc.i, gc.j)] || blocked(start.position())) return;
    fine_bound_ = static_cast<float>(kFineRadius / res);
    // Only a window round the goal: a route shorter than the bound stays within it (an 8-connected
    // route is no shorter than its Chebyshev extent), so every distance below the bound is the
    // same as on the whole map, and every cell outside holds the bound as there.
    const int r = static_cast<int>(std::ceil(fine_bound_)) + 2;
    win_i0_ = std::max(0, gc.i - r);
    win_j0_ = std::max(0, gc.j - r);
    window_.width = std::min(map.width() - 1, gc.i + r) - win_i0_ + 1;
    window_.height = std::min(map.height() - 1, gc.j + r) - win_j0_ + 1;
    window_.stride = window_.width + 2;
    window_.free.assign(static_cast<std::size_t>(window_.stride) * (window_.height + 2), 0);
    for (int j = 0; j < window_.height; ++j)
      std::copy_n(
          axle_->free.begin() + static_cast<std::ptrdiff_t>(axle_->index(win_i0_, win_j0_ + j)),
          window_.width, window_.free.begin() + static_cast<std::ptrdiff_t>(window_.index(0, j)));
    solver.compute(window_, window_.index(gc.i - win_i0_, gc.j - win_j0_), fine_dist_, fine_bound_);
  }
  /// Route length [m] from the cell of p less two cells of slack (the exact axle positions lie
  /// anywhere in their cells); kInf where the 2-D route is blocked; 0 without information.
  double at(const Vec2& p) const {
    if (dist_.empty()) return 0.0;
    const Cell c = map_->worldToCell(p);
    if (!map_->inside(c)) return kInf;
    const float d = dist_[mask_.index(c.i / k_, c.j / k_)];
    if (!std::isfinite(d)) return kInf;
    const double coarse = std::max(0.0, (static_cast<double>(d) - 2.0) * res_);
    if (fine_dist_.empty()) return coarse;
    // (Every cell farther than the bound holds it, blocked ones too: no infinity here.)
    const int wi = c.i - win_i0_, wj = c.j - win_j0_;
    const float f = wi >= 0 && wj >= 0 && wi < window_.width && wj < window_.height
                        ? fine_dist_[window_.index(wi, wj)]
                        : fine_bound_;
    const double fine = std::max(0.0, (static_cast<double>(f) - 2.0) * map_->resolution());
    return f < fine_bound_ ? fine : std::max(fine, coarse);  // beyond the bound, both are bounds
  }
  /// Proof that no route for the rear axle leaves p's cell for the goal's (the coarse field).
  bool blocked(const Vec2& p) const {
    if (dist_.empty()) return false;
    const Cell c = map_->worldToCell(p);
    return !map_->inside(c) || !std::isfinite(dist_[mask_.index(c.i / k_, c.j / k_)]);
  }

 private:
  static constexpr double kFineRadius = 64.0;  // [m] of route from the goal on the map's cells

  const GridMap* map_ = nullptr;
  const PaddedMask* axle_ = nullptr;
  double res_ = 1.0;  // [m] of a coarse cell
  int k_ = 1;         // map cells per coarse cell and axis
  PaddedMask mask_;
  std::vector<float> dist_;
  PaddedMask window_;             // the axle mask round the goal, kFineRadius and 2 cells
  int win_i0_ = 0, win_j0_ = 0;   // the window's first cell on the map
  std::vector<float> fine_dist_;  // on the window's cells (k > 1), unreached cells at the bound
  float fine_bound_ = 0.0f;       // [cells] that bound
};

// One search at the configured resolution (config.cell_m and step_m set).
class SearchOnce {
 public:
  // `route`: the 2-D route field, built by the first search that needs it and kept by the
  // caller for the refined searches (it does not depend on the resolution).
  SearchOnce(const FootprintChecker& checker, const AxleCells& axle, const CurveRules& rules,
             const Pose2& start, const Pose2& goal, const HybridSearchConfig& config,
             const StopCondition& stop, std::optional<RouteField>& route)
      : checker_(checker),
        axle_(axle),
        rules_(rules),
        start_(start),
        goal_(goal),
        config_(config),
        stop_(stop),
        cell_(*config.cell_m),
        step_(*config.step_m),
        route_(route) {
    // Primitives: forward (and backward) x left / straight / right.
    for (Gear gr : {Gear::Forward, Gear::Backward}) {
      if (gr == Gear::Backward && !rules.allow_backward) continue;
      for (Steer st : {Steer::Left, Steer::Straight, Steer::Right}) {
        Primitive pr{st, gr, Pose2{}};
        pr.end = primitive(Pose2{}, pr).poseAt(step_);
        prims_.push_back(pr);
      }
    }
  }

  HybridSearchResult run() {
    const GridMap& map = checker_.map();
    const bool finite = std::isfinite(start_.x) && std::isfinite(start_.y) &&
                        std::isfinite(start_.yaw) && std::isfinite(goal_.x) &&
                        std::isfinite(goal_.y) && std::isfinite(goal_.yaw);
    if (!finite) return fail(PlanStatus::InvalidInput, "hybrid search: non-finite start or goal");
    if (map.empty() || !(cell_ > 0.0) || !(step_ > 0.0) || config_.headings < 4 ||
        config_.headings > 4096 || !(rules_.radius > 0.0) || !std::isfinite(rules_.radius) ||
        config_.shot_interval < 1)
      return fail(PlanStatus::InvalidInput, "hybrid search: invalid configuration");
    // No 2-D route from the start cell to the goal cell on the conservatively grown map proves
    // that no valid pose path exists either (the axle would have to cross a blocked cell).
    if (!route_) route_.emplace(checker_.map(), axle_, start_, goal_);
    if (route_->blocked(start_.position()))
      return fail(PlanStatus::NoPath,
                  "hybrid search: no route for the rear axle from the start to "
                  "the goal on the map grown by the footprint's inner disc");
    const Pose2 root{start_.x, start_.y, normalizeAngle(start_.yaw)};  // yaws stay in (-pi, pi]
    nodes_.push_back({root, 0.0, std::numeric_limits<double>::quiet_NaN(), 0, -1, -1, false});
    index_[keyOf(root, 0)] = 0;
    open_.push({config_.heuristic_weight * heuristic(start_), 0});
    buildApproaches();
    const double shot_radius = config_.shot_radius_steps * step_;
    while (!open_.empty()) {
      const auto [f, ni] = open_.top();
      if (best_node_ >= 0 && (f * (1.0 + config_.solution_slack) >= best_cost_ ||
                              res_.expansions >= first_found_ + config_.improve_expansions))
        return finish(best_node_, std::move(best_shot_));
      open_.pop();
      if (nodes_[ni].closed || !settle(ni, f)) continue;
      nodes_[ni].closed = true;
      ++res_.expansions;
      if (std::optional<HybridSearchResult> stop = budgetStop()) return std::move(*stop);
      const double h = (f - nodes_[ni].g) / config_.heuristic_weight;
      // The analytic shot (connectPoses: Dubins in either gear and the shortest Reeds-Shepp words).
      const bool periodic = res_.expansions % static_cast<std::size_t>(config_.shot_interval) == 1;
      if (h <= shot_radius || periodic) tryShot(ni, periodic);
      expand(ni);
    }
    if (best_node_ >= 0) return finish(best_node_, std::move(best_shot_));
    return fail(PlanStatus::NoPath,
                "hybrid search: no path after " + std::to_string(res_.expansions) + " expansions");
  }

 private:
  HybridSearchResult fail(PlanStatus st, std::string msg) {
    res_.status = st;
    res_.message = std::move(msg);
    return res_;
  }

  // The query's stop condition and the search's budgets (time every 64 expansions, expansions):
  // the best solution so far, or budget_exhausted.
  std::optional<HybridSearchResult> budgetStop() {
    if (res_.expansions % 64 == 0) {
      if (stop_()) return fail(PlanStatus::BudgetExhausted, "hybrid search: cancelled");
      const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
      if (el > config_.max_time_s) {
        if (best_node_ >= 0) return finish(best_node_, std::move(best_shot_));
        return fail(PlanStatus::BudgetExhausted, "hybrid search: time budget used up after " +
                                                     std::to_string(res_.expansions) +
                                                     " expansions");
      }
    }
    if (res_.expansions > config_.max_expansions) {
      if (best_node_ >= 0) return finish(best_node_, std::move(best_shot_));
      return fail(PlanStatus::BudgetExhausted, "hybrid search: expansion budget used up");
    }
    return std::nullopt;
  }

  // Lazy heuristic: a node queued by its 2-D route part gets its whole heuristic (the curve
  // length without obstacles too) when it first comes to the top, and is queued again if that
  // raises its f; entries below a node's whole f are stale. The expansion order is that of
  // the whole heuristic, but most generated nodes never need their curve length.
  bool settle(int ni, double f) {
    Node& n = nodes_[ni];
    if (std::isnan(n.f_full)) {
      n.f_full = n.g + config_.heuristic_weight * heuristic(n.pose);
      if (n.f_full > f) {
        open_.push({n.f_full, ni});
        return false;
      }
      return true;
    }
    return f >= n.f_full;  // else a stale entry: the node is queued at its whole f
  }

  double heuristic(const Pose2& p) const {
    double h = route_->at(p.position());
    if (!std::isfinite(h)) return kInf;
    const std::optional<CurvePath> free = rules_.allow_backward
                                              ? shortestReedsShepp(p, goal_, rules_.radius)
                                              : shortestDubins(p, goal_, rules_.radius);
    if (free) h = std::max(h, free->length());
    return h;
  }

  std::uint64_t keyOf(const Pose2& p, int gear) const {
    const Vec2 origin = checker_.map().origin();
    const int H = config_.headings;
    const auto ix = static_cast<std::int64_t>(std::floor((p.x - origin.x()) / cell_)) + (1 << 20);
    const auto iy = static_cast<std::int64_t>(std::floor((p.y - origin.y()) / cell_)) + (1 << 20);
    int ih = static_cast<int>(std::lround(p.yaw / (2.0 * kPi) * H)) % H;  // yaw in (-pi, pi]
    if (ih < 0) ih += H;
    return (static_cast<std::uint64_t>(ix) << 36) ^ (static_cast<std::uint64_t>(iy) << 14) ^
           (static_cast<std::uint64_t>(ih) << 1) ^ static_cast<std::uint64_t>(gear < 0 ? 1 : 0);
  }

  CurvePath primitive(const Pose2& from, const Primitive& p) const {
    CurvePath c;
    c.start = from;
    c.radius = rules_.radius;
    c.pieces = {{p.steer, p.gear, step_}};
    return c;
  }

  // A goal tight beside an obstacle is often reached only by driving straight onto it, which
  // few shots from the search's states do: the first pose behind the goal (forward arrival) or
  // ahead of it (backward) on its line, at most approach_max_m away, whose footprint has room to
  // turn (clearance kApproachRoom beyond the demand) and whose straight to the goal is clear,
  // is an extra shot target, each shot then followed by that straight.
  void buildApproaches() {
    const Vec2 f = goal_.heading();
    CurveRules inner = rules_;  // no end relief between the line's pieces
    inner.end_relief_m = 0.0;
    for (Gear gr : {Gear::Forward, Gear::Backward}) {
      if ((gr == Gear::Backward && !rules_.allow_backward) ||
          (config_.arrival && *config_.arrival != gr))
        continue;
      for (double d = kApproachPiece; d <= config_.approach_max_m; d += kApproachPiece) {
        const Vec2 p = goal_.position() - sign(gr) * d * f;
        CurvePath piece;  // from the pose at d to the one at d - kApproachPiece
        piece.start = Pose2{p.x(), p.y(), goal_.yaw};
        piece.radius = rules_.radius;
        piece.pieces = {{Steer::Straight, gr, kApproachPiece}};
        if (!curveIsClear(piece, checker_, d == kApproachPiece ? rules_ : inner)) break;
        if (checker_.clearance(piece.start, rules_.clearance_m + kApproachRoom) <
            rules_.clearance_m + kApproachRoom)
          continue;
        piece.pieces.front().length = d;
        // (A goal with room is reached by the ordinary shots.) The whole line once more as the
        // curve it will be: the relief of its demand is at its two ends only.
        if (d > kApproachPiece && curveIsClear(piece, checker_, rules_))
          approaches_.push_back(std::move(piece));
        break;
      }
    }
  }

  // Only shots cheaper than the best solution so far are worth checking: at the goal, and (on
  // the periodic shots) at the approach poses.
  void tryShot(int ni, bool periodic) {
    const Node& cur = nodes_[ni];
    if (auto shot = connectPoses(cur.pose, cur.gear, goal_, best_cost_ - cur.g, checker_, rules_)) {
      const int arrive = shot->pieces.empty() ? cur.gear : sign(shot->pieces.back().gear);
      if (!config_.arrival || arrive == sign(*config_.arrival))
        keepShot(ni, cur.g + curveCost(*shot, cur.gear, rules_), std::move(*shot), -1);
    }
    if (!periodic) return;
    for (std::size_t k = 0; k < approaches_.size(); ++k) {
      const CurvePath& line = approaches_[k];
      const int gear = sign(line.pieces.front().gear);
      const double rest = curveCost(line, gear, rules_);
      auto shot = connectPoses(cur.pose, cur.gear, line.start, best_cost_ - cur.g - rest, checker_,
                               rules_, gear);
      if (!shot) continue;
      const int arrive =
          shot->pieces.empty() ? cur.gear : gear;  // (empty: the node is the approach pose)
      const double total =
          cur.g + curveCost(*shot, cur.gear, rules_) + curveCost(line, arrive, rules_);
      keepShot(ni, total, std::move(*shot), static_cast<int>(k));
    }
  }

  // `approach`: the index of the approach line the shot leads to, -1 for a shot at the goal.
  void keepShot(int ni, double total, CurvePath shot, int approach) {
    if (!(total < best_cost_)) return;
    if (best_node_ < 0) first_found_ = res_.expansions;
    best_cost_ = total;
    best_node_ = ni;
    best_shot_ = std::move(shot);
    best_approach_ = approach;
  }

  void expand(int ni) {
    const Node cur = nodes_[ni];
    const Vec2 f = cur.pose.heading();
    for (std::size_t pi = 0; pi < prims_.size(); ++pi) {
      const CurvePath c = primitive(cur.pose, prims_[pi]);
      const Pose2& d = prims_[pi].end;  // rotated into the node's frame
      const Pose2 end{cur.pose.x + f.x() * d.x - f.y() * d.y,
                      cur.pose.y + f.y() * d.x + f.x() * d.y, wrapAngle(cur.pose.yaw + d.yaw)};
      const int gear = sign(prims_[pi].gear);
      const std::uint64_t key = keyOf(end, gear);
      const double g = cur.g + curveCost(c, cur.gear, rules_);
      const auto it = index_.find(key);
      if (it != index_.end() && (nodes_[it->second].closed || nodes_[it->second].g <= g + 1e-9))
        continue;
      double c_end = 0.0;
      if (!curveIsClearFrom(c, checker_, rules_, cur.clearance, &c_end)) continue;
      const double hn = route_->at(end.position());  // the rest of the heuristic when it is popped
      if (!std::isfinite(hn)) continue;
      const Node node{end, g, c_end, gear, ni, static_cast<std::int8_t>(pi), false};
      if (it != index_.end()) {
        nodes_[it->second] = node;
        open_.push({g + config_.heuristic_weight * hn, it->second});
      } else {
        nodes_.push_back(node);
        const int id = static_cast<int>(nodes_.size()) - 1;
        index_.emplace(key, id);
        open_.push({g + config_.heuristic_weight * hn, id});
      }
    }
  }

  HybridSearchResult finish(int last, CurvePath shot) {
    std::vector<int> chain;
    for (int n = last; n >= 0; n = nodes_[n].parent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    res_.anchors.push_back({start_, 0, 0.0});
    for (std::size_t k = 1; k < chain.size(); ++k) {
      const Node& n = nodes_[chain[k]];
      res_.curves.push_back(primitive(nodes_[n.parent].pose, prims_[n.prim]));
      res_.anchors.push_back({n.pose, n.gear, n.g});
    }
    const Node& n = nodes_[last];
    res_.cost = n.g;
    int arrive = n.gear;
    // One more curve to `end` (an empty one: the last anchor is there already, exactly).
    const auto reach = [&](CurvePath c, const Pose2& end) {
      if (c.pieces.empty()) {
        res_.anchors.back().pose = end;
        return;
      }
      res_.cost += curveCost(c, arrive, rules_);
      arrive = sign(c.pieces.back().gear);
      res_.curves.push_back(std::move(c));
      res_.anchors.push_back({end, arrive, res_.cost});
    };
    if (best_approach_ >= 0) {  // the approach pose, then the straight onto the goal
      const CurvePath& line = approaches_[static_cast<std::size_t>(best_approach_)];
      reach(std::move(shot), line.start);
      reach(line, goal_);
    } else {
      reach(std::move(shot), goal_);
    }
    res_.status = PlanStatus::Ok;
    res_.message = "hybrid search: " + std::to_string(res_.expansions) + " expansions, " +
                   std::to_string(res_.curves.size()) + " curves";
    return res_;
  }

  const FootprintChecker& checker_;
  const AxleCells& axle_;
  const CurveRules& rules_;
  const Pose2 start_, goal_;
  const HybridSearchConfig& config_;
  const StopCondition& stop_;
  const double cell_, step_;
  const Clock::time_point t0_ = Clock::now();
  std::vector<Primitive> prims_;
  std::optional<RouteField>& route_;  // built once the inputs are known to be valid
  HybridSearchResult res_;
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, int> index_;  // closed-set cell -> best node
  using Entry = std::pair<double, int>;           // (f, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  // The cheapest solution so far: the node it leaves from and its shot.
  double best_cost_ = kInf;
  int best_node_ = -1;
  CurvePath best_shot_;
  int best_approach_ = -1;
  std::vector<CurvePath> approaches_;  // clear straights onto the goal (buildApproaches)
  std::size_t first_found_ = 0;        // expansions when the first solution was found
};

HybridSearchResult searchOnce(const FootprintChecker& checker, const AxleCells& axle,
                              const CurveRules& rules, const Pose2& start, const Pose2& goal,
                              const HybridSearchConfig& config, const StopCondition& stop,
                              std::optional<RouteField>& route) {
  return SearchOnce(checker, axle, rules, start, goal, config, stop, route).run();
}

}  // namespace

HybridSearchResult hybridSearch(const FootprintChecker& checker, const AxleCells& axle,
                                const CurveRules& rules, const Pose2& start, const Pose2& goal,
                                const HybridSearchConfig& config,
                                const std::function<bool()>& cancel) {
  return hybridSearch(checker, axle, rules, start, goal, config, StopCondition(cancel));
}

HybridSearchResult hybridSearch(const FootprintChecker& checker, const AxleCells& axle,
                                const CurveRules& rules, const Pose2& start, const Pose2& goal,
                                const HybridSearchConfig& config, const StopCondition& stop) {
  HybridSearchConfig c = config;
  const VehicleParams& v = checker.vehicle();
  c.cell_m =
      config.cell_m.value_or(std::max(checker.map().resolution(), 0.1 * v.minTurningRadius()));
  c.step_m = config.step_m.value_or(1.5 * std::sqrt(2.0) * *c.cell_m);
  if (config.refinements < 0 ||
      !(config.refinement_factor > 0.0 && config.refinement_factor < 1.0)) {
    HybridSearchResult r;
    r.status = PlanStatus::InvalidInput;
    r.message = "hybrid search: invalid configuration";
    return r;
  }
  std::size_t expansions = 0;
  std::optional<RouteField> route;
  for (int level = 0;; ++level) {
    HybridSearchResult r = searchOnce(checker, axle, rules, start, goal, c, stop, route);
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
