#include "sitenav/planning/lattice_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>

#include "grid/astar.hpp"
#include "planning/heuristic.hpp"
#include "planning/lattice.hpp"
#include "planning/post_process.hpp"
#include "planning/sector_rule.hpp"
#include "planning/trivial_planner.hpp"

namespace sitenav {

/// The scratch of one query: the overlay block map, the heuristic's distance field, the solver
/// that computes it, the A* storage and the free-space tables (LatticeWorkspace).
struct detail::LatticeScratch {
  GridMap blocks;            ///< the query's block map (overlay applied)
  PaddedMask mask;           ///< its free blocks with a blocked border
  std::vector<float> field;  ///< heuristic distance field [blocks], padded indexing
  TwoQueueDistanceField solver;
  AStarWorkspace astar;
  std::vector<std::uint32_t> path;
  std::vector<std::uint32_t> seen;  ///< generation stamps of the reverse reachability check
  std::uint32_t seen_stamp = 0;
  std::vector<std::uint32_t> frontier;
  std::shared_ptr<FreeSpaceTables> tables;  ///< never null; maybe shared with other workspaces

  std::size_t bytes() const {
    return astar.bytes() + field.capacity() * sizeof(float) + blocks.cellCount() +
           mask.free.capacity() + path.capacity() * sizeof(std::uint32_t) +
           seen.capacity() * sizeof(std::uint32_t) + frontier.capacity() * sizeof(std::uint32_t);
  }
};

LatticeWorkspace::LatticeWorkspace() : LatticeWorkspace(std::make_shared<FreeSpaceTables>()) {}
LatticeWorkspace::LatticeWorkspace(std::shared_ptr<FreeSpaceTables> tables)
    : impl_(std::make_unique<detail::LatticeScratch>()) {
  impl_->tables = tables ? std::move(tables) : std::make_shared<FreeSpaceTables>();
}
LatticeWorkspace::~LatticeWorkspace() = default;
LatticeWorkspace::LatticeWorkspace(LatticeWorkspace&&) noexcept = default;
LatticeWorkspace& LatticeWorkspace::operator=(LatticeWorkspace&&) noexcept = default;
std::size_t LatticeWorkspace::bytes() const { return impl_->bytes(); }

namespace {

using Clock = std::chrono::steady_clock;

/// States the reverse reachability check may visit before it gives up (a lattice dead end is
/// small; a goal that is reachable is found by A* anyway).
constexpr std::size_t kReverseCheckCap = 8192;
// [blocks] slack of the heuristic field beyond twice the start's route length (searchArrival).
constexpr float kFieldSlackBlocks = 32.0f;

/// The lattice of Fig. 3 on one query's block map as an A* node policy. Dense state index over
/// the padded block grid: (cell * 8 + heading) * 2 + (gear backward ? 1 : 0), cell = the padded
/// block index (by + 1) * (width + 2) + bx + 1, so neighbours are fixed offsets, the border is
/// blocked and no bounds checks or divisions are needed while expanding.
struct LatticePolicy {
  const std::uint8_t* free = nullptr;  ///< padded free mask of the query's blocks
  std::ptrdiff_t stride = 0;           ///< padded width
  std::size_t cells = 0;               ///< padded cell count
  const float* field = nullptr;        ///< [blocks] 8-connected route length to the goal block
  float hscale = 1.0f;                 ///< block length * min(1, backward_factor)
  /// Added for states whose gear differs from the arrival gear, indexed by gear bit: at least
  /// one gear change is still ahead. Consistent: [g != a] <= [g != m] + [m != a] for any motion
  /// gear m, and a motion in a gear other than the state's pays the change.
  float gear_term[2] = {0.0f, 0.0f};
  std::uint32_t goal = 0;
  const FreeSpaceTable* table = nullptr;  ///< heading/gear-aware bound near the goal (may be null)
  int goal_x = 0;                         ///< padded column of the goal block
  int goal_y = 0;                         ///< padded row of the goal block
  bool allow_backward = true;
  /// cost[state gear index][motion][new heading diagonal]
  float cost[2][6][2] = {};
  std::ptrdiff_t step[8] = {};  ///< padded offset of d(h)

