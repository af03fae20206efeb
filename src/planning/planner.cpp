#include "sitenav/planning/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "planner_internal.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {
namespace detail {

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

std::string curveMessage(const PlanResult& r) {
  std::string m = r.stats.analytic_shot ? "analytic shot, " : "lattice shortcut by ";
  m += std::to_string(r.stats.curves) + " curve(s), " +
       std::to_string(r.trajectory.segments().size()) + " segment(s), " + fmt(r.stats.length_m, 1) +
       " m, min clearance " + fmt(r.stats.min_clearance_m) + " m";
  if (r.stats.repairs) m += ", " + std::to_string(r.stats.repairs) + " repair(s)";
  return m;
}

}  // namespace detail
namespace {
using detail::curveMessage;
using detail::fmt;

bool curveConfigValid(const TrajectoryConfig& tc);

// A length for messages: three decimals, or %g where that would print hundreds of digits.
std::string metres(double v, int prec = 3) {
  if (std::abs(v) < 1e6) return fmt(v, prec);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string place(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }
std::string place(const Pose2& p) { return place(p.position()); }

// Where the footprint at `p` comes nearest to, or goes deepest into, an obstacle: the centre of
// that obstacle cell (one outside the map when `outside`), searched `reach` [m] around it.
struct ObstaclePlace {
  Vec2 at = Vec2::Zero();
  bool outside = false;
};
ObstaclePlace nearestObstacle(const FootprintChecker& checker, const Pose2& p, double reach) {
  const GridMap& m = checker.map();
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec2& c : checker.vehicle().footprint(p)) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const Vec2 pad = Vec2::Constant(std::min(reach, 1e3) + m.resolution());
  const Cell a = m.worldToCell(lo - pad), b = m.worldToCell(hi + pad);  // clamped to [-1, n]
  const AxlePose axle = AxlePose::of(p);
  ObstaclePlace out;
  double best = std::numeric_limits<double>::infinity();
  for (int j = a.j; j <= b.j; ++j)
    for (int i = a.i; i <= b.i; ++i) {
      if (!m.occupied(i, j)) continue;  // outside the map counts as occupied
      const double d = checker.squareDistance(axle, m.cellCenter(i, j));
      if (d < best) best = d, out = {m.cellCenter(i, j), !m.inside(i, j)};
    }
  return out;
}

// An end pose's footprint that keeps only `c` [m] (negative: an overlap), at `at`.
std::string footprintText(const char* name, double c, const ObstaclePlace& at) {
  const std::string what = at.outside ? "the map's edge" : "an obstacle";
  std::string s = std::string("the ") + name + " footprint ";
  if (c < -5e-4)
    s += "overlaps " + what + " by " + metres(-c) + " m at " + place(at.at);
  else if (c <= 5e-4)
    s += "touches " + what + " at " + place(at.at);
  else
    s += "is only " + metres(c, 4) + " m from " + what + " at " + place(at.at);
  return s;
}

std::string splineMessage(const PlanResult& r) {
  return std::to_string(r.trajectory.segments().size()) + " segment(s), " +
         fmt(r.stats.length_m, 1) + " m, min clearance " + fmt(r.stats.min_clearance_m) + " m" +
         (r.stats.repairs ? ", " + std::to_string(r.stats.repairs) + " repair(s)" : std::string());
}

bool trajectoryConfigValid(const TrajectoryConfig& tc) {
  return tc.curvature_margin > 0.0 && tc.curvature_margin <= 1.0 && tc.check_spacing_m > 0.0 &&
         tc.resample_spacing_m > 0.0 && tc.waypoint_spacing_m > 0.0 &&
         tc.required_clearance_m.value_or(0.0) >= 0.0 && tc.max_replans >= 0 &&
         tc.max_local_repairs.value_or(0) >= 0 && tc.reweight_factor > 1.0 && curveConfigValid(tc);
}

bool curveConfigValid(const TrajectoryConfig& tc) {
  for (double f : tc.curve_radius_factors)
    if (!(f >= 1.0 && std::isfinite(f))) return false;
  return tc.curve_waypoint_spacing_m > 0.0 && tc.curve_clearance_margin_m >= 0.0 &&
         tc.curve_final_straight_worth >= 0.0 && tc.curve_final_straight_worth <= 1.0 &&
         (!tc.curve_cost_slack_m || *tc.curve_cost_slack_m >= 0.0);
}

}  // namespace

