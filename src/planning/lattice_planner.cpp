#include "sitenav/planning/lattice_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "sitenav/grid/route_search.hpp"
#include "sitenav/planning/astar.hpp"
#include "sitenav/planning/lattice.hpp"
#include "sitenav/planning/post_process.hpp"
#include "sitenav/planning/sector_rule.hpp"
#include "sitenav/planning/trivial_planner.hpp"

namespace sitenav {
namespace {

using Clock = std::chrono::steady_clock;

/// Per-thread scratch of one query: the overlay block map, the heuristic's distance field, the
/// route search that computes it and the A* storage. Reused by every query of the thread, so a
/// query allocates only when it meets a larger map than any before.
struct QueryWorkspace {
  GridMap blocks;
  std::vector<float> field;
  std::unique_ptr<RouteSearch> route;
  int route_w = -1;
  int route_h = -1;
  AStarWorkspace astar;
  std::vector<std::uint32_t> path;

  RouteSearch& routeSearch() {
    if (!route || route_w != blocks.width() || route_h != blocks.height()) {
      route = std::make_unique<RouteSearch>(blocks);  // points at `blocks`, whose address is stable
      route_w = blocks.width();
      route_h = blocks.height();
    }
    return *route;
  }
  std::size_t bytes() const {
    const std::size_t cells = blocks.cellCount();
    // RouteSearch holds g, parent and stamp (12 bytes per block) plus its heap.
    return astar.bytes() + field.capacity() * sizeof(float) + cells + (route ? cells * 12 : 0) +
           path.capacity() * sizeof(std::uint32_t);
  }
};

QueryWorkspace& workspace() {
  thread_local QueryWorkspace ws;
  return ws;
}

/// The lattice of Fig. 3 on one query's block map as an A* node policy. Dense state index
/// ((by * width + bx) * 8 + heading) * 2 + (gear backward ? 1 : 0).
struct LatticePolicy {
  const GridMap* blocks = nullptr;
  int bw = 0;
  int bh = 0;
  const float* field = nullptr;  ///< [blocks] 8-connected route length to the goal block
  float hscale = 1.0f;           ///< block length * min(1, backward_factor)
  std::uint32_t goal = 0;
  bool allow_backward = true;
  /// cost[state gear index][motion][new heading diagonal]
  float cost[2][6][2] = {};

  static std::uint32_t index(int bw, int bx, int by, int h, int gear) {
    return ((static_cast<std::uint32_t>(by) * static_cast<std::uint32_t>(bw) +
             static_cast<std::uint32_t>(bx)) * 8u + static_cast<std::uint32_t>(h)) * 2u +
           (gear < 0 ? 1u : 0u);
  }
  static LatticeState decode(int bw, std::uint32_t s) {
    const std::uint32_t cell = s >> 4;
    return {static_cast<int>(cell % static_cast<std::uint32_t>(bw)),
            static_cast<int>(cell / static_cast<std::uint32_t>(bw)),
            static_cast<std::int8_t>((s >> 1) & 7u), static_cast<std::int8_t>((s & 1u) ? -1 : 1)};
  }

  std::size_t stateCount() const { return static_cast<std::size_t>(bw) * bh * 16; }
  float heuristic(std::uint32_t s) const { return field[s >> 4] * hscale; }
  bool isGoal(std::uint32_t s) const { return s == goal; }

