// Planner::plan and its strategies (docs/PLANNING.md, "The strategies and the deadline"): each
// strategy is an object built once with the planner from its part of the configuration; it
// says whether it applies to what the strategies before it found out (typed findings, not
// their statuses) and runs on the problem with the query's one stop condition.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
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
  bool share_expired = false;  ///< some strategy was stopped by its share of the deadline
  bool found_path = false;     ///< some strategy found a path whose trajectory failed the check
  std::string notes;           ///< why fallbacks failed, for the message
  bool lattice_ran = false;    ///< the lattice strategy has run (its failure is in `failure`)

  // About the query itself, before any search (Planner::survey): cheap facts that decide which
  // search runs first.
  struct End {
    double clearance_m = 0.0;  ///< [m] the footprint's clearance at the exact pose (capped)
    bool block_free = true;    ///< its block is free in the site's block map (the lattice's)
    bool grown_free = true;    ///< its cell is free in the grown map
  };
  End start_end, goal_end;
  /// The map is fine against the machine: a block (0.8 R_min) spans kFineBlockCells cells or
  /// more, so an occupied block may hide much of the room the footprint has.
  bool fine_cells = false;
  /// An end the lattice cannot represent well: its cell is in the grown obstacles (the lattice
  /// refuses it), or, on a map fine against the machine, its block is occupied (the sector
  /// rule, Fig. 4) or its footprint keeps less than half a block (a slot).
  bool tight_end = false;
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
// No strategy starts without a minimum of time [s].
constexpr double kMinStrategyTimeS = 1e-4;
// A block of this many cells or more: the map is fine against the machine (Findings).
constexpr int kFineBlockCells = 8;
// The direct curve's share of the query's deadline (it takes well under a millisecond).
constexpr double kDirectCurveShare = 0.02;
// The direct curve is accepted when its length is within this factor of the obstacle-free
// shortest path's (docs/PLANNING.md, "The cheapest proof first").
constexpr double kDirectLengthFactor = 1.05;

// [ms] since `t`.
double msSince(StopCondition::Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(StopCondition::Clock::now() - t).count();
}

// The stop condition of a strategy given `share_s` of what `stop` has left: its own deadline,
// never later than the query's, and the caller's cancel.
StopCondition shareOf(const StopCondition& stop, double share_s,
                      const std::function<bool()>& cancel) {
  const auto own =
      StopCondition::Clock::now() + std::chrono::duration_cast<StopCondition::Clock::duration>(
                                        std::chrono::duration<double>(std::max(share_s, 0.0)));
  return StopCondition(std::min(own, stop.deadline()), cancel);
}

// A strategy's weight in the shares of the deadline: the first search (the one the findings
// make most likely to succeed) and the hybrid search (the most general) weigh more; the block
// maps and the rotated headings are repeats of the lattice, the shot at any cost is one curve.
double shareWeight(PlanStrategy k, bool first) {
  const double w = k == PlanStrategy::HybridSearch   ? 4.0
                   : k == PlanStrategy::Lattice      ? 2.0
                   : k == PlanStrategy::AnalyticShot ? 0.25
                                                     : 1.0;
  return first ? 2.0 * w : w;
}

