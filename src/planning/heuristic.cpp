#include "planning/heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <queue>
#include <utility>
#include <vector>

#include "planning/lattice.hpp"

namespace sitenav {

/// The storage of the free-space searches of one owner, reused table after table: a fresh
/// process pays its pages once (a page fault costs ~8 us on the 2-core VM, about what the search
/// of a whole table costs), not once per table.
struct detail::FreeSpaceScratch {
  std::unique_ptr<double[]> d;  ///< cost-to-go per state; only the searched half is written
  std::size_t d_size = 0;
  std::vector<std::int32_t> mirror, twin;           ///< per cell (FreeSpaceSearch)
  std::vector<std::vector<std::uint32_t>> buckets;  ///< Dial's ring, empty between searches
};

namespace {

// The backward search of one free-space table over the window of radius R around the goal
// block, padded by a border of states that are never improved (d = -inf): no bounds checks, and
// each predecessor is a fixed index offset (offset_) with its motion's cost (cost_).
// The lattice is symmetric under the reflection through the goal heading's axis: it maps the goal
// state onto itself and each motion onto one of bit-identical cost (same step length, turn and
// gear), so mirror states have the same cost-to-go, bit for bit (it is the unique solution of
// d(u) = min over motions u -> v of d(v) + c, all c > 0, whatever the order of the relaxations).
// Only the states on one side of the axis (cross(axis, offset) >= 0) are searched: a predecessor
// on the other side is replaced by its mirror image (mirror_), and a state within two cells of
// the axis also relaxes the predecessors of its mirror image (twin_), which may lie on the
// searched side. Half the states, the same values as the whole window (test_heuristic.cpp).
class FreeSpaceSearch {
 public:
  FreeSpaceSearch(const SearchConfig& config, double block_length, int goal_heading, int R,
                  detail::FreeSpaceScratch& scratch);
  // The search from the goal state; false when the costs allow no bucket width.
  bool run(int arrival_gear);
  // The cost-to-go of the state at (dx, dy, lo = h * 2 + gi) [m], +inf if unreachable.
  double at(int dx, int dy, unsigned lo) const {
    const std::size_t c = cell(dx, dy);
    const std::int32_t m = mirror_[c];
    return m < 0 ? d_[c * 16 + lo] : d_[static_cast<std::size_t>(m) * 16 + mirror_lo_[lo]];
  }

 private:
  std::size_t cell(int dx, int dy) const {
    return static_cast<std::size_t>(dy + R_ + 1) * static_cast<std::size_t>(P_) +
           static_cast<std::size_t>(dx + R_ + 1);
  }
  void buildMotions(const SearchConfig& config, double block_length);
  void buildMirror(int goal_heading);
  template <bool kMirror, class Push>
  void relax(std::uint32_t v, double dv, Push& push) {
    const unsigned lo = v & 15u;
    for (int j = 0; j < count_[lo]; ++j) {
      const double nd = dv + cost_[lo][j];
      std::size_t u = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(v) + offset_[lo][j]);
      if constexpr (kMirror) {
        const std::int32_t m = mirror_[u >> 4];
        if (m >= 0) u = static_cast<std::size_t>(m) * 16u + mirror_lo_[u & 15u];
      }
      if (nd < d_[u]) {
        d_[u] = nd;
        push(static_cast<std::uint32_t>(u), nd);
      }
    }
  }
  template <class Push>
  void expand(std::uint32_t v, double dv, Push& push) {
    const std::int32_t t = twin_[v >> 4];
    if (t == kFar) return relax<false>(v, dv, push);
    relax<true>(v, dv, push);
    if (t >= 0) relax<true>(static_cast<std::uint32_t>(t) * 16u + mirror_lo_[v & 15u], dv, push);
  }
  void dial(std::uint32_t g0, std::size_t buckets);
  void dijkstra(std::uint32_t g0);