  void init(const PaddedMask& m) {
    free = m.free.data();
    stride = m.stride;
    cells = m.size();
    for (int h = 0; h < 8; ++h) step[h] = lattice::kStepY[h] * stride + lattice::kStepX[h];
  }
  static std::uint32_t index(std::size_t cell, int h, int gear) {
    return (static_cast<std::uint32_t>(cell) * 8u + static_cast<std::uint32_t>(h)) * 2u +
           (gear < 0 ? 1u : 0u);
  }
  LatticeState decode(std::uint32_t s) const {
    const std::uint32_t cell = s >> 4;
    const auto w = static_cast<std::uint32_t>(stride);
    return {static_cast<int>(cell % w) - 1, static_cast<int>(cell / w) - 1,
            static_cast<std::int8_t>((s >> 1) & 7u), static_cast<std::int8_t>((s & 1u) ? -1 : 1)};
  }
  /// Whether the motion from `cell` with gear `g` into new heading `h` is free (target block and,
  /// for a diagonal, both orthogonal neighbours: no corner cutting).
  bool motionFree(std::ptrdiff_t cell, int g, int h) const {
    if (!free[cell + g * step[h]]) return false;
    if (lattice::isDiagonal(h) &&
        (!free[cell + g * lattice::kStepX[h]] || !free[cell + g * lattice::kStepY[h] * stride]))
      return false;
    return true;
  }

  std::size_t stateCount() const { return cells * 16; }
  /// max(block distance field + gear term, free-space lattice cost near the goal): both
  /// admissible, so is their maximum.
  float heuristic(std::uint32_t s) const {
    const std::uint32_t cell = s >> 4;
    const float base = field[cell] * hscale + gear_term[s & 1u];
    if (table == nullptr) return base;
    const auto w = static_cast<std::uint32_t>(stride);
    const int dx = static_cast<int>(cell % w) - goal_x;
    const int dy = static_cast<int>(cell / w) - goal_y;
    return std::max(base,
                    table->at(dx, dy, static_cast<int>((s >> 1) & 7u), static_cast<int>(s & 1u)));
  }
  bool isGoal(std::uint32_t s) const { return s == goal; }

  template <class Emit>
  void expand(std::uint32_t s, Emit&& emit) const {
    const auto cell = static_cast<std::ptrdiff_t>(s >> 4);
    const int h0 = static_cast<int>((s >> 1) & 7u);
    const int gi = static_cast<int>(s & 1u);
    const int nm = allow_backward ? 6 : 3;
    for (int m = 0; m < nm; ++m) {
      const lattice::Motion& mo = lattice::kMotions[static_cast<std::size_t>(m)];
      const int h = lattice::turnHeading(h0, mo.turn);
      if (!motionFree(cell, mo.gear, h)) continue;
      emit(index(static_cast<std::size_t>(cell + mo.gear * step[h]), h, mo.gear),
           cost[gi][m][h & 1]);
    }
  }