Planner::Planner(GridMap map, const VehicleParams& vehicle, const PlannerConfig& config,
                 TrajectoryConfig trajectory)
    : Planner(std::make_shared<const PlanningMap>(std::move(map), vehicle, config), config,
              std::move(trajectory)) {}

Planner::Planner(std::shared_ptr<const PlanningMap> map, SearchConfig config,
                 TrajectoryConfig trajectory, std::shared_ptr<const FootprintChecker> checker,
                 std::shared_ptr<const AxleCells> axle)
    : config_(config), traj_config_(std::move(trajectory)) {
  // The spline repair's defaults depend on whether the curves come first (SplineConfig); the
  // required clearance, unset, is the machine's margin.
  traj_config_.resolveRepairDefaults(traj_config_.curve_shortcut);
  space_ = std::make_shared<const ConfigurationSpace>(
      std::move(map), traj_config_.fallback_block_divisors, traj_config_.fallback_block_increments,
      std::move(checker), std::move(axle));
  traj_config_.required_clearance_m = traj_config_.requiredClearance(space_->map().vehicle());
  if (!trajectoryConfigValid(traj_config_)) config_error_ = "invalid trajectory configuration";
  buildStrategies();
  workspaces_ = std::make_shared<WorkspacePool>();
  workspaces_->prepared(space_->map());  // the first query pays no allocation
}

Planner Planner::withChanges(const GridMap& original, const CellRect& changed,
                             std::shared_ptr<const FootprintChecker> checker,
                             std::shared_ptr<const AxleCells> axle) const {
  Planner out = *this;  // the configs and the strategies
  out.space_ = std::make_shared<const ConfigurationSpace>(
      space_->withChanges(original, changed, std::move(checker), std::move(axle)));
  return out;  // the workspaces are shared: the maps keep their sizes
}

// The curve chains through `anchors` at one radius (rules.radius), each ending in an arrival
// gear of `arrivals`, with and without the final straight, within the anchors' cost + slack.
std::vector<Planner::CurveCandidate> Planner::curveCandidates(
    const std::vector<PathAnchor>& anchors, double slack, const std::vector<Gear>& arrivals,
    double final_straight_m, const CurveRules& rules) const {
  const TrajectoryConfig& tc = traj_config_;
  const Pose2 goal = anchors.back().pose;
  std::vector<CurveCandidate> found;
  // The final straight is worth this much [m]: a plan without it is preferred only when it is
  // cheaper by more (in a tight parallel move the straight may double the path).
  const double worth = tc.curve_final_straight_worth * final_straight_m;
  // No path from the start to the goal can cost less than the obstacle-free shortest one.
  const std::optional<CurvePath> free_path =
      rules.allow_backward ? shortestReedsShepp(anchors.front().pose, goal, rules.radius)
                           : shortestDubins(anchors.front().pose, goal, rules.radius);
  const double lower_bound = free_path ? free_path->length() : 0.0;
  for (Gear arr : arrivals) {
    double with_straight = std::numeric_limits<double>::infinity();
    const std::vector<double> lengths = final_straight_m > 0.0
                                            ? std::vector<double>{final_straight_m, 0.0}
                                            : std::vector<double>{0.0};
    for (double len : lengths) {
      if (len <= 0.0 && with_straight - worth <= lower_bound) break;  // cannot be beaten
      std::vector<PathAnchor> a = anchors;
      CurvePath straight;
      if (len > 0.0) {
        a.back().pose.x -= sign(arr) * len * std::cos(goal.yaw);
        a.back().pose.y -= sign(arr) * len * std::sin(goal.yaw);
        straight.start = a.back().pose;
        straight.radius = rules.radius;
        straight.pieces = {{Steer::Straight, arr, len}};
        if (!curveIsClear(straight, space_->checker(), rules)) continue;
        // The straight's cost is part of the bound on the curves to it.
        a.back().cost -= curveCost(straight, 0, rules);
      }
      auto curves = shortcutAnchors(a, space_->checker(), rules, slack);
      if (!curves || (curves->empty() && len <= 0.0)) continue;
      const bool shot = curves->size() == 1;  // one curve from the start to the approach
      if (len > 0.0) curves->push_back(std::move(straight));
      const double cost = chainCost(*curves, rules);
      // A gear change onto the final straight is not in the bound of the curves to it.
      if (cost > anchors.back().cost + slack + 1e-9) continue;
      found.push_back({len > 0.0 ? cost - worth : cost, cost, shot, std::move(*curves)});
      if (len > 0.0) with_straight = cost;
    }
  }
  return found;
}

