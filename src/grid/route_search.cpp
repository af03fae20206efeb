#include "sitenav/grid/route_search.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <span>

#include "grid/astar.hpp"

namespace sitenav {

const char* toString(RouteStatus s) {
  switch (s) {
    case RouteStatus::Ok:
      return "ok";
    case RouteStatus::StartOccupied:
      return "start_occupied";
    case RouteStatus::GoalOccupied:
      return "goal_occupied";
    case RouteStatus::Unreachable:
      return "unreachable";
  }
  return "unknown";
}

namespace {
constexpr double kSqrt2 = 1.41421356237309504880;

double octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  return dx > dy ? dx + (kSqrt2 - 1.0) * dy : dy + (kSqrt2 - 1.0) * dx;
}

inline bool testBit(const std::uint64_t* words, int bit) {
  return (words[bit >> 6] >> (bit & 63)) & 1u;
}
inline void setBit(std::uint64_t* words, int bit) {
  words[bit >> 6] |= std::uint64_t{1} << (bit & 63);
}

/// Scans a line of free bits `c` from bit `s` towards higher bits for the first bit t > s that
/// is blocked or has a forced neighbour: a side line (`a` or `b`) free at t but blocked at t-1.
/// With no corner cutting that is exactly where a route may leave the line sideways and no
/// other route of equal length could have done so earlier (the jump point condition).
/// The blocked border guarantees a stop inside the words.
inline int scanUp(const std::uint64_t* c, const std::uint64_t* a, const std::uint64_t* b, int s) {
  int k = (s + 1) >> 6;
  std::uint64_t mask = ~std::uint64_t{0} << ((s + 1) & 63);
  for (;; ++k, mask = ~std::uint64_t{0}) {
    const std::uint64_t a_prev = (a[k] << 1) | (k > 0 ? a[k - 1] >> 63 : 0);
    const std::uint64_t b_prev = (b[k] << 1) | (k > 0 ? b[k - 1] >> 63 : 0);
    const std::uint64_t stop = (~c[k] | (a[k] & ~a_prev) | (b[k] & ~b_prev)) & mask;
    if (stop) return (k << 6) + std::countr_zero(stop);
  }
}

/// The mirror of scanUp: the first bit t < s (towards lower bits) blocked or with a side line
/// free at t but blocked at t+1. `words` = words per line.
inline int scanDown(const std::uint64_t* c, const std::uint64_t* a, const std::uint64_t* b, int s,
                    int words) {
  int k = (s - 1) >> 6;
  std::uint64_t mask = ~std::uint64_t{0} >> (63 - ((s - 1) & 63));
  for (;; --k, mask = ~std::uint64_t{0}) {
    const std::uint64_t a_next = (a[k] >> 1) | (k + 1 < words ? a[k + 1] << 63 : 0);
    const std::uint64_t b_next = (b[k] >> 1) | (k + 1 < words ? b[k + 1] << 63 : 0);
    const std::uint64_t stop = (~c[k] | (a[k] & ~a_next) | (b[k] & ~b_next)) & mask;
    if (stop) return (k << 6) + 63 - std::countl_zero(stop);
  }
}
}  // namespace

double octileDistance(Cell a, Cell b) { return octile(a.i - b.i, a.j - b.j); }

namespace {
// Double costs and std::push_heap / std::pop_heap, as the route search had them before it ran on
// the generic A* (same lengths, cells and expansions).
using JumpAStar = BasicAStarWorkspace<double, OpenList::StdHeap>;
}  // namespace

/// The generic A*'s workspace and the jump points of the last route.
struct detail::RouteScratch {
  JumpAStar astar;
  std::vector<std::uint32_t> jump_points;  ///< start ... goal
};

RouteSearch::RouteSearch(const GridMap& map)
    : map_(&map), scratch_(std::make_unique<detail::RouteScratch>()) {}