  template <class Emit>
  void expand(std::uint32_t s, Emit&& emit) const {
    const LatticeState st = decode(bw, s);
    const int gi = (s & 1u) ? 1 : 0;
    for (int m = 0; m < 6; ++m) {
      const lattice::Motion& mo = lattice::kMotions[m];
      if (mo.gear < 0 && !allow_backward) continue;
      if (!lattice::motionFree(*blocks, st, mo)) continue;
      const int h = lattice::turnHeading(st.heading, mo.turn);
      emit(index(bw, st.bx + mo.gear * lattice::kStepX[h], st.by + mo.gear * lattice::kStepY[h], h,
                 mo.gear),
           cost[gi][m][h & 1]);
    }
  }
};

std::string validate(const PlanningMap& map, const PlannerConfig& c, const Pose2& start,
                     const Pose2& goal, const QueryOptions& o) {
  const auto finite = [](const Pose2& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
  };
  if (!finite(start)) return "start pose is not finite";
  if (!finite(goal)) return "goal pose is not finite";
  if (!map.original().inside(map.original().worldToCell(start.position())))
    return "start position lies outside the map";
  if (!map.original().inside(map.original().worldToCell(goal.position())))
    return "goal position lies outside the map";
  if (!(c.backward_factor > 0.0) || !std::isfinite(c.backward_factor))
    return "backward_factor must be finite and > 0";
  if (!(c.turn_cost >= 0.0) || !std::isfinite(c.turn_cost)) return "turn_cost must be finite and >= 0";
  if (!(c.gear_change_cost >= 0.0) || !std::isfinite(c.gear_change_cost))
    return "gear_change_cost must be finite and >= 0";
  if (c.approach_distance && (!(*c.approach_distance >= 0.0) || !std::isfinite(*c.approach_distance)))
    return "approach_distance must be finite and >= 0";
  if (!(c.trivial_opening_angle_deg >= 0.0 && c.trivial_opening_angle_deg <= 90.0))
    return "trivial_opening_angle_deg must lie in [0, 90]";
  if (!(c.max_time_s > 0.0)) return "max_time_s must be > 0";
  if (o.arrival == Gear::Backward && !c.allow_backward)
    return "arrival backward requested but allow_backward is false";
  if (static_cast<double>(map.blocks().cellCount()) * 16.0 >= 4.0e9)
    return "block map too large for the lattice index";
  return {};
}

struct ArrivalOutcome {
  bool usable = false;
  std::string why;  ///< reason when not usable / no path
  AStarOutcome outcome = AStarOutcome::NoPath;
  double cost = 0.0;           ///< lattice cost
  double approach_cost = 0.0;  ///< final straight approach
  std::vector<LatticeState> states;
};

}  // namespace

LatticePlanResult planLattice(const PlanningMap& map, const PlannerConfig& config,
                              const Pose2& start_in, const Pose2& goal_in,
                              const QueryOptions& options) {
  const auto t0 = Clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  LatticePlanResult res;
  const auto finish = [&](PlanStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    res.stats.planning_time_ms = elapsed_s() * 1e3;
    return res;
  };
  if (std::string err = validate(map, config, start_in, goal_in, options); !err.empty())
    return finish(PlanStatus::InvalidInput, err);
  const Pose2 start{start_in.x, start_in.y, normalizeAngle(start_in.yaw)};
  const Pose2 goal{goal_in.x, goal_in.y, normalizeAngle(goal_in.yaw)};
  const GridMap& grown = map.grown();
  if (grown.occupiedAt(start.position()))
    return finish(PlanStatus::StartOccupied, "the start cell is occupied in the grown map");
  if (grown.occupiedAt(goal.position()))
    return finish(PlanStatus::GoalOccupied, "the goal cell is occupied in the grown map");

  // Fig. 6: trivial path planning before any search.
  if (!options.disable_trivial) {
    if (auto seg = trivialPath(grown, start, goal, deg2rad(config.trivial_opening_angle_deg),
                               config.allow_backward)) {
      const double len = (goal.position() - start.position()).norm();
      res.stats.trivial = true;
      res.stats.arrival = seg->direction;
      res.stats.cost = len * (seg->direction == Gear::Forward ? 1.0 : config.backward_factor);
      res.segments.push_back(std::move(*seg));
      return finish(PlanStatus::Ok, std::string("trivial ") + toString(res.stats.arrival) + " path");
    }
  }

  QueryWorkspace& ws = workspace();
  const double block_len = map.blockLength();
  const double approach = config.approach_distance.value_or(2.0 * block_len);
  const lattice::Costs costs(config, block_len);
  const int start_h = lattice::nearestHeading(start.yaw);
  const int goal_h = lattice::nearestHeading(goal.yaw);
  const Cell sb = blockOfPosition(map, start.position());

  std::vector<Gear> arrivals;
  if (options.arrival) arrivals.push_back(*options.arrival);
  else {
    arrivals.push_back(Gear::Forward);
    if (config.allow_backward) arrivals.push_back(Gear::Backward);
  }

  AStarBudget budget;
  budget.max_time_s = config.max_time_s;
  budget.check_interval = config.budget_check_interval;
  budget.cancel = options.cancel ? &options.cancel : nullptr;

  double best_total = std::numeric_limits<double>::infinity();
  int best = -1;
  std::vector<ArrivalOutcome> outs(arrivals.size());
  bool stopped = false;  // budget or cancel
  bool cancelled = false;
  for (std::size_t a = 0; a < arrivals.size() && !stopped; ++a) {
    ArrivalOutcome& out = outs[a];
    const Gear arr = arrivals[a];
    // Fig. 5: the alternate goal lies `approach` behind the target (forward arrival) or in front
    // of it (backward arrival); the search ends there in the arrival gear.
    const Vec2 alt = goal.position() - sign(arr) * approach * goal.heading();
    if (!grown.inside(grown.worldToCell(alt))) {
      out.why = std::string(toString(arr)) + " arrival: alternate goal outside the map";
      continue;
    }
    if (grown.occupiedAt(alt)) {
      out.why = std::string(toString(arr)) + " arrival: alternate goal cell occupied";
      continue;
    }
    if (!segmentFree(grown, alt, goal.position())) {
      out.why = std::string(toString(arr)) + " arrival: final approach crosses an obstacle";
      continue;
    }
    out.usable = true;
    out.approach_cost = approach * (arr == Gear::Forward ? 1.0 : config.backward_factor);
    buildQueryBlocks(map, options.blocked_blocks, start.position(), alt, ws.blocks);
    const Cell gb = blockOfPosition(map, alt);
    RouteSearch& rs = ws.routeSearch();
    rs.distanceField(gb, ws.field);
    if (!(ws.field[ws.blocks.index(sb.i, sb.j)] < RouteSearch::kUnreachable)) {
      // The heuristic's distance field already proves it: no block route at all.
      out.why = std::string(toString(arr)) + " arrival: goal block unreachable from the start block";
      continue;
    }
    LatticePolicy pol;
    pol.blocks = &ws.blocks;
    pol.bw = ws.blocks.width();
    pol.bh = ws.blocks.height();
    pol.field = ws.field.data();
    // Admissible and consistent: every motion moves one block at >= min(1, backward_factor)
    // times its length; the tiny shrink absorbs float rounding of the field.
    pol.hscale = static_cast<float>(block_len * std::min(1.0, config.backward_factor) * (1.0 - 1e-5));
    pol.goal = LatticePolicy::index(pol.bw, gb.i, gb.j, goal_h, sign(arr));
    pol.allow_backward = config.allow_backward;
    for (int gi = 0; gi < 2; ++gi)
      for (int m = 0; m < 6; ++m)
        for (int diag = 0; diag < 2; ++diag) {
          // heading chosen so that turnHeading(heading, turn) has the wanted parity
          const int h = lattice::turnHeading(diag, -lattice::kMotions[m].turn);
          pol.cost[gi][m][diag] =
              static_cast<float>(costs.motion(gi == 0 ? 1 : -1, lattice::kMotions[m], h));
        }
    // The start has no gear yet (SPEC §2.5): seeding both gears at g = 0 gives exactly the
    // costs of a gear-less start, since each seed's own gear pays no change.
    std::uint32_t seeds[2] = {LatticePolicy::index(pol.bw, sb.i, sb.j, start_h, 1),
                              LatticePolicy::index(pol.bw, sb.i, sb.j, start_h, -1)};
    const std::size_t nseeds = config.allow_backward ? 2 : 1;
    budget.max_expansions = config.max_expansions > res.stats.expansions
                                ? config.max_expansions - res.stats.expansions
                                : 0;
    budget.elapsed_before_s = elapsed_s();
    const float bound = std::isfinite(best_total)
                            ? static_cast<float>(best_total - out.approach_cost)
                            : std::numeric_limits<float>::infinity();
    const AStarResult ar =
        ws.astar.search(pol, std::span<const std::uint32_t>(seeds, nseeds), budget, bound);
    res.stats.expansions += ar.expansions;
    out.outcome = ar.outcome;
    if (ar.outcome == AStarOutcome::Found) {
      ws.astar.extractPath(ar.goal, ws.path);
      out.states.clear();
      for (std::uint32_t s : ws.path) out.states.push_back(LatticePolicy::decode(pol.bw, s));
      out.states.front().gear = 0;  // the start state has no gear yet
      out.cost = ar.cost;
      if (out.cost + out.approach_cost < best_total) {
        best_total = out.cost + out.approach_cost;
        best = static_cast<int>(a);
      }
    } else if (ar.outcome == AStarOutcome::NoPath) {
      out.why = std::string(toString(arr)) +
                (std::isfinite(bound) ? " arrival: no cheaper path" : " arrival: no path");
    } else {
      stopped = true;
      cancelled = ar.outcome == AStarOutcome::Cancelled;
      out.why = std::string(toString(arr)) + " arrival: " + toString(ar.outcome);
    }
  }
  res.stats.workspace_bytes = ws.bytes();

  if (cancelled) return finish(PlanStatus::BudgetExhausted, "cancelled");
  std::ostringstream msg;
  for (const auto& o : outs)
    if (!o.why.empty()) msg << (msg.tellp() > 0 ? "; " : "") << o.why;
  if (best < 0) {
    if (stopped) return finish(PlanStatus::BudgetExhausted, msg.str());
    bool any_usable = false;
    for (const auto& o : outs) any_usable = any_usable || o.usable;
    return finish(PlanStatus::NoPath, any_usable ? msg.str() : "no usable alternate goal: " + msg.str());
  }
  const ArrivalOutcome& win = outs[static_cast<std::size_t>(best)];
  const Gear arr = arrivals[static_cast<std::size_t>(best)];
  // Rebuild the winner's overlay geometry is not needed: block centres depend only on the grid.
  res.states = win.states;
  res.stats.cost = win.cost;
  res.stats.approach_cost = win.approach_cost;
  res.stats.arrival = arr;
  res.segments = postProcess(res.states, map.blocks(), start, goal, arr);
  std::string summary = std::string("lattice path, ") + toString(arr) + " arrival";
  if (stopped) summary += " (other arrival stopped by the budget: " + msg.str() + ")";
  return finish(PlanStatus::Ok, summary);
}

}  // namespace sitenav