bool Planner::planCurves(const std::vector<PathAnchor>& anchors, double slack,
                         const std::vector<Gear>& arrivals, double final_straight_m,
                         PlanResult& res, const StopCondition& stop, double* rank_out) const {
  const TrajectoryConfig& tc = traj_config_;
  if (anchors.size() < 2) return false;
  CurveRules rules = curveRules(1.0);  // the radius is set per factor below
  const double aim_curvature = tc.curvature_margin * space_->checker().vehicle().maxCurvature();
  for (double f : tc.curve_radius_factors) {
    if (stop.expired()) return false;
    rules.radius = f * space_->checker().vehicle().minTurningRadius();
    // Like the paper's alternate goal (Fig. 5): the curves end `final_straight_m` before the
    // target and a straight drive in the arrival gear finishes, so the machine arrives settled
    // on its heading. Without room for it, the curves go to the target itself.
    std::vector<CurveCandidate> found =
        curveCandidates(anchors, slack, arrivals, final_straight_m, rules);
    std::sort(found.begin(), found.end(),
              [](const CurveCandidate& x, const CurveCandidate& y) { return x.rank < y.rank; });
    for (auto& [rank, cost, shot, curves] : found) {
      if (stop.expired()) return false;
      std::vector<PathSegment> segs;
      Trajectory traj =
          curveTrajectory(curves, curveWaypointSpacing(), tc.curve_exact_tangents, &segs);
      if (traj.empty()) continue;
      // One check against the machine's limit (the plan's figures); the planner's own aim is
      // the margin below it, read off the exact maximum.
      TrajectoryCheck check = verify(traj);
      if (!check.clearanceOk() || check.max_abs_curvature > aim_curvature) continue;
      res.check = std::move(check);
      res.segments = std::move(segs);
      res.trajectory = std::move(traj);
      res.stats.length_m = res.trajectory.length();
      res.stats.direction_changes = static_cast<int>(res.trajectory.segments().size()) - 1;
      res.stats.max_abs_curvature = res.check.max_abs_curvature;
      res.stats.min_clearance_m = res.check.min_clearance_m;
      res.stats.curves = static_cast<int>(curves.size());
      res.stats.analytic_shot = shot;
      res.stats.path_cost = cost;
      res.stats.smoothed_segments = 0;
      if (rank_out) *rank_out = rank;
      return true;
    }
  }
  return false;
}

double Planner::fineMargin() const {
  return 0.5 * (1.0 + space_->checker().reach() * space_->checker().vehicle().maxCurvature()) *
         kFineSpacing;
}

