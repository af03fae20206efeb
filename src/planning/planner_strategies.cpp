// Planner::plan and its strategies (docs/PLANNING.md, "The strategies and the deadline"): each
// strategy is an object built once with the planner from its part of the configuration; it
// says whether it applies to what the strategies before it found out (typed findings, not
// their statuses) and runs on the problem with the query's one stop condition.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "planner_internal.hpp"
#include "sitenav/planning/planner.hpp"

namespace sitenav {

using detail::curveMessage;
using detail::fmt;

// One query on its way through the strategies: the ends (checked), the caller's options.
struct Planner::Problem {
  Pose2 start, goal;
  QueryOptions options;
  StopCondition::Clock::time_point t0;
  LatticeWorkspace& ws;  ///< the lattice's working memory for this query
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(StopCondition::Clock::now() - t0).count();
  }
};

// What the strategies before have found out about the query.
struct Planner::Findings {
  /// The lattice on the site's blocks holds no path between the ends (also before it ran:
  /// nothing rules the fallbacks out yet).
  bool lattice_no_path = true;
  /// The lattice found paths, but none became a drivable, verified trajectory.
  bool lattice_not_drivable = false;
  /// The query's input is invalid for the searches: no curve strategy can help.
  bool invalid_input = false;
  /// The failure reported when no strategy succeeds: the lattice's (no_path until it ran).
  PlanResult failure;
  bool out_of_budget = false;  ///< some search stopped on its budget: a failure proves nothing
  bool found_path = false;     ///< some strategy found a path whose trajectory failed the check
  std::string notes;           ///< why fallbacks failed, for the message
};

class Planner::Strategy {
 public:
  virtual ~Strategy() = default;
  /// Whether the strategy can succeed given what the strategies before found out.
  virtual bool applies(const Planner& site, const Findings& f) const = 0;
  /// A verified plan, or a typed failure; records what it found out in `f`.
  virtual PlanResult run(const Planner& site, const Problem& q, Findings& f,
                         const StopCondition& stop) const = 0;
};

namespace {
// The curve strategies need curves and a valid query.
bool curvesMayHelp(const TrajectoryConfig& tc, const auto& f) {
  return !f.invalid_input && !tc.curve_radius_factors.empty();
}
}  // namespace

// The paper's extended A* on the site's block map; curves shortcut its path, the paper's
// spline repairs and re-plans.
class Planner::LatticeStrategy final : public Planner::Strategy {
 public:
  bool applies(const Planner&, const Findings&) const override { return true; }
  PlanResult run(const Planner& site, const Problem& q, Findings& f,
                 const StopCondition& stop) const override {
    PlanResult r = site.planOn(site.space_->map(), q.start, q.goal, q.options, stop, q.ws);
    if (r) return r;  // a plan is returned as it is
    f.lattice_no_path = r.status == PlanStatus::NoPath;
    f.lattice_not_drivable = r.status == PlanStatus::Infeasible;
    f.invalid_input = r.status == PlanStatus::InvalidInput;
    f.found_path = f.found_path || f.lattice_not_drivable;
    f.failure = r;
    return r;
  }
};

// The lattice cannot represent the manoeuvre (a slot barely longer than the machine, a turn
// across a corridor, blocked alternate goals) or found nothing drivable: hybrid A* over curve
// primitives with the analytic shot, then the curve shortcut over its poses.
class Planner::HybridSearchStrategy final : public Planner::Strategy {
 public:
  explicit HybridSearchStrategy(HybridSearchConfig config) : config_(std::move(config)) {}
  bool applies(const Planner& site, const Findings& f) const override {
    return curvesMayHelp(site.traj_config_, f);
  }
  PlanResult run(const Planner& site, const Problem& q, Findings& f,
                 const StopCondition& stop) const override {
    PlanResult r;
    const TrajectoryConfig& tc = site.traj_config_;
    HybridSearchConfig hc = config_;
    hc.arrival = q.options.arrival;
    const HybridSearchResult hs =
        hybridSearch(site.space_->checker(), site.space_->axleCells(),
                     site.curveRules(tc.curve_radius_factors.front()), q.start, q.goal, hc, stop);
    r.stats.expansions = hs.expansions;
    f.found_path = f.found_path || static_cast<bool>(hs);
    f.notes += "; " + (hs ? std::string("hybrid search: its path failed the trajectory check")
                          : hs.message);
    // A tiny slack: the shortcut re-derives each primitive as a Dubins path (rounding).
    if (hs && site.planCurves(hs.anchors, 1e-6 * (1.0 + hs.cost), {Gear(hs.anchors.back().gear)},
                              site.finalStraight(site.space_->map()), r, stop)) {
      r.status = PlanStatus::Ok;
      r.strategy = PlanStrategy::HybridSearch;
      r.stats.hybrid_search = true;
      r.stats.expansions = hs.expansions;
      r.stats.repairs = 1;
      r.message = curveMessage(r) + " (hybrid search, " + std::to_string(hs.expansions) +
                  " expansions; the lattice gave " + toString(f.failure.status) + ")";
      return r;
    }
    r.status =
        hs.status == PlanStatus::BudgetExhausted ? PlanStatus::BudgetExhausted : PlanStatus::NoPath;
    return r;
  }

