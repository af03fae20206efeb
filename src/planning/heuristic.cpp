#include "planning/heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "free_space_defaults.hpp"
#include "planning/lattice.hpp"

namespace sitenav {

FreeSpaceTable::FreeSpaceTable(const SearchConfig& config, double block_length, int goal_heading,
                               int arrival_gear, int margin, bool use_symmetry)
    : rot_(use_symmetry ? goal_heading / 2 : 0) {
  cost_ = std::make_shared<const std::vector<float>>(compute(
      config, block_length, use_symmetry ? goal_heading % 2 : goal_heading, arrival_gear, margin));
}

std::vector<float> FreeSpaceTable::compute(const SearchConfig& config, double block_length,
                                           int goal_heading, int arrival_gear, int margin) {
  const int R = kRadius + margin;
  const int side = 2 * R + 1;
  const std::size_t n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side) * 16u;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  const lattice::Costs costs(config, block_length);
  // The cost of each predecessor motion, by (heading reached h, its gear bit gi, turn, the
  // predecessor's gear bit pgi): 96 values instead of a cost evaluation per relaxation.
  double motion_cost[8][2][3][2];
  for (int h = 0; h < 8; ++h)
    for (int gi = 0; gi < 2; ++gi)
      for (int turn = -1; turn <= 1; ++turn)
        for (int pgi = 0; pgi < 2; ++pgi) {
          const lattice::Motion m{static_cast<std::int8_t>(gi == 0 ? 1 : -1),
                                  static_cast<std::int8_t>(turn)};
          motion_cost[h][gi][turn + 1][pgi] =
              costs.motion(pgi == 0 ? 1 : -1, m, lattice::turnHeading(h, -turn));
        }
  // Backward Dijkstra with a bucket queue (Dial): every motion costs at least `width`, so a
  // state in bucket k can only improve states in later buckets, and a bucket's states are final
  // when it is reached. Exact, and without the heap's log factor.
  const double width = block_length * std::min(1.0, costs.backward_factor);
  if (!(width > 0.0)) return {};
  const double inv_width = 1.0 / width;
  std::vector<std::vector<std::uint32_t>> buckets(1);
  const auto push = [&](std::size_t v, double dv) {
    const auto k = static_cast<std::size_t>(dv * inv_width);
    if (k >= buckets.size()) buckets.resize(k + 1);
    buckets[k].push_back(static_cast<std::uint32_t>(v));
  };
  // Block offsets of each cell of the window (no division per relaxation).
  std::vector<std::int16_t> cell_dx(static_cast<std::size_t>(side) *
                                    static_cast<std::size_t>(side)),
      cell_dy(cell_dx.size());
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      cell_dx[static_cast<std::size_t>(y) * static_cast<std::size_t>(side) +
              static_cast<std::size_t>(x)] = static_cast<std::int16_t>(x - R);
      cell_dy[static_cast<std::size_t>(y) * static_cast<std::size_t>(side) +
              static_cast<std::size_t>(x)] = static_cast<std::int16_t>(y - R);
    }
  const std::size_t g0 = idx(0, 0, goal_heading, arrival_gear > 0 ? 0 : 1, R);
  d[g0] = 0.0;
  push(g0, 0.0);
  for (std::size_t k = 0; k < buckets.size(); ++k) {
    for (std::size_t q = 0; q < buckets[k].size(); ++q) {
      const std::size_t v = buckets[k][q];
      const double dv = d[v];
      if (static_cast<std::size_t>(dv * inv_width) != k)
        continue;  // stale: improved into an earlier bucket
      const int gi = static_cast<int>(v & 1u), h = static_cast<int>((v >> 1) & 7u);
      if (gi == 1 && !config.allow_backward) continue;
      const std::size_t cell = v >> 4;
      const int dx = cell_dx[cell], dy = cell_dy[cell];
      const int g = gi == 0 ? 1 : -1;
      // v was reached by a motion of gear g into heading h from (dx, dy) - g d(h).
      const int px = dx - g * lattice::kStepX[static_cast<std::size_t>(h)];
      const int py = dy - g * lattice::kStepY[static_cast<std::size_t>(h)];
      if (px < -R || px > R || py < -R || py > R) continue;
      for (int turn = -1; turn <= 1; ++turn) {
        const int ph = lattice::turnHeading(h, -turn);
        for (int pgi = 0; pgi < (config.allow_backward ? 2 : 1); ++pgi) {
          const double nd = dv + motion_cost[h][gi][turn + 1][pgi];
          const std::size_t u = idx(px, py, ph, pgi, R);
          if (nd < d[u]) {
            d[u] = nd;
            push(u, nd);
          }
        }
      }
    }
    std::vector<std::uint32_t>().swap(buckets[k]);  // done: free it
  }
  return cropped(d, R);
}

std::vector<float> FreeSpaceTable::cropped(const std::vector<double>& d, int R) {
  const int r = kRadius;
  std::vector<float> cost(
      static_cast<std::size_t>(2 * r + 1) * static_cast<std::size_t>(2 * r + 1) * 16u, 0.0f);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      for (int h = 0; h < 8; ++h)
        for (int gi = 0; gi < 2; ++gi) {
          const double v = d[idx(dx, dy, h, gi, R)];
          // Unreachable inside the window (e.g. backward states when backward is not allowed):
          // no information rather than +inf, so the table never prunes.
          cost[idx(dx, dy, h, gi, r)] =
              std::isfinite(v) ? static_cast<float>(v * (1.0 - 1e-5)) : 0.0f;
        }
  return cost;
}

std::shared_ptr<const FreeSpaceTable> FreeSpaceTable::get(const SearchConfig& config,
                                                          double block_length, int goal_heading,
                                                          int arrival_gear) {
  return FreeSpaceTables().get(config, block_length, goal_heading, arrival_gear);
}

std::shared_ptr<const FreeSpaceTable> FreeSpaceTables::get(const SearchConfig& config,
                                                           double block_length, int goal_heading,
                                                           int arrival_gear) {
  const int parity = goal_heading & 1;
  const auto keyOf = [&](const SearchConfig& c, double length) {
    return Key{length, c.backward_factor, c.turn_cost, c.gear_change_cost, c.allow_backward,
               parity, arrival_gear};
  };
  const Key key = keyOf(config, block_length);
  // The default costs' tables were computed at build time (free_space_defaults.hpp).
  const bool precomputed = key == keyOf(SearchConfig{}, detail::kPrecomputedBlockLength);
  if (tables_.size() > 512) tables_.clear();  // many cost sets (tests sweeping them): bounded
  auto& slot = tables_[key];
  if (!slot) {
    const std::vector<float>* pre =
        precomputed ? detail::precomputedFreeSpaceTable(parity, arrival_gear) : nullptr;
    if (pre)
      slot = std::shared_ptr<const std::vector<float>>(std::shared_ptr<void>(),
                                                       pre);  // static: not owned
    else
      slot = std::make_shared<const std::vector<float>>(FreeSpaceTable::compute(
          config, block_length, parity, arrival_gear, FreeSpaceTable::kMargin));
  }
  return std::shared_ptr<const FreeSpaceTable>(new FreeSpaceTable(slot, goal_heading / 2));
}

}  // namespace sitenav
