#pragma once
/// \file Holonomic 8-connected shortest routes on any GridMap (fine map or block map).
/// Moves cost 1 and sqrt(2) (in cells); a diagonal move needs both orthogonal neighbours free
/// (no corner cutting). Also the lattice planner's obstacle-aware heuristic (distance field).
#include <cstddef>
#include <limits>
#include <vector>

#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

enum class RouteStatus { Ok, StartOccupied, GoalOccupied, Unreachable };
const char* toString(RouteStatus s);

struct RouteResult {
  RouteStatus status = RouteStatus::Unreachable;
  std::vector<Cell> cells;       ///< start ... goal (empty unless Ok)
  double length = 0.0;           ///< [cells] sum of move costs
  std::size_t expansions = 0;    ///< nodes taken from the open list
  explicit operator bool() const { return status == RouteStatus::Ok; }
};

/// Reusable search over one grid. Holds a pointer to the map (which must outlive it) and
/// scratch buffers sized once, so repeated queries do not allocate. Not thread-safe: use one
/// RouteSearch per thread.
class RouteSearch {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  explicit RouteSearch(const GridMap& map);

  /// Optimal point-to-point route (A* with the octile heuristic).
  RouteResult findPath(Cell start, Cell goal);

  /// Dijkstra from `source`: `out[map.index(i, j)]` = route length in cells to every cell,
  /// kUnreachable where no route exists (and on occupied cells). Returns the expansions.
  std::size_t distanceField(Cell source, std::vector<float>& out);

  const GridMap& map() const { return *map_; }

 private:
  const GridMap* map_;
  std::vector<float> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_stamp_ = 0;
  std::vector<std::pair<float, std::uint32_t>> heap_;
};

/// Octile distance between two cells (the admissible heuristic of the 8-connected grid).
double octileDistance(Cell a, Cell b);

}  // namespace sitenav