 private:
  HybridSearchConfig config_;
};

// Fallback block maps. Finer blocks (only with curves: the lattice is then just the guide, its
// sharp turns are not driven) pass gaps the site's blocks close: after no_path or infeasible.
// Coarser blocks give gentler lattice turns: after infeasible.
class Planner::BlockMapStrategy final : public Planner::Strategy {
 public:
  explicit BlockMapStrategy(bool finer) : finer_(finer) {}
  bool applies(const Planner&, const Findings& f) const override {
    return finer_ ? f.lattice_no_path || f.lattice_not_drivable : f.lattice_not_drivable;
  }
  PlanResult run(const Planner& site, const Problem& q, Findings& f,
                 const StopCondition& stop) const override {
    PlanResult none;
    for (const auto& fb : site.space_->fallbacks()) {
      if ((fb->blockSize() < site.space_->map().blockSize()) != finer_) continue;
      if (stop.expired()) break;
      PlanResult r = site.planOn(*fb, q.start, q.goal, q.options, stop, q.ws);
      r.stats.repairs += 1;
      if (r) {
        r.strategy = finer_ ? PlanStrategy::FinerBlocks : PlanStrategy::CoarserBlocks;
        r.message += " (block size " + std::to_string(fb->blockSize()) + " cells)";
        r.stats.expansions += none.stats.expansions;
        r.stats.repairs += none.stats.repairs;
        return r;
      }
      none.stats.expansions += r.stats.expansions;
      none.stats.repairs += r.stats.repairs;
      f.found_path = f.found_path || r.status == PlanStatus::Infeasible;
      if (r.status == PlanStatus::BudgetExhausted) none.status = PlanStatus::BudgetExhausted;
    }
    return none;
  }

 private:
  bool finer_;
};

// The analytic shot alone, at any cost (e.g. a start inside the grown obstacles that the real
// footprint clears, when the hybrid search is off or ran out of budget).
class Planner::AnalyticShotStrategy final : public Planner::Strategy {
 public:
  bool applies(const Planner& site, const Findings& f) const override {
    return curvesMayHelp(site.traj_config_, f);
  }
  PlanResult run(const Planner& site, const Problem& q, Findings& f,
                 const StopCondition& stop) const override {
    PlanResult r;
    if (site.planCurves({{q.start, 0, 0.0}, {q.goal, 0, 0.0}},
                        std::numeric_limits<double>::infinity(), site.arrivalGears(),
                        site.finalStraight(site.space_->map()), r, stop)) {
      r.status = PlanStatus::Ok;
      r.strategy = PlanStrategy::AnalyticShot;
      r.message = curveMessage(r) + " (the lattice gave " + toString(f.failure.status) + ")";
      return r;
    }
    r.status = PlanStatus::NoPath;
    return r;
  }
};

