#pragma once
/// \file The lattice planner's obstacle-aware heuristic: the exact 8-connected route length
/// (moves 1 and sqrt 2, no corner cutting) from the goal block to every block, on a padded
/// free mask (one blocked block of border on every side, so no bounds checks).
///
/// Same field as RouteSearch::distanceField (a test keeps them equal), computed differently:
/// with only two edge weights, Dijkstra needs no heap. Popped keys never decrease, so the keys
/// pushed along orthogonal moves (key + 1) and along diagonal moves (key + sqrt 2) each arrive in
/// non-decreasing order: two FIFO queues replace the priority queue, O(1) per operation.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/padded_mask.hpp"

namespace sitenav {

/// Reusable exact distance-field solver (two-queue Dijkstra). Not thread-safe: one per thread.
class TwoQueueDistanceField {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  /// Distances [cells] from `source` (padded index) to every padded cell of `mask`, into `out`
  /// (resized to mask.size(); kUnreachable where no route exists and on occupied cells).
  /// Returns the number of cells settled.
  ///
  /// With a finite `max_key` the sweep stops once every cell closer than max_key is settled and
  /// every other cell (unreached, farther, or unreachable) is set to max_key: still a lower bound
  /// of its distance and still consistent, and a search with a cost bound below max_key * scale
  /// prunes those cells anyway. Used for the second alternate goal, whose search has the first
  /// path's cost as a bound.
  ///
  /// With `until` (a padded index), once that cell is settled at distance d the sweep goes on
  /// only to max_key = min(max_key, until_scale * d + until_extra), the same bound as above: a
  /// search from `until` whose cost stays below that never needs the rest. An unreachable
  /// `until` settles everything reachable, as without it.
  std::size_t compute(const PaddedMask& mask, std::size_t source, std::vector<float>& out,
                      float max_key = kUnreachable, std::size_t until = kNoCell,
                      float until_scale = 1.0f, float until_extra = 0.0f);
  static constexpr std::size_t kNoCell = std::numeric_limits<std::size_t>::max();

 private:
  struct Entry {
    float key;
    std::uint32_t cell;
  };
  std::vector<Entry> orth_;
  std::vector<Entry> diag_;
};

}  // namespace sitenav

#include <memory>

#include "sitenav/planning/planner_config.hpp"

namespace sitenav {

/// Heading- and gear-aware part of the heuristic (the "non-holonomic without obstacles" idea of
/// Hybrid A*): the exact lattice cost-to-go in free space from every state within `radius` blocks
/// of the goal state to it, for one goal heading, arrival gear and cost set. Obstacles only make
/// paths longer, so this is a lower bound near the goal, where the block distance field knows
/// nothing of the turns and gear changes a maneuver needs. Built once per cost set by a backward
/// Dijkstra over a window `radius + margin` blocks wide (the margin keeps every optimal free-space
/// path from the inner square inside the window; a test compares with a larger window) and
/// shared by all threads (immutable).
class FreeSpaceTable {
 public:
  static constexpr int kRadius = 10;  ///< [blocks] half side of the square the table answers
  static constexpr int kMargin = 6;   ///< [blocks] extra window beyond the radius

  /// The table for this goal heading (0..7), arrival gear (+1 / -1) and the cost terms of
  /// `config` at `block_length` [m]; cached (thread-safe). The lattice is symmetric under
  /// 90-degree rotations, so only the E and NE goal headings are computed; the others rotate.
  static std::shared_ptr<const FreeSpaceTable> get(const SearchConfig& config, double block_length,
                                                   int goal_heading, int arrival_gear);

  /// Builds a table with an explicit window margin; `use_symmetry` false computes the goal
  /// heading directly instead of rotating the E / NE table (tests).
  FreeSpaceTable(const SearchConfig& config, double block_length, int goal_heading,
                 int arrival_gear, int margin, bool use_symmetry = true);

  /// The raw table (the computed E or NE goal heading's frame), for the build-time
  /// precomputation of the default tables (tools/gen_free_space_tables.cpp).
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
  FreeSpaceTable(std::shared_ptr<const std::vector<float>> cost, int rot)
      : cost_(std::move(cost)), rot_(rot) {}
  static std::vector<float> compute(const SearchConfig& config, double block_length,
                                    int goal_heading, int arrival_gear, int margin);
  // The window of radius kRadius of a table `d` computed on radius R (kRadius + margin).
  static std::vector<float> cropped(const std::vector<double>& d, int R);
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

}  // namespace sitenav
