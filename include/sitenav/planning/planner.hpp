#pragma once
/// \file The full planning pipeline (paper section II + issue 4): lattice A*, drivable B-spline
/// trajectories per gear segment, verification against the original map and the steering limit,
/// and repair when a check fails. No `ok` plan violates either check.
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/planning/configuration_space.hpp"
#include "sitenav/planning/curve_shortcut.hpp"
#include "sitenav/planning/hybrid_search.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/plan_status.hpp"
#include "sitenav/planning/planner_config.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/reapproach.hpp"
#include "sitenav/planning/stop_condition.hpp"
#include "sitenav/trajectory/drivable_segment.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// How the planner makes a lattice path drivable and what it requires (defaults in one place):
/// the spline settings of the trajectory stage (SplineConfig) and the planner's own.
struct TrajectoryConfig : SplineConfig {
  TrajectoryConfig() =
      default;  // not an aggregate: `{}` is the default construction (GCC 12 warns otherwise)
  int max_replans = 4;  ///< repair re-plans with conflicting blocks blocked
  /// Fallback block sizes tried when no trajectory on the site's block map passes: the site's
  /// block size plus each of these (coarser blocks = gentler 45-degree turns), prepared once.
  std::vector<int> fallback_block_increments = {1, 2};

  /// Finer fallback block maps (block size / each divisor), tried first after `no_path` or
  /// `infeasible` when curve_shortcut is on: they pass gaps the site's blocks close.
  std::vector<int> fallback_block_divisors = {2};
  /// Beyond the paper (planning/curve_shortcut.hpp): join lattice poses far apart by Dubins /
  /// Reeds-Shepp curves (the first attempt from the start is the analytic shot to the exact
  /// goal), drivable by construction; the paper's spline of the lattice waypoints and its
  /// repairs are the fallback. Also tried alone when the lattice finds nothing.
  bool curve_shortcut = true;
  /// Turning radii of the curves as multiples of the machine's minimum radius, tried in order;
  /// each must be >= 1 / curvature_margin so the spline through the curve keeps the margin.
  /// Tight radii first (shorter paths); the speed profile slows the machine where a curvature
  /// step needs steering time (ControllerConfig::steering_rate_share), so they track well.
  std::vector<double> curve_radius_factors = {1.1, 1.3, 1.7};
  double curve_waypoint_spacing_m =
      1.0;  ///< [m] spline waypoints along the curves (at most R_min / 4)
  /// true: the splines take the curves' own tangents at the waypoints (close to the arcs);
  /// false: eqs. 1-9 on the waypoints (curvature steps spread over the spans).
  bool curve_exact_tangents = true;
  /// [m] a curve may cost this much more than the lattice path it replaces (the exact start and
  /// goal lie up to half a block off the lattice). Default (nullopt): one block length.
  std::optional<double> curve_cost_slack_m;
  /// [m] the curves end this far before the target and a straight drive in the arrival gear
  /// finishes (the paper's alternate goal, Fig. 5: the machine arrives settled on its heading).
  /// Default (nullopt): two block lengths (the lattice's approach distance). Without room for it
  /// the curves end at the target.
  std::optional<double> curve_final_straight_m;
  /// The final straight is worth this fraction of its length [0, 1]: a plan without it is
  /// preferred only when it is cheaper by more. 1 (default) keeps it wherever it costs less than
  /// its own length (arrival precision first: the Fig. 14 move without it arrives 0.26 m / 1.3
  /// degrees off instead of 0.015 m); 0 = the cheapest plan whatever the arrival.
  double curve_final_straight_worth = 1.0;
  /// [m] extra clearance demanded of the curves (the spline through them deviates slightly).
  double curve_clearance_margin_m = 0.05;
  /// Beyond the paper (planning/hybrid_search.hpp): when neither the lattice nor the analytic
  /// shot gives a drivable plan, a hybrid A* search over curve primitives (radius: the first
  /// curve_radius_factors entry), then the curve shortcut over its poses. Needs curve_shortcut.
  bool hybrid_fallback = true;
  HybridSearchConfig hybrid;  ///< its tunables (cell size, headings, step, budgets)
};

/// Writes the machine's safety margin (VehicleParams::safety_margin_m) into both configs: the
/// region growing margin and the trajectory's required clearance. Not needed to get them: an
/// unset margin (the default) is the machine's wherever a vehicle is given (PlanningMap,
/// Planner); this only spells it out, before a planner config that may override either.
inline void applyVehicleMargins(const VehicleParams& vehicle, PlannerConfig& config,
                                TrajectoryConfig& trajectory) {
  config.safety_margin = vehicle.safety_margin_m;
  trajectory.required_clearance_m = vehicle.safety_margin_m;
}