  static constexpr std::size_t kMaxBuckets = 4096;
  static constexpr std::int32_t kFar = -2;  ///< twin_: far from the axis (no mirroring)
  int R_ = 0, P_ = 0, goal_heading_ = 0;
  double width_ = 0.0, max_cost_ = 0.0;
  detail::FreeSpaceScratch& scratch_;
  double* d_ = nullptr;                   ///< scratch_.d
  const std::int32_t* mirror_ = nullptr;  ///< per cell: its mirror cell when not searched, or -1
  /// per searched cell: its mirror cell when 1-2 cells from the axis, -1 on it, kFar farther
  const std::int32_t* twin_ = nullptr;
  std::uint8_t mirror_lo_[16] = {};  ///< h * 2 + gi of the mirror image
  int count_[16] = {};
  double cost_[16][6] = {};
  std::ptrdiff_t offset_[16][6] = {};
};

FreeSpaceSearch::FreeSpaceSearch(const SearchConfig& config, double block_length, int goal_heading,
                                 int R, detail::FreeSpaceScratch& scratch)
    : R_(R), P_(2 * R + 3), goal_heading_(goal_heading), scratch_(scratch) {
  buildMotions(config, block_length);
  buildMirror(goal_heading);
  const std::size_t n = static_cast<std::size_t>(P_) * static_cast<std::size_t>(P_) * 16u;
  if (scratch.d_size < n) {
    scratch.d.reset(new double[n]);  // not initialised: the other half's pages stay untouched
    scratch.d_size = n;
  }
  d_ = scratch.d.get();
  // The searched half only: +inf inside the window, -inf on its border (never improved).
  for (int y = -R - 1; y <= R + 1; ++y)
    for (int x = -R - 1; x <= R + 1; ++x) {
      const std::size_t c = cell(x, y);
      if (mirror_[c] >= 0) continue;
      const bool border = x < -R || x > R || y < -R || y > R;
      std::fill(d_ + c * 16, d_ + c * 16 + 16,
                border ? -std::numeric_limits<double>::infinity()
                       : std::numeric_limits<double>::infinity());
    }
}

void FreeSpaceSearch::buildMotions(const SearchConfig& config, double block_length) {
  const lattice::Costs costs(config, block_length);
  width_ = block_length * std::min(1.0, costs.backward_factor);
  for (unsigned lo = 0; lo < 16; ++lo) {
    const int h = static_cast<int>(lo >> 1), gi = static_cast<int>(lo & 1u);
    const int g = gi == 0 ? 1 : -1;
    if (gi == 1 && !config.allow_backward) continue;
    // v = (cell, h, gi) was reached by a motion of gear g into heading h from cell - g d(h).
    const std::ptrdiff_t from = -g * (lattice::kStepY[static_cast<std::size_t>(h)] * P_ +
                                      lattice::kStepX[static_cast<std::size_t>(h)]);
    for (int turn = -1; turn <= 1; ++turn) {
      const int ph = lattice::turnHeading(h, -turn);
      for (int pgi = 0; pgi < (config.allow_backward ? 2 : 1); ++pgi) {
        const lattice::Motion m{static_cast<std::int8_t>(g), static_cast<std::int8_t>(turn)};
        const int j = count_[lo]++;
        cost_[lo][j] = costs.motion(pgi == 0 ? 1 : -1, m, ph);
        offset_[lo][j] = from * 16 + (ph * 2 + pgi) - static_cast<std::ptrdiff_t>(lo);
        max_cost_ = std::max(max_cost_, cost_[lo][j]);
      }
    }
  }
}

void FreeSpaceSearch::buildMirror(int goal_heading) {
  const std::size_t cells = static_cast<std::size_t>(P_) * static_cast<std::size_t>(P_);
  std::vector<std::int32_t>& mirror = scratch_.mirror;
  std::vector<std::int32_t>& twin = scratch_.twin;
  mirror.assign(cells, -1);
  twin.assign(cells, kFar);
  mirror_ = mirror.data();
  twin_ = twin.data();
  const int ax = lattice::kStepX[static_cast<std::size_t>(goal_heading)];
  const int ay = lattice::kStepY[static_cast<std::size_t>(goal_heading)];
  for (int y = -R_ - 1; y <= R_ + 1; ++y)
    for (int x = -R_ - 1; x <= R_ + 1; ++x) {
      // The reflection through the axis of heading goal_heading (at 45 * goal_heading degrees).
      const int q = goal_heading & 3;
      const int mx = q == 0 ? x : q == 1 ? y : q == 2 ? -x : -y;
      const int my = q == 0 ? -y : q == 1 ? x : q == 2 ? y : -x;
      const int side = ax * y - ay * x;  // which side of the axis; a step changes it by <= 2
      const auto m = static_cast<std::int32_t>(cell(mx, my));
      if (side < 0)
        mirror[cell(x, y)] = m;
      else if (side == 0)
        twin[cell(x, y)] = -1;
      else if (side <= 2)
        twin[cell(x, y)] = m;
    }
  for (unsigned lo = 0; lo < 16; ++lo)
    mirror_lo_[lo] = static_cast<std::uint8_t>(
        ((2 * goal_heading - static_cast<int>(lo >> 1) + 16) & 7) * 2 + static_cast<int>(lo & 1u));
}

void FreeSpaceSearch::dial(std::uint32_t g0, std::size_t nb) {
  // Dial's bucket queue: every motion costs at least width_, so a state in bucket k only
  // improves states in later buckets, at most max_cost_ / width_ ahead (a ring of nb buckets).
  const double inv_width = 1.0 / width_;
  const std::size_t mask = nb - 1;
  std::vector<std::vector<std::uint32_t>>& buckets = scratch_.buckets;  // all empty
  if (buckets.size() < nb) buckets.resize(nb);
  std::size_t pending = 1;
  buckets[0].push_back(g0);
  const auto push = [&](std::uint32_t u, double nd) {
    buckets[static_cast<std::size_t>(nd * inv_width) & mask].push_back(u);
    ++pending;
  };
  for (std::size_t k = 0; pending > 0; ++k) {
    std::vector<std::uint32_t>& b = buckets[k & mask];
    for (std::size_t q = 0; q < b.size(); ++q) {
      const std::uint32_t v = b[q];
      const double dv = d_[v];
      if (static_cast<std::size_t>(dv * inv_width) == k) expand(v, dv, push);  // else stale
    }
    pending -= b.size();
    b.clear();
  }
}

void FreeSpaceSearch::dijkstra(std::uint32_t g0) {
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  heap.push({0.0, g0});
  const auto push = [&](std::uint32_t u, double nd) { heap.push({nd, u}); };
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv == d_[v]) expand(v, dv, push);  // else stale
  }
}

