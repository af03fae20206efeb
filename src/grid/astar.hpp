#pragma once
/// \file The one generic A* of the grid searches, over a dense state index and templated on a
/// node policy (the idea of nav2_smac_planner: search apart from the problem). The policy
/// supplies neighbours with edge costs, the heuristic and the goal test; this file supplies the
/// open list (f, then the larger g first; two heap kinds, see OpenList), the g-values and parents,
/// the budgets (expansions, time and a stop predicate, checked every N expansions) and path
/// extraction. Storage lives in a reusable workspace owned by the caller (no thread_local, no
/// global cache): after the first query on a given state count nothing is allocated per query or
/// per expansion (generation stamps replace clearing). Users: the route search's jump points
/// (grid/route_search.cpp, cost type double) and the lattice planner (planning/lattice_planner.cpp,
/// float), which passes its query's StopCondition as the stop predicate.
///
/// Policy requirements (all const), with Cost the workspace's cost type:
///   std::size_t stateCount();                         // dense index range [0, n)
///   Cost heuristic(std::uint32_t s);                  // admissible; +inf = goal unreachable
///   bool isGoal(std::uint32_t s);
///   template <class Emit> void expand(std::uint32_t s, Emit&& emit);  // emit(succ, cost >= 0)
/// A policy that can compute a successor's heuristic more cheaply than heuristic(succ) may pass
/// a callable for it, emit(succ, cost, h_of) with h_of() == heuristic(succ), called only when the
/// successor is queued (the jump point search does: its jumps end at known coordinates, which
/// spares a division per successor; with both, its routes took 0.1 % more instructions than its
/// own loop did, callgrind, `sitenav route --scen` on NewYork_1_512).
/// A policy may read the workspace it runs on (e.g. parent(s) of the state being expanded, as
/// the jump point search does to prune directions).
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace sitenav {

enum class AStarOutcome {
  Found,            ///< goal reached; cost is optimal when the heuristic is admissible
  NoPath,           ///< open list exhausted (within the cost bound, when one was given)
  BudgetExhausted,  ///< max expansions or max time reached
  Cancelled,        ///< the cancel hook returned true
};

inline const char* toString(AStarOutcome o) {
  switch (o) {
    case AStarOutcome::Found:
      return "found";
    case AStarOutcome::NoPath:
      return "no_path";
    case AStarOutcome::BudgetExhausted:
      return "budget_exhausted";
    case AStarOutcome::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

/// Limits of one search. The time and stop checks run every `check_interval` expansions.
struct AStarBudget {
  std::size_t max_expansions = std::numeric_limits<std::size_t>::max();
  double max_time_s = std::numeric_limits<double>::infinity();  ///< [s] the search's own budget
  std::size_t check_interval = 1024;
  /// Optional stop predicate (planning passes its query's StopCondition); true = stop
  /// (Cancelled). Called only every `check_interval` expansions, so a std::function costs
  /// nothing measurable.
  std::function<bool()> stop;
  /// Time already spent elsewhere in the same query [s] (counts against max_time_s).
  double elapsed_before_s = 0.0;
};

template <class Cost>
struct BasicAStarResult {
  AStarOutcome outcome = AStarOutcome::NoPath;
  std::uint32_t goal = 0;      ///< the goal state reached (valid when Found)
  Cost cost = 0;               ///< g of the goal (valid when Found)
  std::size_t expansions = 0;  ///< states expanded (the goal and stale entries not counted)
};
using AStarResult = BasicAStarResult<float>;

/// The open list's binary heap. Both kinds order by f, then the larger g; they differ only in
/// which of several entries equal in f and g comes first (a sift-down that stops early versus
/// std::pop_heap's hole to a leaf). Each search keeps the kind its recorded results came from
/// (issue 25: behaviour unchanged, the route search's expansions and cells included): the
/// lattice the sift-down, the route search std::push_heap / std::pop_heap.
enum class OpenList { SiftDown, StdHeap };

/// Reusable search storage for one thread, for edge costs of type `Cost` (float or double).
/// 12 bytes per state plus the open list for float.
template <class Cost, OpenList kOpen = OpenList::SiftDown>
class BasicAStarWorkspace {
 public:
  using Result = BasicAStarResult<Cost>;
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  /// Makes room for `n` states (keeps the storage when it is large enough) and starts a new
  /// generation, which logically resets every g-value to +inf in O(1).
  void reset(std::size_t n) {
    if (nodes_.size() < n) nodes_.resize(n, Node{0.0f, kNone, 0});
    if (++stamp_ == 0) {  // wrapped: clear once every 2^32 queries
      for (auto& nd : nodes_) nd.stamp = 0;
      stamp_ = 1;
    }
    heap_.clear();
  }

  bool reached(std::uint32_t s) const { return nodes_[s].stamp == stamp_; }
  Cost g(std::uint32_t s) const {
    return reached(s) ? nodes_[s].g : std::numeric_limits<Cost>::infinity();
  }
  std::uint32_t parent(std::uint32_t s) const { return reached(s) ? nodes_[s].parent : kNone; }

  /// The states from a start to `goal` (inclusive), in driving order. \pre reached(goal)
  void extractPath(std::uint32_t goal, std::vector<std::uint32_t>& out) const {
    out.clear();
    for (std::uint32_t s = goal; s != kNone; s = nodes_[s].parent) out.push_back(s);
    for (std::size_t a = 0, b = out.size() - 1; a < b; ++a, --b) std::swap(out[a], out[b]);
  }

  /// Bytes currently held (for the memory estimate of a query).
  std::size_t bytes() const {
    return nodes_.capacity() * sizeof(Node) + heap_.capacity() * sizeof(Entry);
  }

  /// A* from every state in `starts` (all at g = 0) to the first goal state taken from the
  /// open list. States whose f = g + h reaches `cost_bound` are pruned (used to stop a second
  /// search as soon as it cannot beat a path already found). A state is re-opened when a
  /// cheaper g is found, so the result stays optimal for an admissible heuristic even when float
  /// rounding makes it marginally inconsistent.
  template <class Policy>
  Result search(const Policy& policy, std::span<const std::uint32_t> starts,
                const AStarBudget& budget, Cost cost_bound = std::numeric_limits<Cost>::infinity());

 private:
  struct Node {
    Cost g;
    std::uint32_t parent;
    std::uint32_t stamp;
  };
  struct Entry {
    Cost f;
    Cost g;
    std::uint32_t s;
  };
  // Min-heap on f; on equal f the larger g first (deeper states finish ties faster).
  static bool before(const Entry& a, const Entry& b) {
    return a.f < b.f || (a.f == b.f && a.g > b.g);
  }
  struct Worse {  // std::push_heap's order (a function object, so that it inlines)
    bool operator()(const Entry& a, const Entry& b) const { return before(b, a); }
  };
  void push(const Entry& e) {
    heap_.push_back(e);
    if constexpr (kOpen == OpenList::StdHeap) {
      std::push_heap(heap_.begin(), heap_.end(), Worse{});
      return;
    }
    std::size_t i = heap_.size() - 1;
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!before(heap_[i], heap_[p])) break;
      std::swap(heap_[i], heap_[p]);
      i = p;
    }
  }
  Entry pop() {
    if constexpr (kOpen == OpenList::StdHeap) {
      std::pop_heap(heap_.begin(), heap_.end(), Worse{});
      const Entry top = heap_.back();
      heap_.pop_back();
      return top;
    }
    const Entry top = heap_.front();
    heap_.front() = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    std::size_t i = 0;
    for (;;) {
      const std::size_t l = 2 * i + 1;
      if (l >= n) break;
      std::size_t m = l;
      if (l + 1 < n && before(heap_[l + 1], heap_[l])) m = l + 1;
      if (!before(heap_[m], heap_[i])) break;
      std::swap(heap_[m], heap_[i]);
      i = m;
    }
    return top;
  }

  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::uint32_t stamp_ = 0;
};

using AStarWorkspace = BasicAStarWorkspace<float>;

template <class Cost, OpenList kOpen>
template <class Policy>
BasicAStarResult<Cost> BasicAStarWorkspace<Cost, kOpen>::search(
    const Policy& policy, std::span<const std::uint32_t> starts, const AStarBudget& budget,
    Cost cost_bound) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Result res;
  reset(policy.stateCount());
  for (const std::uint32_t s : starts) {
    const Cost h = policy.heuristic(s);
    if (!(h < cost_bound)) continue;  // also drops h = +inf (goal unreachable from s)
    auto& nd = nodes_[s];
    if (nd.stamp == stamp_) continue;  // duplicate start
    nd = {Cost{0}, kNone, stamp_};
    push({h, Cost{0}, s});
  }
  const std::size_t interval = budget.check_interval == 0 ? 1 : budget.check_interval;
  const std::size_t max_expansions = budget.max_expansions;  // (kept in a register)
  std::size_t until_check = interval;
  while (!heap_.empty()) {
    const auto e = pop();
    if (e.g > nodes_[e.s].g) continue;  // stale entry: a cheaper copy was pushed later
    if (policy.isGoal(e.s)) {
      res.outcome = AStarOutcome::Found;
      res.goal = e.s;
      res.cost = e.g;
      return res;
    }
    if (res.expansions >= max_expansions) {
      res.outcome = AStarOutcome::BudgetExhausted;
      return res;
    }
    ++res.expansions;
    if (--until_check == 0) {
      until_check = interval;
      if (budget.stop && budget.stop()) {
        res.outcome = AStarOutcome::Cancelled;
        return res;
      }
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      if (t + budget.elapsed_before_s > budget.max_time_s) {
        res.outcome = AStarOutcome::BudgetExhausted;
        return res;
      }
    }
    policy.expand(e.s, [&](std::uint32_t v, Cost c, auto&&... h_of) {
      const Cost ng = e.g + c;
      auto& nd = nodes_[v];
      if (nd.stamp == stamp_ && !(ng < nd.g)) return;
      Cost h;
      if constexpr (sizeof...(h_of) == 1)
        h = (h_of(), ...);
      else
        h = policy.heuristic(v);
      if (!(ng + h < cost_bound)) return;  // pruned, or h = +inf
      nd = {ng, e.s, stamp_};
      push({ng + h, ng, v});
    });
  }
  res.outcome = AStarOutcome::NoPath;
  return res;
}

}  // namespace sitenav
