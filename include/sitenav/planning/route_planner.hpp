#pragma once
/// \file The route recipe of a machine whose follower needs more clearance than the planner's
/// (the uncertainty rule, ControllerConfig::uncertainty_k): a wide planner on the site grown by
/// that clearance first, the ordinary planner when it finds no route. Built from one clearance
/// value; the scenario runner and the Navigator both plan with it.
#include <functional>
#include <memory>
#include <optional>

#include "sitenav/planning/planner.hpp"

namespace sitenav {

/// How one route query uses the two planners.
struct RouteOptions {
  /// Try the wide route first (when the RoutePlanner has one). false: the ordinary one only.
  bool wide = true;
  /// [s] > 0: the wide route gets at most this (a replan); the ordinary route follows when it
  /// finds none in time. <= 0: its planner's whole time budget.
  double wide_budget_s = 0.0;
  /// Asked with each planner, before that planner's own query (the wide one first): a plan it
  /// returns is taken as that planner's route (e.g. a detour back onto the old plan, verified
  /// on that planner's site). Empty: nothing before.
  std::function<std::optional<PlanResult>(const Planner&)> before;
};

/// A route and the planner that made it.
struct RoutePlan {
  PlanResult result;
  /// The wide planner made it (when it failed: the last planner asked was the wide one).
  bool wide = false;
  /// RouteOptions::before gave it.
  bool from_before = false;
};

class RoutePlanner {
 public:
  /// The ordinary planner on `map` (`config`, `trajectory`; unset margins are the map's
  /// vehicle's safety_margin_m) and, when `route_clearance_m` exceeds its required clearance, a
  /// wide one: safety margin and required clearance both at least `route_clearance_m`, on the
  /// original map grown by it. A growth the site preparation refuses (too large for the map)
  /// leaves ordinary routes only. Both share `checker` (the checker of map->original(); null:
  /// one is built) and the axle cells. \throws std::invalid_argument as Planner does for the
  /// ordinary planner.
  RoutePlanner(std::shared_ptr<const PlanningMap> map, const PlannerConfig& config,
               const TrajectoryConfig& trajectory, double route_clearance_m,
               std::shared_ptr<const FootprintChecker> checker = nullptr);

  /// Both planners after the original map changed inside `changed` (Planner::withChanges),
  /// sharing one updated checker and one set of axle cells (`checker`, already updated; null: the
  /// ordinary planner's is updated once).
  RoutePlanner withChanges(const GridMap& original, const CellRect& changed,
                           std::shared_ptr<const FootprintChecker> checker = nullptr) const;

  /// The wide route, then the ordinary one (RouteOptions). Never throws on ordinary failure.
  RoutePlan plan(const Pose2& start, const Pose2& goal, const RouteOptions& options = {}) const;

  const Planner& ordinary() const { return ordinary_; }
  /// The wide planner; null when the route clearance is no wider or its growth was refused.
  const Planner* wide() const { return wide_ ? &*wide_ : nullptr; }
  /// [m] the clearance the wide route keeps (0: none asked).
  double routeClearance() const { return route_clearance_m_; }

 private:
  RoutePlanner(Planner ordinary, std::optional<Planner> wide, double route_clearance_m);
  Planner ordinary_;
  std::optional<Planner> wide_;
  double route_clearance_m_ = 0.0;
};

}  // namespace sitenav