RouteSearch::~RouteSearch() = default;
RouteSearch::RouteSearch(RouteSearch&&) noexcept = default;
RouteSearch& RouteSearch::operator=(RouteSearch&&) noexcept = default;

// --- the distance field (the one solver, grid/distance_field.hpp) ----------------------------

std::size_t RouteSearch::distanceField(Cell source, std::vector<float>& out) {
  const GridMap& m = *map_;
  out.assign(m.cellCount(), kUnreachable);
  if (m.occupied(source)) return 0;
  mask_.assign(m);
  const std::size_t settled = solver_.compute(mask_, mask_.index(source.i, source.j), padded_dist_);
  const int w = m.width();
  for (int j = 0; j < m.height(); ++j)
    std::memcpy(&out[static_cast<std::size_t>(j) * static_cast<std::size_t>(w)],
                &padded_dist_[mask_.index(0, j)], static_cast<std::size_t>(w) * sizeof(float));
  return settled;
}

// --- jump point search --------------------------------------------------------------------------

struct RouteSearch::Jump {
  bool found = false;
  int x = 0, y = 0;
  int steps = 0;  ///< moves from the origin along the jump direction
};

void RouteSearch::prepareJumpPoints() {
  const GridMap& m = *map_;
  const int w = m.width(), h = m.height();
  if (w == snap_w_ && h == snap_h_ && snapshot_.size() == m.cellCount() &&
      (m.cellCount() == 0 || std::memcmp(snapshot_.data(), m.data().data(), m.cellCount()) == 0))
    return;
  snap_w_ = w;
  snap_h_ = h;
  snapshot_ = m.data();
  row_words_ = (w + 2 + 63) / 64;
  col_words_ = (h + 2 + 63) / 64;
  rows_.assign(static_cast<std::size_t>(row_words_) * static_cast<std::size_t>(h + 2), 0);
  cols_.assign(static_cast<std::size_t>(col_words_) * static_cast<std::size_t>(w + 2), 0);
  for (int y = 0; y < h; ++y) {
    std::uint64_t* row =
        &rows_[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(row_words_)];
    const std::uint8_t* src = &snapshot_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
    for (int x = 0; x < w; ++x) {
      if (src[x]) continue;
      setBit(row, x + 1);
      setBit(&cols_[static_cast<std::size_t>(x + 1) * static_cast<std::size_t>(col_words_)], y + 1);
    }
  }
}

bool RouteSearch::freeCell(int x, int y) const {
  // Rows cover x, y in [-1, width] x [-1, height]; callers stay within one step of the map.
  return testBit(&rows_[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(row_words_)],
                 x + 1);
}

RouteSearch::Jump RouteSearch::jumpStraight(int x, int y, int dx, int dy, Cell goal) const {
  Jump j;
  if (dy == 0) {
    const std::size_t rw = static_cast<std::size_t>(row_words_);
    const std::uint64_t* c = &rows_[static_cast<std::size_t>(y + 1) * rw];
    const std::uint64_t* a = c + rw;  // row y + 1
    const std::uint64_t* b = c - rw;  // row y - 1
    const int s = x + 1;
    if (dx > 0) {
      const int t = scanUp(c, a, b, s);
      if (goal.j == y && goal.i + 1 > s && goal.i + 1 <= t)
        return {true, goal.i, y, goal.i + 1 - s};
      if (testBit(c, t)) return {true, t - 1, y, t - s};
    } else {
      const int t = scanDown(c, a, b, s, row_words_);
      if (goal.j == y && goal.i + 1 < s && goal.i + 1 >= t)
        return {true, goal.i, y, s - goal.i - 1};
      if (testBit(c, t)) return {true, t - 1, y, s - t};
    }
  } else {
    const std::size_t cw = static_cast<std::size_t>(col_words_);
    const std::uint64_t* c = &cols_[static_cast<std::size_t>(x + 1) * cw];
    const std::uint64_t* a = c + cw;  // column x + 1
    const std::uint64_t* b = c - cw;  // column x - 1
    const int s = y + 1;
    if (dy > 0) {
      const int t = scanUp(c, a, b, s);
      if (goal.i == x && goal.j + 1 > s && goal.j + 1 <= t)
        return {true, x, goal.j, goal.j + 1 - s};
      if (testBit(c, t)) return {true, x, t - 1, t - s};
    } else {
      const int t = scanDown(c, a, b, s, col_words_);
      if (goal.i == x && goal.j + 1 < s && goal.j + 1 >= t)
        return {true, x, goal.j, s - goal.j - 1};
      if (testBit(c, t)) return {true, x, t - 1, s - t};
    }
  }
  return j;
}