TrajectoryCheck Planner::verify(const Trajectory& traj) const {
  const TrajectoryConfig& tc = traj_config_;
  TrajectoryCheckOptions opt;  // max_curvature 0: the machine's limit
  opt.spacing = tc.check_spacing_m;
  opt.required_clearance_m = requiredClearance();
  TrajectoryCheck check = space_->checker().check(traj, opt);
  if (!check.clearanceOk()) return check;
  // Between two checked poses (at most `spacing` apart) every footprint point moves at most
  // L = 1 + reach * max curvature per metre, and the clearance is 1-Lipschitz in that motion: a
  // clearance above required + L * spacing / 2 at every pose proves it everywhere between them.
  // Where the poses cannot prove it, the check is repeated at kFineSpacing with that margin for
  // the finer spacing (2.3 mm for the TPCAP car, 2.9 mm for Thor) added to the requirement, so
  // the whole trajectory is proven clear.
  const double lipschitz =
      1.0 + space_->checker().reach() * space_->checker().vehicle().maxCurvature();
  if (check.min_clearance_m > opt.required_clearance_m + 0.5 * lipschitz * opt.spacing ||
      opt.spacing <= kFineSpacing)
    return check;
  TrajectoryCheckOptions fine = opt;
  fine.spacing = kFineSpacing;
  fine.required_clearance_m = opt.required_clearance_m + fineMargin();
  fine.stop_at_first_contact = true;
  fine.exact_below_m = 0.0;  // only contacts matter here: poses the bound proves are skipped
  TrajectoryCheck f = space_->checker().check(traj, fine);
  if (!f.clearanceOk()) check.contacts = std::move(f.contacts);
  return check;
}

CurveRules Planner::curveRules(double radius_factor) const {
  const TrajectoryConfig& tc = traj_config_;
  CurveRules rules;
  rules.radius = radius_factor * space_->checker().vehicle().minTurningRadius();
  rules.clearance_m = requiredClearance() + tc.curve_clearance_margin_m;
  // The trajectory passes exactly through the curves' end poses: no spline margin there.
  rules.end_relief_m = tc.curve_clearance_margin_m;
  rules.end_taper_m = curveWaypointSpacing();
  rules.backward_factor = config_.backward_factor;
  rules.gear_change_cost = config_.gear_change_cost;
  rules.allow_backward = config_.allow_backward;
  return rules;
}

double Planner::curveWaypointSpacing() const {
  // A small machine's curves are short: a quarter of its turning radius at most, so a 0.5 m
  // robot's spline follows its arcs (Thor's 4.85 m radius keeps the configured 1 m).
  return std::min(traj_config_.curve_waypoint_spacing_m,
                  0.25 * space_->checker().vehicle().minTurningRadius());
}

double Planner::finalStraight(const PlanningMap& pmap) const {
  return traj_config_.curve_final_straight_m.value_or(
      config_.approach_distance.value_or(2.0 * pmap.blockLength()));
}