/// Figures of one planning query (docs/FORMATS.md plan.json "stats").
struct PlanStats {
  double planning_time_ms = 0.0;   ///< [ms] everything: search, trajectory, verification, repair
  std::size_t expansions = 0;      ///< lattice expansions over every (re-)plan
  double length_m = 0.0;           ///< [m] trajectory length
  int direction_changes = 0;       ///< gear changes (segments - 1)
  double max_abs_curvature = 0.0;  ///< [1/m] of the verified trajectory
  double min_clearance_m = 0.0;    ///< [m] footprint vs original map (<= 0: contact)
  bool trivial = false;            ///< Fig. 6 straight shortcut
  int repairs = 0;                 ///< re-plans needed (conflicting blocks blocked, trivial off)
  int smoothed_segments = 0;       ///< segments whose spline needed smoothing beyond the paper's
  int local_repairs = 0;           ///< local reweightings of the smoothing over all segments
  double lattice_cost = 0.0;       ///< [m] lattice cost of the final search
  int block_size_cells = 0;        ///< block size of the lattice that gave the plan
  int curves = 0;                  ///< Dubins / Reeds-Shepp curves of the trajectory (0: spline of
                                   ///< the lattice waypoints, the paper's method)
  bool analytic_shot = false;      ///< one curve from the start to the exact goal
  bool hybrid_search = false;      ///< the plan came from the hybrid search fallback
  /// [m] cost of the returned path in the lattice's cost model: length x (1 | backward_factor)
  /// + gear_change_cost per change (+ turn_cost per 45-degree step for lattice splines).
  double path_cost = 0.0;
};

/// One strategy run of a query (Planner::plan): what it was, how it ended, the time it took and
/// the share of the deadline it was given (docs/PLANNING.md, "The strategies and the deadline").
struct StrategyAttempt {
  PlanStrategy strategy = PlanStrategy::None;
  PlanStatus status = PlanStatus::NoPath;
  double time_ms = 0.0;   ///< [ms] wall time of the run
  double share_ms = 0.0;  ///< [ms] the share of the query's deadline it was given
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  PlanReason reason = PlanReason::None;        ///< why it failed (None when ok)
  PlanStrategy strategy = PlanStrategy::None;  ///< what produced it (None when it failed)
  std::string message;
  std::vector<PathSegment> segments;  ///< the lattice path (post-processed poses)
  Trajectory trajectory;              ///< verified B-spline per segment (empty unless ok)
  PlanStats stats;
  TrajectoryCheck check;             ///< verification of `trajectory` (or of the last attempt)
  std::vector<Cell> blocked_blocks;  ///< blocks added by repair (block-map cells)
  /// Every strategy that ran, in order (the direct curve first when it ran); empty when the
  /// query was decided before any strategy (checkEnds, an invalid configuration).
  std::vector<StrategyAttempt> attempts;
  explicit operator bool() const { return status == PlanStatus::Ok; }
};

/// Plans on one prepared site; any number of threads may call plan() at once.
class Planner {
 public:
  /// The planner of `vehicle` on `map`, prepared once (region growing and block maps,
  /// PlanningMap): the one way to build a planner from a map, a machine and, optionally, a
  /// planner settings file's configs (io: loadPlannerSettingsFile). The margins a config leaves
  /// unset (safety_margin, required_clearance_m; the defaults) are the machine's
  /// safety_margin_m, as in `sitenav plan`. \throws std::invalid_argument for an empty map or
  /// settings the site preparation refuses.
  Planner(GridMap map, const VehicleParams& vehicle, const PlannerConfig& config = {},
          TrajectoryConfig trajectory = {});
  /// A planner on a site prepared by the caller (e.g. shared by several planners): the search
  /// settings `config`, the trajectory settings `trajectory` (an unset required_clearance_m is
  /// the map's vehicle's safety_margin_m). `checker`: the verification checker of
  /// map->original() (e.g. one with a finite field cap, for withChanges); null: one is built.
  /// `axle`: the axle cells of that map (another planner's space().axleCellsPtr()); null: built.
  /// \throws std::invalid_argument for a null map, a checker or axle cells of another size.
  explicit Planner(std::shared_ptr<const PlanningMap> map, SearchConfig config = {},
                   TrajectoryConfig trajectory = {},
                   std::shared_ptr<const FootprintChecker> checker = nullptr,
                   std::shared_ptr<const AxleCells> axle = nullptr);