RouteSearch::Jump RouteSearch::jumpDiagonal(int x, int y, int dx, int dy, Cell goal) const {
  int steps = 0;
  // No corner cutting: each diagonal step needs both orthogonal neighbours free.
  while (freeCell(x + dx, y) && freeCell(x, y + dy) && freeCell(x + dx, y + dy)) {
    x += dx;
    y += dy;
    ++steps;
    if (x == goal.i && y == goal.j) return {true, x, y, steps};
    // A diagonal cell is a jump point when a straight jump along either component finds one.
    if (jumpStraight(x, y, dx, 0, goal).found || jumpStraight(x, y, 0, dy, goal).found)
      return {true, x, y, steps};
  }
  return {};
}

// The directions worth searching from (ux, uy), reached from parent cell p (p itself: the
// start), by the pruning rules of jump point search without corner cutting: never straight
// back. Writes them to `dirs`; returns how many.
int RouteSearch::searchDirections(int ux, int uy, std::uint32_t p, int (&dirs)[8][2]) const {
  int nd = 0;
  const int w = map_->width();
  const std::uint32_t u = static_cast<std::uint32_t>(uy) * static_cast<std::uint32_t>(w) +
                          static_cast<std::uint32_t>(ux);
  auto add = [&](int dx, int dy) {
    dirs[nd][0] = dx;
    dirs[nd][1] = dy;
    ++nd;
  };
  const bool e = freeCell(ux + 1, uy), wv = freeCell(ux - 1, uy), n = freeCell(ux, uy + 1),
             so = freeCell(ux, uy - 1);
  auto diagOk = [&](int dx, int dy) {
    return (dx > 0 ? e : wv) && (dy > 0 ? n : so) && freeCell(ux + dx, uy + dy);
  };
  if (p == u) {
    if (e) add(1, 0);
    if (wv) add(-1, 0);
    if (n) add(0, 1);
    if (so) add(0, -1);
    for (int dx : {1, -1})
      for (int dy : {1, -1})
        if (diagOk(dx, dy)) add(dx, dy);
  } else {
    const int px = static_cast<int>(p % static_cast<std::uint32_t>(w)),
              py = static_cast<int>(p / static_cast<std::uint32_t>(w));
    const int dx = (ux > px) - (ux < px), dy = (uy > py) - (uy < py);
    if (dx != 0 && dy != 0) {
      if (dx > 0 ? e : wv) add(dx, 0);
      if (dy > 0 ? n : so) add(0, dy);
      if (diagOk(dx, dy)) add(dx, dy);
    } else if (dx != 0) {
      if (dx > 0 ? e : wv) add(dx, 0);
      if (n) add(0, 1);
      if (so) add(0, -1);
      if (diagOk(dx, 1)) add(dx, 1);
      if (diagOk(dx, -1)) add(dx, -1);
    } else {
      if (dy > 0 ? n : so) add(0, dy);
      if (e) add(1, 0);
      if (wv) add(-1, 0);
      if (diagOk(1, dy)) add(1, dy);
      if (diagOk(-1, dy)) add(-1, dy);
    }
  }
  return nd;
}