// "<lead>the lattice gave <status>" once the lattice has run; empty before.
std::string latticeGave(const auto& f, const char* lead) {
  return f.lattice_ran ? lead + std::string("the lattice gave ") + toString(f.failure.status)
                       : std::string();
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
    f.lattice_ran = true;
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
                  " expansions" + latticeGave(f, "; ") + ")";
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
                        std::numeric_limits<double>::infinity(), site.arrivalGears(q.options),
                        site.finalStraight(site.space_->map()), r, stop)) {
      r.status = PlanStatus::Ok;
      r.strategy = PlanStrategy::AnalyticShot;
      r.message = curveMessage(r) + latticeGave(f, " (") + (f.lattice_ran ? ")" : "");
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
                          site.arrivalGears(q.options), site.finalStraight(map), r, stop)) {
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
  std::pair<double, double> clearance{0.0, 0.0};
  if (std::optional<PlanResult> ends = checkEnds(start, goal, &clearance)) {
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
  const std::vector<PlanStrategy> listed =
      options.strategies.empty() ? std::vector<PlanStrategy>{} : runnable(options.strategies);
  const std::vector<PlanStrategy>& allowed = options.strategies.empty() ? list_ : listed;
  Findings f = survey(q, clearance.first, clearance.second);
  std::vector<StrategyAttempt> attempts;
  // The cheapest complete proof first: one verified curve from the start to the target.
  if (std::find(allowed.begin(), allowed.end(), PlanStrategy::AnalyticShot) != allowed.end() &&
      curvesMayHelp(traj_config_, f) && stop.leftS() >= kMinStrategyTimeS) {
    const double share = std::min(stop.leftS(), kDirectCurveShare * config_.time_budget_s);
    const StopCondition own = shareOf(stop, share, options.cancel);
    const auto t = Clock::now();
    PlanResult r = directCurve(q, own);
    attempts.push_back({PlanStrategy::AnalyticShot, r.status, msSince(t), 1e3 * share});
    if (r) {
      r.attempts = std::move(attempts);
      r.stats.planning_time_ms = q.elapsedMs();
      return r;
    }
  }
  PlanResult r = runStrategies(order(allowed, f), q, f, stop, attempts);
  r.attempts = std::move(attempts);
  return r;
}

Planner::Findings Planner::survey(const Problem& q, double start_clearance,
                                  double goal_clearance) const {
  Findings f;
  const PlanningMap& map = space_->map();
  const auto end = [&](const Pose2& p, double c) {
    Findings::End e;
    e.clearance_m = c;
    e.block_free = !map.blocks().occupied(map.blocks().worldToCell(p.position()));
    e.grown_free = !map.grown().occupied(map.grown().worldToCell(p.position()));
    return e;
  };
  f.start_end = end(q.start, start_clearance);
  f.goal_end = end(q.goal, goal_clearance);
  // Tight for the lattice: an end in the grown obstacles; on a map fine against the machine (a
  // block of kFineBlockCells cells or more), an end whose block is occupied or whose footprint
  // keeps less than half a block.
  const auto tight = [&](const Findings::End& e) {
    return !e.block_free || e.clearance_m < requiredClearance() + 0.5 * map.blockLength();
  };
  f.fine_cells = map.blockSize() >= kFineBlockCells;
  f.tight_end = !f.start_end.grown_free || !f.goal_end.grown_free ||
                (f.fine_cells && (tight(f.start_end) || tight(f.goal_end)));
  return f;
}

std::vector<PlanStrategy> Planner::order(const std::vector<PlanStrategy>& list,
                                         const Findings& f) const {
  // The first search: the hybrid search where an end is tight (the lattice's blocks cannot
  // hold the manoeuvre), else the lattice; the others follow in the configured order.
  const PlanStrategy first = f.tight_end ? PlanStrategy::HybridSearch : PlanStrategy::Lattice;
  std::vector<PlanStrategy> out;
  if (std::find(list.begin(), list.end(), first) != list.end()) out.push_back(first);
  for (PlanStrategy k : list)
    if (k != first) out.push_back(k);
  return out;
}

PlanResult Planner::directCurve(const Problem& q, const StopCondition& stop) const {
  // Lower bounds over every path the planner could return (radius R_min / curvature_margin,
  // the planner's aim): its length is at least the obstacle-free shortest (Reeds-Shepp, or
  // forward Dubins without backward driving); its cost at least the cheapest of a forward
  // path, a backward one, and one with a gear change.
  const double radius =
      space_->checker().vehicle().minTurningRadius() / traj_config_.curvature_margin;
  const auto len = [](const std::optional<CurvePath>& c) {
    return c ? c->length() : std::numeric_limits<double>::infinity();
  };
  const double forward = len(shortestDubins(q.start, q.goal, radius, Gear::Forward));
  double shortest = forward, cost_bound = forward;
  if (config_.allow_backward) {
    shortest = len(shortestReedsShepp(q.start, q.goal, radius));
    cost_bound = std::min(
        {forward,
         config_.backward_factor * len(shortestDubins(q.start, q.goal, radius, Gear::Backward)),
         shortest + config_.gear_change_cost});
  }
  PlanResult r;
  r.status = PlanStatus::NoPath;
  const double slack = traj_config_.curve_cost_slack_m.value_or(space_->map().blockLength());
  const double straight = finalStraight(space_->map());
  // A sensible answer, not a loop round what blocks the short ones: at most the slack dearer
  // than any path can be; or a manoeuvre with a cusp about as short as any path can be and,
  // ranked as the planner ranks (the final straight counted at its worth), dearer than that by
  // at most one gear change (the bound cannot tell its cusp and backward leg from a path
  // without). Dearer candidates are not tried.
  const double worth = traj_config_.curve_final_straight_worth * straight;
  const double most = cost_bound + config_.gear_change_cost + worth;
  double rank = 0.0;
  if (!std::isfinite(shortest) || !planCurves({{q.start, 0, 0.0}, {q.goal, 0, most}}, slack,
                                              arrivalGears(q.options), straight, r, stop, &rank))
    return r;
  const double worth_taken = r.stats.path_cost - rank;  // 0 without the final straight
  if (r.stats.path_cost <= cost_bound + slack + 1e-9 ||
      (r.stats.direction_changes > 0 &&
       r.stats.length_m - worth_taken <= kDirectLengthFactor * shortest + 1e-9 &&
       rank <= cost_bound + config_.gear_change_cost + slack + 1e-9)) {
    r.status = PlanStatus::Ok;
    r.strategy = PlanStrategy::AnalyticShot;
    r.message = curveMessage(r) + " (the direct curve, before any search)";
    return r;
  }
  PlanResult none;
  none.status = PlanStatus::NoPath;
  return none;
}

PlanResult Planner::runStrategies(const std::vector<PlanStrategy>& list, const Problem& q,
                                  Findings& f, const StopCondition& stop,
                                  std::vector<StrategyAttempt>& attempts) const {
  std::size_t expansions = 0;
  int repairs = 0;
  bool expired = false, reach_checked = false;
  const auto counted = [&](PlanResult r) {
    r.stats.expansions = expansions;
    r.stats.repairs = repairs;
    r.stats.planning_time_ms = q.elapsedMs();
    return r;
  };
  for (std::size_t si = 0; si < list.size(); ++si) {
    if (stop.leftS() < kMinStrategyTimeS) {
      expired = true;
      break;
    }
    const Strategy& s = strategy(list[si]);
    if (!s.applies(*this, f)) continue;
    // Its share of what is left (docs/PLANNING.md): a failure costs no more than that.
    double weights = 0.0;
    for (std::size_t k = si; k < list.size(); ++k)
      if (strategy(list[k]).applies(*this, f)) weights += shareWeight(list[k], k == 0);
    const double share = stop.leftS() * shareWeight(list[si], si == 0) / weights;
    const StopCondition own = shareOf(stop, share, q.options.cancel);
    const auto t = Clock::now();
    PlanResult r = s.run(*this, q, f, own);
    attempts.push_back({list[si], r.status, msSince(t), 1e3 * share});
    expansions += r.stats.expansions;
    repairs += r.stats.repairs;
    const bool share_ran_out = !r && own.expired() && !stop.expired();
    f.share_expired = f.share_expired || share_ran_out;
    if (share_ran_out)
      f.notes += std::string("; ") + toString(list[si]) +
                 " stopped at its share of the deadline (" + fmt(1e3 * share, 1) + " ms)";
    f.out_of_budget =
        f.out_of_budget || (r.status == PlanStatus::BudgetExhausted && !share_ran_out);
    if (r) {
      r.reason = PlanReason::None;
      return counted(std::move(r));
    }
    // The first failure: before any slower strategy, the 2-D proof that none can succeed.
    if (!reach_checked && si + 1 < list.size()) {
      reach_checked = true;
      if (!space_->mayConnect(q.start, q.goal, requiredClearance()))
        return counted(unreachable(f, q.elapsedMs()));
    }
  }
  return counted(failure(f, expired || stop.expired() || f.share_expired, q.elapsedMs()));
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