// The lattice cannot arrive with the target's heading (both alternate goals blocked or dead
// ends): a lattice path to the target position with another heading, and curves turn the
// machine onto the exact target (at any cost: this is the last resort).
class Planner::RotatedHeadingStrategy final : public Planner::Strategy {
 public:
  bool applies(const Planner& site, const Findings& f) const override {
    return curvesMayHelp(site.traj_config_, f) && (f.lattice_no_path || f.lattice_not_drivable);
  }
  PlanResult run(const Planner& site, const Problem& q, Findings& f,
                 const StopCondition& stop) const override {
    PlanResult r;
    std::size_t expansions = 0;
    const PlanningMap& map = site.space_->map();
    for (int k : {1, -1, 2, -2, 3, -3, 4}) {
      if (stop.expired()) break;
      const Pose2 g2{q.goal.x, q.goal.y, normalizeAngle(q.goal.yaw + k * kPi / 4)};
      const LatticePlanResult lat =
          planLattice(map, site.config_, q.start, g2, q.options, stop, q.ws);
      expansions += lat.stats.expansions;
      if (lat.status == PlanStatus::BudgetExhausted) r.status = PlanStatus::BudgetExhausted;
      if (!lat) continue;
      std::vector<PathAnchor> anchors = latticeAnchors(lat, map, site.config_, q.start, g2);
      anchors.push_back({q.goal, anchors.back().gear, std::numeric_limits<double>::infinity()});
      if (site.planCurves(anchors, site.traj_config_.curve_cost_slack_m.value_or(map.blockLength()),
                          site.arrivalGears(), site.finalStraight(map), r, stop)) {
        r.status = PlanStatus::Ok;
        r.strategy = PlanStrategy::RotatedHeading;
        r.stats.lattice_cost = lat.stats.cost;
        r.stats.expansions = expansions;
        r.stats.repairs = 1;
        r.message = curveMessage(r) + " (lattice to the target position at " +
                    fmt(rad2deg(g2.yaw), 0) + " deg; with the target heading it gave " +
                    toString(f.failure.status) + ")";
        return r;
      }
    }
    r.stats.expansions = expansions;
    return r;
  }
};

void Planner::buildStrategies() {
  strategies_.assign(static_cast<std::size_t>(PlanStrategy::RotatedHeading) + 1, nullptr);
  const auto put = [this](PlanStrategy k, std::shared_ptr<const Strategy> s) {
    strategies_[static_cast<std::size_t>(k)] = std::move(s);
  };
  put(PlanStrategy::Lattice, std::make_shared<const LatticeStrategy>());
  put(PlanStrategy::HybridSearch,
      std::make_shared<const HybridSearchStrategy>(traj_config_.hybrid));
  put(PlanStrategy::FinerBlocks, std::make_shared<const BlockMapStrategy>(true));
  put(PlanStrategy::CoarserBlocks, std::make_shared<const BlockMapStrategy>(false));
  put(PlanStrategy::AnalyticShot, std::make_shared<const AnalyticShotStrategy>());
  put(PlanStrategy::RotatedHeading, std::make_shared<const RotatedHeadingStrategy>());
  list_ = runnable(config_.strategies);
}

const Planner::Strategy& Planner::strategy(PlanStrategy kind) const {
  const auto i = static_cast<std::size_t>(kind);
  if (i >= strategies_.size() || !strategies_[i])
    throw std::invalid_argument(std::string("Planner: not a listable strategy: ") + toString(kind));
  return *strategies_[i];
}

std::vector<PlanStrategy> Planner::runnable(const std::vector<PlanStrategy>& list) const {
  std::vector<PlanStrategy> out;
  for (PlanStrategy k : list) {
    const bool curves = k == PlanStrategy::HybridSearch || k == PlanStrategy::FinerBlocks ||
                        k == PlanStrategy::AnalyticShot || k == PlanStrategy::RotatedHeading;
    if (curves && !traj_config_.curve_shortcut) continue;
    if (k == PlanStrategy::HybridSearch && !traj_config_.hybrid_fallback) continue;
    out.push_back(k);
  }
  return out;
}

PlanResult Planner::plan(const Pose2& start, const Pose2& goal, const QueryOptions& options) const {
  std::unique_ptr<LatticeWorkspace> ws = workspaces_->take();
  PlanResult r = plan(start, goal, options, *ws);
  workspaces_->give(std::move(ws));
  return r;
}