  /// The planner of the same site after its original map changed inside `changed` (cells):
  /// the block maps (this planner's and its fallbacks') and the checker are redone only as far
  /// as the change reaches (docs/NAVIGATION.md, "Incremental re-preparation"). It plans as a
  /// planner built from scratch on `original` would (with a checker of the same field cap).
  /// `checker`, `axle`: the checker and the axle cells of `original`, already updated (planners
  /// that share them; null: this planner's are updated). \throws std::invalid_argument for a
  /// map of another size or frame.
  Planner withChanges(const GridMap& original, const CellRect& changed,
                      std::shared_ptr<const FootprintChecker> checker = nullptr,
                      std::shared_ptr<const AxleCells> axle = nullptr) const;

  /// Never throws on ordinary failure: the status says what happened. The lattice's working
  /// memory comes from the planner's own workspaces (one per concurrent call).
  PlanResult plan(const Pose2& start, const Pose2& goal, const QueryOptions& options = {}) const;
  /// The same with the caller's workspace (e.g. one per worker thread of a batch).
  PlanResult plan(const Pose2& start, const Pose2& goal, const QueryOptions& options,
                  LatticeWorkspace& workspace) const;

  /// The prepared site: grown and block maps, fallback block maps, checker, axle cells,
  /// reachability proof.
  const ConfigurationSpace& space() const { return *space_; }
  const PlanningMap& map() const { return space_->map(); }
  const std::shared_ptr<const PlanningMap>& mapPtr() const { return space_->mapPtr(); }
  const SearchConfig& config() const { return config_; }
  const TrajectoryConfig& trajectoryConfig() const { return traj_config_; }
  /// [m] the clearance every ok plan keeps (trajectoryConfig().required_clearance_m, resolved).
  double requiredClearance() const { return *traj_config_.required_clearance_m; }
  const FootprintChecker& checker() const { return space_->checker(); }
  const std::shared_ptr<const FootprintChecker>& checkerPtr() const { return space_->checkerPtr(); }
  /// The full check of a trajectory, proven between its poses: contacts = poses within the
  /// required clearance (or within it plus fineMargin(), the inter-pose margin of a
  /// kFineSpacing re-check, where the poses at check_spacing_m leave less than their margin).
  TrajectoryCheck verify(const Trajectory& traj) const;
  // [m] verify's finest step (where the 0.1 m poses cannot prove a trajectory clear) and the
  // clearance beyond the requirement it needs at every pose, the end poses included.
  static constexpr double kFineSpacing = 0.002;
  double fineMargin() const;
  /// A re-approach to the target (planning/reapproach.hpp), verified on this planner's site.
  std::optional<Reapproach> planReapproach(const ReapproachRequest& request) const {
    return sitenav::planReapproach(request, space_->checker());
  }