std::optional<PlanResult> Planner::checkEnds(const Pose2& start, const Pose2& goal,
                                             std::pair<double, double>* clearance) const {
  PlanResult r;
  const auto decided = [&r](PlanStatus st, PlanReason why, std::string msg) {
    r.status = st;
    r.reason = why;
    r.strategy = st == PlanStatus::Ok ? PlanStrategy::AlreadyThere : PlanStrategy::None;
    r.message = std::move(msg);
    return std::optional<PlanResult>(std::move(r));
  };
  // Both ends are examined and every problem is reported; the first decides the status.
  std::optional<PlanReason> first;
  std::string msg;
  const auto note = [&](PlanReason why, const std::string& text) {
    if (!first) first = why;
    msg += (msg.empty() ? "" : "; ") + text;
  };
  const GridMap& m = space_->map().original();
  for (const auto& [p, name] : {std::pair{&start, "start"}, std::pair{&goal, "target"}}) {
    if (!(std::isfinite(p->x) && std::isfinite(p->y) && std::isfinite(p->yaw)))
      note(PlanReason::InvalidPose, std::string("the ") + name + " pose is not finite");
    else if (!m.inside(m.worldToCell(p->position())))
      note(PlanReason::OutsideMap, std::string("the ") + name + " position " + place(*p) +
                                       " lies outside the map (" + m.extentText() + ")");
  }
  if (first) return decided(PlanStatus::InvalidInput, *first, msg);
  // The end poses are fixed: if their footprints are too close, no search can help. Every
  // trajectory passes through them, and its proof (verify) needs its finest margin there too.
  const double required = requiredClearance();
  double cs = 0.0, cg = 0.0;
  for (const auto& [p, is_start] : {std::pair{&start, true}, std::pair{&goal, false}}) {
    const char* name = is_start ? "start" : "target";
    if (m.occupiedAt(p->position())) {
      note(is_start ? PlanReason::StartCellOccupied : PlanReason::GoalCellOccupied,
           std::string("the ") + name + " position " + place(*p) + " lies in an obstacle");
      continue;
    }
    const double c = space_->checker().clearance(*p, required + 1.0);
    (is_start ? cs : cg) = c;
    if (c <= required + fineMargin())
      note(is_start ? PlanReason::StartFootprintTooClose : PlanReason::GoalFootprintBlocked,
           footprintText(name, c, nearestObstacle(space_->checker(), *p, std::max(c, 0.0))));
  }
  if (msg.find(" footprint ") != std::string::npos)  // the requirement, once
    msg += " (a plan keeps more than " + metres(required) + " m, and " +
           metres(1e3 * fineMargin(), 1) + " mm more to prove it clear)";
  if (first) {
    const bool start_fails =
        *first == PlanReason::StartCellOccupied || *first == PlanReason::StartFootprintTooClose;
    return decided(start_fails ? PlanStatus::StartOccupied : PlanStatus::GoalOccupied, *first, msg);
  }
  // Already there (to rounding): nothing to drive.
  if (clearance) *clearance = {cs, cg};
  constexpr double kSamePosition = 1e-6;  // [m]
  constexpr double kSameYaw = 1e-6;       // [rad]
  if ((start.position() - goal.position()).norm() <= kSamePosition &&
      std::abs(normalizeAngle(start.yaw - goal.yaw)) <= kSameYaw) {
    r.stats.min_clearance_m = cs;
    r.stats.block_size_cells = space_->map().blockSize();
    return decided(PlanStatus::Ok, PlanReason::None, "the start is the target: nothing to drive");
  }
  return std::nullopt;
}

std::vector<Gear> Planner::arrivalGears() const {
  std::vector<Gear> arrivals = {Gear::Forward};
  if (config_.allow_backward) arrivals.push_back(Gear::Backward);
  return arrivals;
}

std::vector<Gear> Planner::arrivalGears(const QueryOptions& options) const {
  return options.arrival ? std::vector<Gear>{*options.arrival} : arrivalGears();
}

// Splines for the lattice path's gear segments (the paper's, then smoothed and repaired): every
// segment with something to drive, in `in` (their waypoints) and `segs`; the blocks where one
// fails go to `conflicts`. True when every segment passed.
bool Planner::splineSegments(const LatticePlanResult& lat, const PlanningMap& pmap, PlanResult& res,
                             std::vector<PathSegment>& in, std::vector<TrajectorySegment>& segs,
                             std::vector<Cell>& conflicts, std::string& last_failure) const {
  bool all_ok = true;
  res.stats.smoothed_segments = 0;
  // The junction headings (where the machine stops and changes gear) are free: the next segment
  // starts with the heading this one ends with.
  for (const PathSegment& ps : lat.segments)
    if (removeRepeatedWaypoints(ps.waypoints).size() >= 2) in.push_back(ps);
  for (std::size_t si = 0; si < in.size(); ++si) {
    TrajectoryCheck check;
    double smoothing = 0.0;
    TrajectorySegment ts = junctionSegment(in, si, check, smoothing, res.stats.local_repairs);
    if (smoothing > 0.0) ++res.stats.smoothed_segments;
    if (!check.ok()) {
      all_ok = false;
      addConflicts(check, pmap, conflicts);
      if (std::string why = failureText(si, check); !why.empty()) last_failure = std::move(why);
    }
    segs.push_back(std::move(ts));
  }
  return all_ok;
}

