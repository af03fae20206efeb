#include "sitenav/planning/route_planner.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace sitenav {

namespace {

// The wide planner of RoutePlanner's constructor; none when not wider or refused.
std::optional<Planner> widePlanner(const Planner& ordinary, const PlannerConfig& config,
                                   const TrajectoryConfig& trajectory, double clearance) {
  if (!(clearance > ordinary.requiredClearance())) return std::nullopt;
  const PlanningMap& map = ordinary.map();
  PlannerConfig wide = config;
  wide.safety_margin = std::max(wide.safetyMargin(map.vehicle()), clearance);
  TrajectoryConfig wide_trajectory = trajectory;
  wide_trajectory.required_clearance_m = clearance;
  try {
    return Planner(std::make_shared<const PlanningMap>(map.original(), map.vehicle(), wide), wide,
                   wide_trajectory, ordinary.checkerPtr(), ordinary.space().axleCellsPtr());
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // a growth the site preparation refuses: ordinary routes only
  }
}

}  // namespace

RoutePlanner::RoutePlanner(std::shared_ptr<const PlanningMap> map, const PlannerConfig& config,
                           const TrajectoryConfig& trajectory, double route_clearance_m,
                           std::shared_ptr<const FootprintChecker> checker)
    : ordinary_(std::move(map), config, trajectory, std::move(checker)),
      wide_(widePlanner(ordinary_, config, trajectory, route_clearance_m)),
      route_clearance_m_(route_clearance_m) {}

RoutePlanner::RoutePlanner(Planner ordinary, std::optional<Planner> wide, double route_clearance_m)
    : ordinary_(std::move(ordinary)),
      wide_(std::move(wide)),
      route_clearance_m_(route_clearance_m) {}

RoutePlanner RoutePlanner::withChanges(const GridMap& original, const CellRect& changed,
                                       std::shared_ptr<const FootprintChecker> checker) const {
  if (!checker)
    checker = std::make_shared<const FootprintChecker>(
        ordinary_.checker().withChanges(original, changed));
  Planner ordinary = ordinary_.withChanges(original, changed, checker);
  std::optional<Planner> wide;
  if (wide_) wide = wide_->withChanges(original, changed, checker, ordinary.space().axleCellsPtr());
  return RoutePlanner(std::move(ordinary), std::move(wide), route_clearance_m_);
}

RoutePlan RoutePlanner::plan(const Pose2& start, const Pose2& goal,
                             const RouteOptions& options) const {
  using Clock = std::chrono::steady_clock;
  RoutePlan out;
  const Planner* wide = options.wide ? this->wide() : nullptr;
  for (const Planner* p : {wide, &ordinary_}) {
    if (!p) continue;
    out.wide = p == wide;
    if (options.before) {
      if (std::optional<PlanResult> r = options.before(*p)) {
        out.result = std::move(*r);
        out.from_before = true;
        return out;
      }
    }
    QueryOptions query;
    if (p == wide && options.wide_budget_s > 0.0) {
      const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(options.wide_budget_s));
      query.cancel = [until] { return Clock::now() >= until; };
    }
    out.result = p->plan(start, goal, query);
    if (out.result) return out;
  }
  return out;
}

}  // namespace sitenav
