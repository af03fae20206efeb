#pragma once
/// \file The one exact distance-field solver of the grid searches: the 8-connected route length
/// (moves 1 and sqrt 2, no corner cutting) from a source cell to every cell, on a padded
/// free mask (one blocked block of border on every side, so no bounds checks).
///
/// RouteSearch::distanceField, the lattice's heuristic and the hybrid search's route field all
/// use it. With only two edge weights, Dijkstra needs no heap. Popped keys never decrease, so the
/// keys pushed along orthogonal moves (key + 1) and along diagonal moves (key + sqrt 2) each arrive
/// in non-decreasing order: two FIFO queues replace the priority queue, O(1) per operation.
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