// Segment si made drivable. Tangent handling at a gear change: the lattice heading, then
// headings turned by up to 45 degrees; the first whose segment passes (or the lattice heading's)
// is kept, and the next segment starts with it.
TrajectorySegment Planner::junctionSegment(std::vector<PathSegment>& in, std::size_t si,
                                           TrajectoryCheck& check, double& smoothing,
                                           int& local_repairs) const {
  const bool junction = si + 1 < in.size();
  const double base = in[si].waypoints.back().yaw;
  static constexpr double kOffsets[] = {0.0, kPi / 8, -kPi / 8, kPi / 4, -kPi / 4};
  const std::size_t n_off = junction ? std::size(kOffsets) : 1;
  TrajectorySegment kept;
  for (std::size_t oi = 0; oi < n_off; ++oi) {
    PathSegment cand = in[si];
    if (junction) cand.waypoints.back().yaw = normalizeAngle(base + kOffsets[oi]);
    TrajectoryCheck c;
    double L = 0.0;
    TrajectorySegment ts =
        makeDrivableSegment(cand, space_->checker(), traj_config_, c, L, local_repairs);
    if (c.ok() || oi == 0) {
      kept = std::move(ts);
      check = std::move(c);
      smoothing = L;
      in[si] = cand;
      if (junction) in[si + 1].waypoints.front().yaw = cand.waypoints.back().yaw;
    }
    if (check.ok()) break;
  }
  return kept;
}

// The blocks under a failed check: the rear axle and the footprint centre where it touches, the
// rear axle where the curve bends too hard.
void Planner::addConflicts(const TrajectoryCheck& c, const PlanningMap& pmap,
                           std::vector<Cell>& out) {
  const GridMap& blocks = pmap.blocks();
  const VehicleParams& v = pmap.vehicle();
  for (const CheckViolation& x : c.contacts) {
    out.push_back(blocks.worldToCell(x.pose.position()));
    out.push_back(blocks.worldToCell(x.pose.position() +
                                     0.5 * (v.length_front - v.length_rear) * x.pose.heading()));
  }
  for (const CheckViolation& x : c.curvature_excess)
    out.push_back(blocks.worldToCell(x.pose.position()));
}

std::string Planner::failureText(std::size_t si, const TrajectoryCheck& c) {
  if (!c.contacts.empty()) {
    const auto& x = c.contacts.front();
    return "segment " + std::to_string(si) + ": footprint clearance " + fmt(x.value) + " m at (" +
           fmt(x.pose.x, 1) + ", " + fmt(x.pose.y, 1) + ")";
  }
  if (!c.curvature_excess.empty()) {
    const auto& x = c.curvature_excess.front();
    return "segment " + std::to_string(si) + ": curvature " + fmt(x.value, 3) +
           " 1/m over the limit " + fmt(c.curvature_limit, 3) + " at (" + fmt(x.pose.x, 1) + ", " +
           fmt(x.pose.y, 1) + ")";
  }
  return {};
}

// Repair (docs/TRAJECTORY.md §5): the conflicting blocks are blocked for the next search, never
// the start or goal block. Returns how many were added.
std::size_t Planner::blockConflicts(const std::vector<Cell>& conflicts, const Cell& start_block,
                                    const Cell& goal_block, const PlanningMap& pmap,
                                    QueryOptions& q, PlanResult& res) {
  std::size_t added = 0;
  for (const Cell& c : conflicts) {
    if (!pmap.blocks().inside(c) || c == start_block || c == goal_block) continue;
    if (std::find(q.blocked_blocks.begin(), q.blocked_blocks.end(), c) != q.blocked_blocks.end())
      continue;
    q.blocked_blocks.push_back(c);
    res.blocked_blocks.push_back(c);
    ++added;
  }
  return added;
}