 private:
  using Clock = std::chrono::steady_clock;
  // The strategies (planner_strategies.cpp): each an object built once with the planner from
  // its part of the configuration, with applies(findings) and run(problem, findings, stop).
  struct Problem;   // one query whose ends passed checkEnds
  struct Findings;  // typed facts the strategies before found out
  class Strategy;
  class LatticeStrategy;
  class HybridSearchStrategy;
  class BlockMapStrategy;
  class AnalyticShotStrategy;
  class RotatedHeadingStrategy;
  /// The strategy object of `kind` (one of the six listable kinds).
  const Strategy& strategy(PlanStrategy kind) const;
  /// `list` less the strategies the trajectory settings leave out (curve_shortcut false: the
  /// curve strategies; hybrid_fallback false: hybrid_search): the list alone decides what runs.
  std::vector<PlanStrategy> runnable(const std::vector<PlanStrategy>& list) const;
  /// The typed findings about the query before any search (ends, cell size against the
  /// machine), from the end clearances checkEnds measured.
  Findings survey(const Problem& q, double start_clearance, double goal_clearance) const;
  /// The allowed strategies `list` (the direct curve left out: it runs first) in the order the
  /// findings make most likely to succeed.
  std::vector<PlanStrategy> order(const std::vector<PlanStrategy>& list, const Findings& f) const;
  /// The direct curve start -> goal when it is a sensible answer (docs/PLANNING.md, "The
  /// cheapest proof first"): a verified plan, or a failed result.
  PlanResult directCurve(const Problem& q, const StopCondition& stop) const;
  /// Runs the strategies of `list` in order, each within its share of what is left.
  PlanResult runStrategies(const std::vector<PlanStrategy>& list, const Problem& q, Findings& f,
                           const StopCondition& stop, std::vector<StrategyAttempt>& attempts) const;
  PlanResult unreachable(const Findings& f, double elapsed_ms) const;
  /// The failure of a query no strategy solved, one status for what they found together:
  /// budget_exhausted when the deadline (`expired`) ended the pipeline or a search stopped on
  /// its budget; infeasible when some strategy found a path whose trajectory failed the check
  /// (Findings::found_path); the lattice's start / goal_occupied (grown ends); else no_path.
  PlanResult failure(Findings& f, bool expired, double elapsed_ms) const;
  void buildStrategies();  // strategies_ and list_, once per planner
  std::vector<Gear> arrivalGears() const;
  /// The arrival gears a query allows: its forced arrival, or arrivalGears().
  std::vector<Gear> arrivalGears(const QueryOptions& options) const;
  PlanResult planOn(const PlanningMap& map, const Pose2& start, const Pose2& goal,
                    const QueryOptions& options, const StopCondition& stop,
                    LatticeWorkspace& ws) const;
  // The pieces of planOn's paper path: splines per gear segment, their junction headings, the
  // conflicts of a failed check and the repair's blocked blocks.
  bool splineSegments(const LatticePlanResult& lat, const PlanningMap& pmap, PlanResult& res,
                      std::vector<PathSegment>& in, std::vector<TrajectorySegment>& segs,
                      std::vector<Cell>& conflicts, std::string& last_failure) const;
  TrajectorySegment junctionSegment(std::vector<PathSegment>& in, std::size_t si,
                                    TrajectoryCheck& check, double& smoothing,
                                    int& local_repairs) const;
  void setTrajectory(PlanResult& res, std::vector<PathSegment> segments, Trajectory traj) const;
  static void addConflicts(const TrajectoryCheck& c, const PlanningMap& pmap,
                           std::vector<Cell>& out);
  static std::string failureText(std::size_t si, const TrajectoryCheck& c);
  static std::size_t blockConflicts(const std::vector<Cell>& conflicts, const Cell& start_block,
                                    const Cell& goal_block, const PlanningMap& pmap,
                                    QueryOptions& q, PlanResult& res);
  /// The checks of the end poses before any search: finite and on the map, their cells free in
  /// the original map, their footprints with the required clearance; and a start equal to the
  /// target (a zero-length plan). A result when the query is decided by them.
  /// `clearance`: the footprint clearances measured at the start and the target (capped at the
  /// requirement + 1 m), when the ends pass.
  std::optional<PlanResult> checkEnds(const Pose2& start, const Pose2& goal,
                                      std::pair<double, double>* clearance = nullptr) const;
  /// Curves through `anchors` (curve_shortcut.hpp), verified; fills `res` and returns true when
  /// an attempt passes the full check.
  /// `arrivals`: the arrival gears to try (the cheapest passing one wins); the curves end
  /// `final_straight_m` before the target, a straight drive in the arrival gear finishes.
  /// `rank` (optional): the plan's cost less the final straight's worth when it has one.
  bool planCurves(const std::vector<PathAnchor>& anchors, double slack,
                  const std::vector<Gear>& arrivals, double final_straight_m, PlanResult& res,
                  const StopCondition& stop, double* rank = nullptr) const;
  struct CurveCandidate {
    double rank;  // cost, less the straight's worth when the plan ends with the final straight
    double cost;
    bool shot;
    std::vector<CurvePath> curves;
  };
  std::vector<CurveCandidate> curveCandidates(const std::vector<PathAnchor>& anchors, double slack,
                                              const std::vector<Gear>& arrivals,
                                              double final_straight_m,
                                              const CurveRules& rules) const;
  double finalStraight(const PlanningMap& map) const;
  /// [m] curve_waypoint_spacing_m, at most a quarter of the machine's minimum turning radius.
  double curveWaypointSpacing() const;
  /// The curve rules of this planner at radius_factor x R_min.
  CurveRules curveRules(double radius_factor) const;

  std::shared_ptr<const ConfigurationSpace> space_;  // the prepared site, shared by copies
  SearchConfig config_;
  TrajectoryConfig traj_config_;
  /// Why the trajectory settings are invalid (validated once, here); empty when they are valid.
  std::string config_error_;
  std::vector<PlanStrategy> list_;                           ///< runnable(config_.strategies)
  std::vector<std::shared_ptr<const Strategy>> strategies_;  ///< by kind, shared by copies
  class WorkspacePool;  // the lattice workspaces of concurrent plan() calls (planner.cpp)
  std::shared_ptr<WorkspacePool> workspaces_;  ///< shared by copies (withChanges)
};

}  // namespace sitenav