bool FreeSpaceSearch::run(int arrival_gear) {
  if (!(width_ > 0.0)) return false;
  const auto g0 =
      static_cast<std::uint32_t>(cell(0, 0) * 16u + static_cast<std::size_t>(goal_heading_ * 2) +
                                 (arrival_gear > 0 ? 0u : 1u));
  d_[g0] = 0.0;
  std::size_t nb = 1;  // a power of two > max_cost_ / width_ + 2 (rounding of the bucket index)
  while (nb <= kMaxBuckets && static_cast<double>(nb) < max_cost_ / width_ + 3.0) nb <<= 1;
  if (nb <= kMaxBuckets)
    dial(g0, nb);
  else
    dijkstra(g0);  // costs far apart (a gear change of thousands of blocks): a heap instead
  return true;
}

}  // namespace

FreeSpaceTable::FreeSpaceTable(const SearchConfig& config, double block_length, int goal_heading,
                               int arrival_gear, int margin, bool use_symmetry)
    : rot_(use_symmetry ? goal_heading / 2 : 0) {
  detail::FreeSpaceScratch scratch;
  cost_ = std::make_shared<const std::vector<float>>(
      compute(config, block_length, use_symmetry ? goal_heading % 2 : goal_heading, arrival_gear,
              margin, scratch));
}

std::vector<float> FreeSpaceTable::compute(const SearchConfig& config, double block_length,
                                           int goal_heading, int arrival_gear, int margin,
                                           detail::FreeSpaceScratch& scratch) {
  FreeSpaceSearch search(config, block_length, goal_heading, kRadius + margin, scratch);
  if (!search.run(arrival_gear)) return {};
  // The inner square, in float. Unreachable inside the window (e.g. backward states when backward
  // is not allowed): no information rather than +inf, so the table never prunes.
  const int r = kRadius;
  std::vector<float> cost(
      static_cast<std::size_t>(2 * r + 1) * static_cast<std::size_t>(2 * r + 1) * 16u, 0.0f);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      for (unsigned lo = 0; lo < 16; ++lo) {
        const double v = search.at(dx, dy, lo);
        cost[idx(dx, dy, 0, 0, r) + lo] =
            std::isfinite(v) ? static_cast<float>(v * (1.0 - 1e-5)) : 0.0f;
      }
  return cost;
}

std::shared_ptr<const FreeSpaceTable> FreeSpaceTable::get(const SearchConfig& config,
                                                          double block_length, int goal_heading,
                                                          int arrival_gear) {
  return FreeSpaceTables().get(config, block_length, goal_heading, arrival_gear);
}

FreeSpaceTables::FreeSpaceTables() : scratch_(std::make_unique<detail::FreeSpaceScratch>()) {}
FreeSpaceTables::~FreeSpaceTables() = default;

std::shared_ptr<const FreeSpaceTable> FreeSpaceTables::get(const SearchConfig& config,
                                                           double block_length, int goal_heading,
                                                           int arrival_gear) {
  const int parity = goal_heading & 1;
  const Key key{block_length,          config.backward_factor,
                config.turn_cost,      config.gear_change_cost,
                config.allow_backward, parity,
                arrival_gear};
  std::shared_ptr<const std::vector<float>> table;
  {
    // Computed under the lock: a thread asking for a table another is computing waits for it
    // (one computation, ~0.1 ms) instead of computing it again.
    const std::lock_guard<std::mutex> lock(mutex_);
    if (tables_.size() > 512) tables_.clear();  // many cost sets (tests sweeping them): bounded
    std::shared_ptr<const std::vector<float>>& slot = tables_[key];
    if (!slot)
      slot = std::make_shared<const std::vector<float>>(FreeSpaceTable::compute(
          config, block_length, parity, arrival_gear, FreeSpaceTable::kMargin, *scratch_));
    table = slot;
  }
  return std::shared_ptr<const FreeSpaceTable>(
      new FreeSpaceTable(std::move(table), goal_heading / 2));
}

}  // namespace sitenav
