#pragma once
/// \file Holonomic 8-connected shortest routes on any GridMap (fine map or block map).
/// Moves cost 1 and sqrt(2) (in cells); a diagonal move needs both orthogonal neighbours free
/// (no corner cutting). Also the lattice planner's obstacle-aware heuristic (distance field).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "sitenav/grid/distance_field.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/padded_mask.hpp"

namespace sitenav {

enum class RouteStatus { Ok, StartOccupied, GoalOccupied, Unreachable };
const char* toString(RouteStatus s);

struct RouteResult {
  RouteStatus status = RouteStatus::Unreachable;
  std::vector<Cell> cells;     ///< start ... goal (empty unless Ok)
  double length = 0.0;         ///< [cells] sum of move costs
  std::size_t expansions = 0;  ///< nodes taken from the open list
  explicit operator bool() const { return status == RouteStatus::Ok; }
};

namespace detail {
struct RouteScratch;  // route_search.cpp: the generic A*'s workspace and the jump points
}

/// Reusable search over one grid. Holds a pointer to the map (which must outlive it) and
/// scratch buffers sized once, so repeated queries do not allocate. Not thread-safe: use one
/// RouteSearch per thread. Movable, not copyable.
class RouteSearch {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  explicit RouteSearch(const GridMap& map);
  ~RouteSearch();
  RouteSearch(RouteSearch&&) noexcept;
  RouteSearch& operator=(RouteSearch&&) noexcept;

  /// Optimal point-to-point route: A* with the octile heuristic over jump points (Harabor &
  /// Grastien's jump point search, in its no-corner-cutting form, with bit-parallel straight
  /// jumps), run as a node policy on the generic A* (grid/astar.hpp). `expansions` counts
  /// expanded jump points, the goal included; `cells` lists every cell of the route.
  /// Reads the map's current cells (a changed map is picked up at the next call).
  RouteResult findPath(Cell start, Cell goal);

  /// Dijkstra from `source`: `out[map.index(i, j)]` = route length in cells to every cell,
  /// kUnreachable where no route exists (and on occupied cells). Returns the cells settled.
  /// The one exact solver of the grid searches (TwoQueueDistanceField, grid/distance_field.hpp),
  /// exact up to float rounding of the sums.
  std::size_t distanceField(Cell source, std::vector<float>& out);

  const GridMap& map() const { return *map_; }

 private:
  struct Jump;
  struct JumpPolicy;

  /// (Re)builds the jump-point bit rows/columns when the map's cells changed since the last call
  /// (a caller may edit the map it searches between queries).
  void prepareJumpPoints();
  bool freeCell(int x, int y) const;
  Jump jumpStraight(int x, int y, int dx, int dy, Cell goal) const;
  Jump jumpDiagonal(int x, int y, int dx, int dy, Cell goal) const;
  int searchDirections(int ux, int uy, std::uint32_t parent, int (&dirs)[8][2]) const;
  void unrollPath(std::uint32_t goal, std::vector<Cell>& cells);

  const GridMap* map_;
  // Jump point search (findPath): free cells as bits, rows (bit x+1) and columns (bit y+1),
  // with a blocked border, so a straight jump scans 64 cells per step.
  int snap_w_ = -1, snap_h_ = -1;
  std::vector<std::uint8_t> snapshot_;  ///< the cells the bit sets were built from
  std::vector<std::uint64_t> rows_, cols_;
  int row_words_ = 0, col_words_ = 0;
  std::unique_ptr<detail::RouteScratch> scratch_;
  // distanceField: the padded free mask, its distances and the solver.
  PaddedMask mask_;
  std::vector<float> padded_dist_;
  TwoQueueDistanceField solver_;
};

/// Octile distance between two cells (the admissible heuristic of the 8-connected grid).
double octileDistance(Cell a, Cell b);

}  // namespace sitenav
