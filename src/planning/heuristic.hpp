#pragma once
/// \file The lattice planner's heading- and gear-aware heuristic table (the block distance
/// field it is combined with is grid/distance_field.hpp).
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "sitenav/grid/distance_field.hpp"
#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

namespace detail {
struct FreeSpaceScratch;  // heuristic.cpp: the searches' storage, reused
}

/// Heading- and gear-aware part of the heuristic (the "non-holonomic without obstacles" idea of
/// Hybrid A*): the exact lattice cost-to-go in free space from every state within `radius` blocks
/// of the goal state to it, for one goal heading, arrival gear and cost set. Obstacles only make
/// paths longer, so this is a lower bound near the goal, where the block distance field knows
/// nothing of the turns and gear changes a maneuver needs. Built once per cost set by a backward
/// Dijkstra over a window `radius + margin` blocks wide (the margin keeps every optimal free-space
/// path from the inner square inside the window; a test compares with a larger window) and
/// shared by all threads (immutable). The search covers only the half of the window on one side
/// of the goal heading's axis (the lattice is mirror-symmetric about it): ~0.1-0.2 ms a table
/// for any costs and block length (docs/BENCHMARKS.md, `BM_FreeSpaceTable`).
class FreeSpaceTable {
 public:
  static constexpr int kRadius = 10;  ///< [blocks] half side of the square the table answers
  static constexpr int kMargin = 6;   ///< [blocks] extra window beyond the radius

  /// The table for this goal heading (0..7), arrival gear (+1 / -1) and the cost terms of
  /// `config` at `block_length` [m], computed now (FreeSpaceTables keeps them for a caller). The
  /// lattice is symmetric under 90-degree rotations, so only the E and NE goal headings are
  /// computed; the others rotate.
  static std::shared_ptr<const FreeSpaceTable> get(const SearchConfig& config, double block_length,
                                                   int goal_heading, int arrival_gear);

  /// Builds a table with an explicit window margin; `use_symmetry` false computes the goal
  /// heading directly instead of rotating the E / NE table (tests).
  FreeSpaceTable(const SearchConfig& config, double block_length, int goal_heading,
                 int arrival_gear, int margin, bool use_symmetry = true);

  /// The raw table (the computed goal heading's frame), for the tests (bit for bit).
  const std::vector<float>& values() const { return *cost_; }

  /// Cost-to-go [m] of the state at block offset (dx, dy) from the goal block, heading h, gear
  /// bit gi (0 forward, 1 backward); 0 outside the radius (no information).
  float at(int dx, int dy, int h, int gi) const {
    if (dx < -kRadius || dx > kRadius || dy < -kRadius || dy > kRadius) return 0.0f;
    for (int r = 0; r < rot_; ++r) {  // into the computed table's frame: rotate by -90 degrees
      const int t = dx;
      dx = dy;
      dy = -t;
    }
    return (*cost_)[idx(dx, dy, (h - 2 * rot_ + 16) & 7, gi, kRadius)];
  }

 private:
  friend class FreeSpaceTables;
  FreeSpaceTable(std::shared_ptr<const std::vector<float>> cost, int rot)
      : cost_(std::move(cost)), rot_(rot) {}
  static std::vector<float> compute(const SearchConfig& config, double block_length,
                                    int goal_heading, int arrival_gear, int margin,
                                    detail::FreeSpaceScratch& scratch);
  static std::size_t idx(int dx, int dy, int h, int gi, int r) {
    const int side = 2 * r + 1;
    return ((static_cast<std::size_t>(dy + r) * static_cast<std::size_t>(side) +
             static_cast<std::size_t>(dx + r)) *
                8u +
            static_cast<std::size_t>(h)) *
               2u +
           static_cast<std::size_t>(gi);
  }
  std::shared_ptr<const std::vector<float>> cost_;  ///< inner square only, computed heading
  int rot_ = 0;  ///< quarter turns from the computed heading to the goal heading
};

/// The free-space tables of one owner: a Planner's workspace pool, shared by the workspaces of
/// its concurrent queries (and by its copies, withChanges), or a lone LatticeWorkspace. Each
/// (cost set, block length, goal heading parity, arrival gear) is computed when a query first
/// asks for it and kept for the next queries: a process pays only for the tables its queries
/// touch, at most four per cost set and block length (0.10-0.14 ms each warm, docs/BENCHMARKS.md).
/// Caller-owned working memory: no process-wide cache. Thread-safe: get() takes a mutex, and a
/// table is computed once even when several threads ask for it at the same time.
class FreeSpaceTables {
 public:
  FreeSpaceTables();
  ~FreeSpaceTables();
  /// As FreeSpaceTable::get, kept.
  std::shared_ptr<const FreeSpaceTable> get(const SearchConfig& config, double block_length,
                                            int goal_heading, int arrival_gear);

 private:
  using Key = std::tuple<double, double, double, double, bool, int, int>;
  std::mutex mutex_;  ///< guards tables_ and scratch_
  std::map<Key, std::shared_ptr<const std::vector<float>>> tables_;
  std::unique_ptr<detail::FreeSpaceScratch> scratch_;  ///< the searches' storage, reused
};

}  // namespace sitenav