// Jump point search as a node policy of the generic A*: the states are the cells (row-major),
// the successors of a cell its jump points in the directions the pruning rules keep (from the
// parent the A* recorded), each at its octile cost.
struct RouteSearch::JumpPolicy {
  const RouteSearch& rs;
  const JumpAStar& ws;
  Cell goal;
  std::uint32_t target;
  std::uint32_t width;

  std::size_t stateCount() const { return rs.map_->cellCount(); }
  double heuristic(std::uint32_t s) const {
    return octile(static_cast<int>(s % width) - goal.i, static_cast<int>(s / width) - goal.j);
  }
  bool isGoal(std::uint32_t s) const { return s == target; }
  // Inlined into the A*'s loop: out of line, the routes took 0.9 % more instructions (callgrind,
  // `sitenav route --scen` on Berlin_0_256).
  template <class Emit>
  [[gnu::always_inline]] inline void expand(std::uint32_t u, Emit&& emit) const {
    const int ux = static_cast<int>(u % width), uy = static_cast<int>(u / width);
    const std::uint32_t p = ws.parent(u);
    int dirs[8][2];
    const int nd = rs.searchDirections(ux, uy, p == ws.kNone ? u : p, dirs);
    for (int k = 0; k < nd; ++k) {
      const int dx = dirs[k][0], dy = dirs[k][1];
      const bool diagonal = dx != 0 && dy != 0;
      const Jump j =
          diagonal ? rs.jumpDiagonal(ux, uy, dx, dy, goal) : rs.jumpStraight(ux, uy, dx, dy, goal);
      if (!j.found) continue;
      emit(static_cast<std::uint32_t>(j.y) * width + static_cast<std::uint32_t>(j.x),
           j.steps * (diagonal ? kSqrt2 : 1.0), [&] { return octile(j.x - goal.i, j.y - goal.j); });
    }
  }
};

// The cells from the start to `t`: jump points joined by straight or diagonal runs, each cell.
void RouteSearch::unrollPath(std::uint32_t t, std::vector<Cell>& cells) {
  std::vector<std::uint32_t>& jumps = scratch_->jump_points;
  scratch_->astar.extractPath(t, jumps);
  const auto w = static_cast<std::uint32_t>(map_->width());
  int x = static_cast<int>(jumps.front() % w), y = static_cast<int>(jumps.front() / w);
  cells.push_back({x, y});
  for (std::size_t k = 1; k < jumps.size(); ++k) {
    const int nx = static_cast<int>(jumps[k] % w), ny = static_cast<int>(jumps[k] / w);
    const int dx = (nx > x) - (nx < x), dy = (ny > y) - (ny < y);
    while (x != nx || y != ny) {
      x += dx;
      y += dy;
      cells.push_back({x, y});
    }
  }
}

RouteResult RouteSearch::findPath(Cell start, Cell goal) {
  RouteResult res;
  const GridMap& m = *map_;
  if (m.occupied(start)) {
    res.status = RouteStatus::StartOccupied;
    return res;
  }
  if (m.occupied(goal)) {
    res.status = RouteStatus::GoalOccupied;
    return res;
  }
  prepareJumpPoints();
  const auto w = static_cast<std::uint32_t>(m.width());
  const std::uint32_t s =
      static_cast<std::uint32_t>(start.j) * w + static_cast<std::uint32_t>(start.i);
  const std::uint32_t t =
      static_cast<std::uint32_t>(goal.j) * w + static_cast<std::uint32_t>(goal.i);
  JumpAStar& astar = scratch_->astar;
  const JumpPolicy policy{*this, astar, goal, t, w};
  const auto ar = astar.search(policy, std::span<const std::uint32_t>(&s, 1), AStarBudget{});
  res.expansions = ar.expansions;
  if (ar.outcome != AStarOutcome::Found) {
    res.status = RouteStatus::Unreachable;
    return res;
  }
  ++res.expansions;  // the goal, taken from the open list too
  res.status = RouteStatus::Ok;
  res.length = ar.cost;
  unrollPath(t, res.cells);
  return res;
}

}  // namespace sitenav