PlanResult Planner::plan(const Pose2& start, const Pose2& goal, const QueryOptions& options,
                         LatticeWorkspace& workspace) const {
  Problem q{start, goal, options, Clock::now(), workspace};
  const StopCondition stop(
      q.t0 + std::chrono::duration_cast<Clock::duration>(
                 std::chrono::duration<double>(std::max(config_.time_budget_s, 0.0))),
      options.cancel);
  if (std::optional<PlanResult> ends = checkEnds(start, goal)) {
    ends->stats.planning_time_ms = q.elapsedMs();
    return std::move(*ends);
  }
  if (!config_error_.empty()) {
    PlanResult r;
    r.status = PlanStatus::InvalidInput;
    r.reason = PlanReason::InvalidConfig;
    r.message = config_error_;
    r.stats.planning_time_ms = q.elapsedMs();
    return r;
  }
  // No strategy starts without a minimum of time.
  constexpr double kMinStrategyTimeS = 1e-4;
  const std::vector<PlanStrategy> listed =
      options.strategies.empty() ? std::vector<PlanStrategy>{} : runnable(options.strategies);
  const std::vector<PlanStrategy>& list = options.strategies.empty() ? list_ : listed;
  Findings f;
  std::size_t expansions = 0;
  int repairs = 0;
  bool expired = false, reach_checked = false;
  for (std::size_t si = 0; si < list.size(); ++si) {
    if (stop.leftS() < kMinStrategyTimeS) {
      expired = true;
      break;
    }
    const Strategy& s = strategy(list[si]);
    PlanResult r = s.applies(*this, f) ? s.run(*this, q, f, stop) : PlanResult{};
    expansions += r.stats.expansions;
    repairs += r.stats.repairs;
    f.out_of_budget = f.out_of_budget || r.status == PlanStatus::BudgetExhausted;
    if (!r) {
      // The first failure: before any slower strategy, the 2-D proof that none can succeed.
      if (!reach_checked && si + 1 < list.size()) {
        reach_checked = true;
        if (!space_->mayConnect(start, goal, requiredClearance())) {
          PlanResult u = unreachable(f, q.elapsedMs());
          u.stats.expansions = expansions;
          u.stats.repairs = repairs;
          return u;
        }
      }
      continue;
    }
    r.reason = PlanReason::None;
    r.stats.expansions = expansions;
    r.stats.repairs = repairs;
    r.stats.planning_time_ms = q.elapsedMs();
    return r;
  }
  PlanResult r = failure(f, expired || stop.expired(), q.elapsedMs());
  r.stats.expansions = expansions;
  r.stats.repairs = repairs;
  return r;
}

PlanResult Planner::unreachable(const Findings&, double elapsed_ms) const {
  PlanResult r;
  r.status = PlanStatus::NoPath;
  r.reason = PlanReason::Unreachable;
  r.strategy = PlanStrategy::None;
  r.message =
      "no path: the machine's footprint cannot pass between the start and the target (2-D "
      "reachability)";
  r.stats.planning_time_ms = elapsed_ms;
  return r;
}

PlanResult Planner::failure(Findings& f, bool expired, double elapsed_ms) const {
  PlanResult r = std::move(f.failure);
  if (r.status != PlanStatus::InvalidInput) {
    // One status for what the strategies together found, and a message that leads with it.
    std::string details = r.message.empty() ? std::string() : "lattice: " + r.message;
    details += details.empty() && f.notes.size() > 2 ? f.notes.substr(2) : f.notes;
    const bool grown_end =
        r.status == PlanStatus::StartOccupied || r.status == PlanStatus::GoalOccupied;
    std::string lead;
    if (expired) {
      r.status = PlanStatus::BudgetExhausted;
      r.reason = PlanReason::Deadline;
      char budget[32];
      std::snprintf(budget, sizeof budget, "%g", config_.time_budget_s);
      lead = std::string("the query's time budget of ") + budget +
             " s ran out before a plan was found";
      if (details.empty()) details = "no strategy had time to run";
    } else if (f.out_of_budget || r.status == PlanStatus::BudgetExhausted) {
      r.status = PlanStatus::BudgetExhausted;
      r.reason = PlanReason::Budget;
      lead = "a search ran out of its budget before a plan was found";
    } else if (f.found_path) {
      r.status = PlanStatus::Infeasible;
      r.reason = PlanReason::NoDrivableTrajectory;
      lead =
          "no drivable trajectory: paths were found, but none keeps the clearance and the "
          "steering limit";
    } else if (grown_end) {
      r.reason = defaultReason(r.status);
      lead = std::string("the ") + (r.status == PlanStatus::StartOccupied ? "start" : "target") +
             " lies in the grown obstacles and no other strategy found a plan";
    } else {
      r.status = PlanStatus::NoPath;
      r.reason = PlanReason::Unreachable;
      lead = "no path: no strategy found a path";
    }
    r.message = lead + (details.empty() ? "" : " (" + details + ")");
  } else {
    r.reason = defaultReason(r.status);
  }
  r.strategy = PlanStrategy::None;
  r.trajectory = Trajectory();
  r.stats.planning_time_ms = elapsed_ms;
  return r;
}

}  // namespace sitenav