  /// Reverse reachability from the goal state over predecessor motions, up to `cap` states.
  /// Returns true when it proves that no seed can reach the goal (the goal's backward-reachable
  /// set is exhausted without meeting a seed): a dead end the block distance field cannot see,
  /// e.g. a pocket that can only be left in the wrong heading. Cheap, and it spares A* the
  /// exploration of every state reachable from the start.
  bool provesUnreachable(detail::LatticeScratch& ws, std::uint32_t seed_f, std::uint32_t seed_b,
                         std::size_t cap) const {
    if (ws.seen.size() < stateCount()) ws.seen.resize(stateCount(), 0);
    if (++ws.seen_stamp == 0) {
      std::fill(ws.seen.begin(), ws.seen.end(), 0);
      ws.seen_stamp = 1;
    }
    const std::uint32_t stamp = ws.seen_stamp;
    ws.frontier.clear();
    ws.frontier.push_back(goal);
    ws.seen[goal] = stamp;
    for (std::size_t head = 0; head < ws.frontier.size(); ++head) {
      if (ws.frontier.size() > cap) return false;  // too large to decide cheaply
      const std::uint32_t v = ws.frontier[head];
      const auto cell = static_cast<std::ptrdiff_t>(v >> 4);
      const int h = static_cast<int>((v >> 1) & 7u);
      const int g = (v & 1u) ? -1 : 1;
      // v was reached by a motion of gear g into heading h from cell - g * d(h) with the
      // heading h - turn, in either gear.
      const std::ptrdiff_t pc = cell - g * step[h];
      if (!free[pc] || !motionFree(pc, g, h)) continue;
      for (int turn = -1; turn <= 1; ++turn) {
        const int ph = lattice::turnHeading(h, -turn);
        for (int pg = 1; pg >= -1; pg -= 2) {
          if (pg < 0 && !allow_backward) continue;
          const std::uint32_t u = index(static_cast<std::size_t>(pc), ph, pg);
          if (u == seed_f || u == seed_b) return false;  // reachable (in the unweighted sense)
          if (ws.seen[u] == stamp) continue;
          ws.seen[u] = stamp;
          ws.frontier.push_back(u);
        }
      }
    }
    return true;
  }
};

std::string validate(const PlanningMap& map, const SearchConfig& c, const Pose2& start,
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
  if (!(c.turn_cost >= 0.0) || !std::isfinite(c.turn_cost))
    return "turn_cost must be finite and >= 0";
  if (!(c.gear_change_cost >= 0.0) || !std::isfinite(c.gear_change_cost))
    return "gear_change_cost must be finite and >= 0";
  if (c.approach_distance &&
      (!(*c.approach_distance >= 0.0) || !std::isfinite(*c.approach_distance)))
    return "approach_distance must be finite and >= 0";
  if (!(c.trivial_opening_angle_deg >= 0.0 && c.trivial_opening_angle_deg <= 90.0))
    return "trivial_opening_angle_deg must lie in [0, 90]";
  if (!(c.max_time_s > 0.0)) return "max_time_s must be > 0";
  if (o.arrival == Gear::Backward && !c.allow_backward)
    return "arrival backward requested but allow_backward is false";
  if (static_cast<double>(map.blocks().width() + 2) * (map.blocks().height() + 2) * 16.0 >= 4.0e9)
    return "block map too large for the lattice index";
  return {};
}

double octileBlocks(Cell a, Cell b) {
  const double dx = std::abs(a.i - b.i), dy = std::abs(a.j - b.j);
  return (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy)) * (1.0 - 1e-6);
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

void LatticeWorkspace::prepare(const PlanningMap& map) {
  detail::LatticeScratch& ws = *impl_;
  ws.blocks = map.blocks();
  ws.mask.assign(ws.blocks);
  ws.field.assign(ws.mask.size(), 0.0f);
  LatticePolicy pol;
  pol.init(ws.mask);
  ws.astar.reset(pol.stateCount());
  if (ws.seen.size() < pol.stateCount()) ws.seen.resize(pol.stateCount(), 0);
}

namespace {

// What the searches of one query share (planLattice's arrivals).
struct LatticeQuery {
  const PlanningMap& map;
  const SearchConfig& config;
  const QueryOptions& options;
  Pose2 start, goal;
  detail::LatticeScratch& ws;
  double block_len = 0.0, approach = 0.0;
  lattice::Costs costs;
  int start_h = 0, goal_h = 0;
  Cell sb;
  AStarBudget budget;
  double best_total = std::numeric_limits<double>::infinity();
  std::size_t expansions = 0;
  bool stopped = false;  // budget or cancel
  bool cancelled = false;
};

// Why the alternate goal of arrival `arr` cannot be used (Fig. 5), or empty.
std::string alternateGoalFault(const GridMap& grown, const Vec2& alt, const Pose2& goal, Gear arr) {
  const std::string a = std::string(toString(arr)) + " arrival: ";
  if (!grown.inside(grown.worldToCell(alt))) return a + "alternate goal outside the map";
  if (grown.occupiedAt(alt)) return a + "alternate goal cell occupied";
  if (!segmentFree(grown, alt, goal.position())) return a + "final approach crosses an obstacle";
  return {};
}

// The lattice as an A* policy for one arrival: the query's blocks, the distance field, the
// free-space table and the motion costs.
void initPolicy(LatticePolicy& pol, const LatticeQuery& q, std::size_t gcell, const Cell& gb,
                Gear arr, double hscale, const FreeSpaceTable* table) {
  pol.init(q.ws.mask);
  pol.field = q.ws.field.data();
  // Admissible and consistent: every motion moves one block at >= min(1, backward_factor)
  // times its length; the tiny shrink absorbs float rounding of the field.
  pol.hscale = static_cast<float>(hscale);
  pol.goal = LatticePolicy::index(gcell, q.goal_h, sign(arr));
  pol.table = table;
  pol.goal_x = gb.i + 1;
  pol.goal_y = gb.j + 1;
  pol.gear_term[arr == Gear::Forward ? 1 : 0] =
      static_cast<float>(q.config.gear_change_cost * (1.0 - 1e-5));
  pol.allow_backward = q.config.allow_backward;
  for (int gi = 0; gi < 2; ++gi)
    for (int m = 0; m < 6; ++m)
      for (int diag = 0; diag < 2; ++diag) {
        // heading chosen so that turnHeading(heading, turn) has the wanted parity
        const int h = lattice::turnHeading(diag, -lattice::kMotions[m].turn);
        pol.cost[gi][m][diag] =
            static_cast<float>(q.costs.motion(gi == 0 ? 1 : -1, lattice::kMotions[m], h));
      }
}

// The A* of one arrival from `seeds` (the start in both gears) under the query's budget. Inlined
// into searchArrival as the code was before it was split (issue 25): out of line, the yard
// queries took 1.8 % more instructions (callgrind, held-out yard 17001).
[[gnu::always_inline]] inline void runArrival(LatticeQuery& q, const LatticePolicy& pol,
                                              std::span<const std::uint32_t> seeds, float bound,
                                              const std::string& tag, ArrivalOutcome& out,
                                              const std::function<double()>& elapsed_s) {
  q.budget.max_expansions =
      q.config.max_expansions > q.expansions ? q.config.max_expansions - q.expansions : 0;
  q.budget.elapsed_before_s = elapsed_s();
  const AStarResult ar = q.ws.astar.search(pol, seeds, q.budget, bound);
  q.expansions += ar.expansions;
  out.outcome = ar.outcome;
  if (ar.outcome == AStarOutcome::Found) {
    q.ws.astar.extractPath(ar.goal, q.ws.path);
    out.states.clear();
    for (std::uint32_t st : q.ws.path) out.states.push_back(pol.decode(st));
    out.states.front().gear = 0;  // the start state has no gear yet
    out.cost = ar.cost;
  } else if (ar.outcome == AStarOutcome::NoPath) {
    out.why = tag + (std::isfinite(bound) ? "no cheaper path" : "no path");
  } else {
    q.stopped = true;
    q.cancelled = ar.outcome == AStarOutcome::Cancelled;
    out.why = tag + toString(ar.outcome);
  }
}

// The search of one arrival (Fig. 5): its alternate goal, bounds, distance field and A*.
void searchArrival(LatticeQuery& q, Gear arr, ArrivalOutcome& out,
                   const std::function<double()>& elapsed_s) {
  const SearchConfig& config = q.config;
  detail::LatticeScratch& ws = q.ws;
  const std::string tag = std::string(toString(arr)) + " arrival: ";
  // The alternate goal lies `approach` behind the target (forward arrival) or in front of it
  // (backward arrival); the search ends there in the arrival gear.
  const Vec2 alt = q.goal.position() - sign(arr) * q.approach * q.goal.heading();
  if (std::string fault = alternateGoalFault(q.map.grown(), alt, q.goal, arr); !fault.empty()) {
    out.why = std::move(fault);
    return;
  }
  out.usable = true;
  out.approach_cost = q.approach * (arr == Gear::Forward ? 1.0 : config.backward_factor);
  const Cell gb = blockOfPosition(q.map, alt);
  const auto table = ws.tables->get(config, q.block_len, q.goal_h, sign(arr));
  // A bound without obstacles first: when even the free-space lattice cost (or the octile
  // distance) plus the approach cannot beat the path in hand, skip the field and the search.
  double lb = octileBlocks(q.sb, gb) * q.block_len * std::min(1.0, config.backward_factor);
  lb = std::max(
      lb, static_cast<double>(std::min(table->at(q.sb.i - gb.i, q.sb.j - gb.j, q.start_h, 0),
                                       table->at(q.sb.i - gb.i, q.sb.j - gb.j, q.start_h, 1))));
  if (lb + out.approach_cost >= q.best_total) {
    out.why = tag + "cannot be cheaper (free-space bound)";
    return;
  }
  buildQueryBlocks(q.map, q.options.blocked_blocks, q.start.position(), alt, ws.blocks);
  ws.mask.assign(ws.blocks);
  const std::size_t gcell = ws.mask.index(gb.i, gb.j);
  const std::size_t scell = ws.mask.index(q.sb.i, q.sb.j);
  const double hscale = q.block_len * std::min(1.0, config.backward_factor) * (1.0 - 1e-5);
  // With a path in hand, the field is only needed up to the cost bound (see compute()).
  const bool have = std::isfinite(q.best_total);
  const float max_key =
      have ? static_cast<float>((q.best_total - out.approach_cost) / hscale * (1.0 + 1e-6))
           : TwoQueueDistanceField::kUnreachable;
  // Without one, up to twice the start block's route length plus kFieldSlackBlocks: a path
  // costlier than that is rare, and even then the clamped field stays consistent (the search
  // stays optimal, only less guided out there). On a large site this spares the far blocks.
  ws.solver.compute(ws.mask, gcell, ws.field, max_key, scell, 2.0f, kFieldSlackBlocks);
  if (have && !(ws.field[scell] < max_key)) {
    out.why = tag + "cannot be cheaper (block distance)";
    return;
  }
  if (!(ws.field[scell] < TwoQueueDistanceField::kUnreachable)) {
    // The heuristic's distance field already proves it: no block route at all.
    out.why = tag + "goal block unreachable from the start block";
    return;
  }
  LatticePolicy pol;
  initPolicy(pol, q, gcell, gb, arr, hscale, table.get());
  // The start has no gear yet (docs/PLANNING.md): seeding both gears at g = 0 gives exactly the
  // costs of a gear-less start, since each seed's own gear pays no change.
  std::uint32_t seeds[2] = {LatticePolicy::index(scell, q.start_h, 1),
                            LatticePolicy::index(scell, q.start_h, -1)};
  const std::size_t nseeds = config.allow_backward ? 2 : 1;
  if (seeds[0] != pol.goal && seeds[nseeds - 1] != pol.goal &&
      pol.provesUnreachable(ws, seeds[0], seeds[nseeds - 1], kReverseCheckCap)) {
    out.why = tag + "the alternate goal state is a lattice dead end";
    return;
  }
  const float bound = have ? static_cast<float>(q.best_total - out.approach_cost)
                           : std::numeric_limits<float>::infinity();
  runArrival(q, pol, {seeds, nseeds}, bound, tag, out, elapsed_s);
}

// Both arrivals (or the forced one), the second with the first one's total as its bound: the
// index of the cheaper complete path, -1 when none.
int searchArrivals(LatticeQuery& q, const std::vector<Gear>& arrivals,
                   std::vector<ArrivalOutcome>& outs, const std::function<double()>& elapsed_s) {
  int best = -1;
  for (std::size_t a = 0; a < arrivals.size() && !q.stopped; ++a) {
    searchArrival(q, arrivals[a], outs[a], elapsed_s);
    if (outs[a].outcome == AStarOutcome::Found &&
        outs[a].cost + outs[a].approach_cost < q.best_total) {
      q.best_total = outs[a].cost + outs[a].approach_cost;
      best = static_cast<int>(a);
    }
  }
  return best;
}

// The paper's trivial straight path (Fig. 6) into `res` when it applies.
bool takeTrivialPath(const GridMap& grown, const SearchConfig& config, const Pose2& start,
                     const Pose2& goal, LatticePlanResult& res) {
  auto seg = trivialPath(grown, start, goal, deg2rad(config.trivial_opening_angle_deg),
                         config.allow_backward);
  if (!seg) return false;
  const double len = (goal.position() - start.position()).norm();
  res.stats.trivial = true;
  res.stats.arrival = seg->direction;
  res.stats.cost = len * (seg->direction == Gear::Forward ? 1.0 : config.backward_factor);
  res.segments.push_back(std::move(*seg));
  return true;
}

}  // namespace

LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start, const Pose2& goal, const QueryOptions& options) {
  LatticeWorkspace ws;
  return planLattice(map, config, start, goal, options, StopCondition(options.cancel), ws);
}

LatticePlanResult planLattice(const PlanningMap& map, const SearchConfig& config,
                              const Pose2& start_in, const Pose2& goal_in,
                              const QueryOptions& options, const StopCondition& stop,
                              LatticeWorkspace& workspace) {
  const auto t0 = Clock::now();
  const std::function<double()> elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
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
  if (!options.disable_trivial && takeTrivialPath(grown, config, start, goal, res))
    return finish(PlanStatus::Ok, std::string("trivial ") + toString(res.stats.arrival) + " path");

  const double block_len = map.blockLength();
  LatticeQuery q{map,
                 config,
                 options,
                 start,
                 goal,
                 workspace.scratch(),
                 block_len,
                 config.approach_distance.value_or(2.0 * block_len),
                 lattice::Costs(config, block_len),
                 lattice::nearestHeading(start.yaw),
                 lattice::nearestHeading(goal.yaw),
                 blockOfPosition(map, start.position()),
                 {}};
  q.budget.max_time_s = config.max_time_s;
  q.budget.check_interval = config.budget_check_interval;
  q.budget.stop = std::cref(stop);  // the query's stop condition, polled by the A*

  const std::vector<Gear> arrivals = options.arrival ? std::vector<Gear>{*options.arrival}
                                     : config.allow_backward
                                         ? std::vector<Gear>{Gear::Forward, Gear::Backward}
                                         : std::vector<Gear>{Gear::Forward};
  std::vector<ArrivalOutcome> outs(arrivals.size());
  const int best = searchArrivals(q, arrivals, outs, elapsed_s);
  res.stats.expansions = q.expansions;
  res.stats.workspace_bytes = q.ws.bytes();

  if (q.cancelled) return finish(PlanStatus::BudgetExhausted, "cancelled");
  std::ostringstream msg;
  for (const auto& o : outs)
    if (!o.why.empty()) msg << (msg.tellp() > 0 ? "; " : "") << o.why;
  if (best < 0) {
    if (q.stopped) return finish(PlanStatus::BudgetExhausted, msg.str());
    bool any_usable = false;
    for (const auto& o : outs) any_usable = any_usable || o.usable;
    return finish(PlanStatus::NoPath,
                  any_usable ? msg.str() : "no usable alternate goal: " + msg.str());
  }
  const ArrivalOutcome& win = outs[static_cast<std::size_t>(best)];
  const Gear arr = arrivals[static_cast<std::size_t>(best)];
  res.states = win.states;
  res.stats.cost = win.cost;
  res.stats.approach_cost = win.approach_cost;
  res.stats.arrival = arr;
  res.segments = postProcess(res.states, map.blocks(), start, goal, arr);
  std::string summary = std::string("lattice path, ") + toString(arr) + " arrival";
  if (q.stopped) summary += " (other arrival stopped by the budget: " + msg.str() + ")";
  return finish(PlanStatus::Ok, summary);
}

}  // namespace sitenav