// The paper path's trajectory and its verified figures into `res`.
void Planner::setTrajectory(PlanResult& res, std::vector<PathSegment> segments,
                            Trajectory traj) const {
  res.segments = std::move(segments);
  res.trajectory = std::move(traj);
  res.check = verify(res.trajectory);
  res.stats.length_m = res.trajectory.length();
  res.stats.direction_changes =
      res.trajectory.empty() ? 0 : static_cast<int>(res.trajectory.segments().size()) - 1;
  res.stats.max_abs_curvature = res.check.max_abs_curvature;
  res.stats.min_clearance_m = res.check.min_clearance_m;
}

PlanResult Planner::planOn(const PlanningMap& pmap, const Pose2& start, const Pose2& goal,
                           const QueryOptions& options, const StopCondition& stop,
                           LatticeWorkspace& ws) const {
  const auto t0 = Clock::now();
  PlanResult res;
  auto finish = [&](PlanStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    res.stats.planning_time_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (st != PlanStatus::Ok) res.trajectory = Trajectory();
    return res;
  };
  const TrajectoryConfig& tc = traj_config_;
  QueryOptions q = options;
  const SearchConfig& cfg = config_;
  res.stats.block_size_cells = pmap.blockSize();
  const GridMap& blocks = pmap.blocks();
  std::string last_failure;
  for (int attempt = 0; attempt <= tc.max_replans; ++attempt) {
    if (attempt > 0 && stop.expired()) {
      last_failure += "; the query's time budget ran out";
      return finish(PlanStatus::BudgetExhausted, "no drivable trajectory yet: " + last_failure);
    }
    LatticePlanResult lat = planLattice(pmap, cfg, start, goal, q, stop, ws);
    res.stats.expansions += lat.stats.expansions;
    res.stats.trivial = lat.stats.trivial;
    res.stats.lattice_cost = lat.stats.cost;
    if (!lat) {
      if (attempt == 0) return finish(lat.status, lat.message);
      return finish(PlanStatus::Infeasible,
                    "no drivable trajectory: " + last_failure + "; repair re-plan " +
                        std::to_string(attempt) + " gave " + toString(lat.status) +
                        (lat.message.empty() ? "" : " (" + lat.message + ")"));
    }
    // The paper's trivial straight path (Fig. 6) keeps its own spline; the curves take over when
    // it fails and is re-planned.
    if (tc.curve_shortcut && !lat.stats.trivial &&
        planCurves(latticeAnchors(lat, pmap, cfg, start, goal),
                   tc.curve_cost_slack_m.value_or(pmap.blockLength()), {lat.stats.arrival},
                   finalStraight(pmap), res, stop)) {
      res.stats.trivial = false;
      res.strategy = PlanStrategy::LatticeCurves;
      return finish(PlanStatus::Ok, curveMessage(res));
    }
    std::vector<PathSegment> in;
    std::vector<TrajectorySegment> segs;
    std::vector<Cell> conflicts;
    const bool all_ok = splineSegments(lat, pmap, res, in, segs, conflicts, last_failure);
    setTrajectory(res, std::move(in), Trajectory(std::move(segs)));
    if (res.trajectory.empty()) {
      last_failure = "the path has no length";
      break;
    }
    if (all_ok && res.check.ok()) {
      res.stats.path_cost = lat.stats.cost + lat.stats.approach_cost;
      res.strategy = lat.stats.trivial ? PlanStrategy::Trivial : PlanStrategy::Lattice;
      return finish(PlanStatus::Ok, splineMessage(res));
    }
    if (last_failure.empty()) last_failure = "verification failed";
    // Repair: a trivial straight shortcut cannot be reshaped, search instead; otherwise block
    // the blocks where the footprint touches or the curve bends too hard, and search again.
    if (lat.stats.trivial && !q.disable_trivial) {
      q.disable_trivial = true;
      ++res.stats.repairs;
      continue;
    }
    const std::size_t added = blockConflicts(conflicts, blocks.worldToCell(start.position()),
                                             blocks.worldToCell(goal.position()), pmap, q, res);
    if (added == 0) break;
    ++res.stats.repairs;
  }
  return finish(PlanStatus::Infeasible, "no drivable trajectory: " + last_failure);
}

}  // namespace sitenav
