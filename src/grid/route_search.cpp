#include "sitenav/grid/route_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace sitenav {

const char* toString(RouteStatus s) {
  switch (s) {
    case RouteStatus::Ok: return "ok";
    case RouteStatus::StartOccupied: return "start_occupied";
    case RouteStatus::GoalOccupied: return "goal_occupied";
    case RouteStatus::Unreachable: return "unreachable";
  }
  return "unknown";
}

double octileDistance(Cell a, Cell b) {
  const double dx = std::abs(a.i - b.i);
  const double dy = std::abs(a.j - b.j);
  return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
}

RouteSearch::RouteSearch(const GridMap& map) : map_(&map) {
  g_.resize(map.cellCount());
  parent_.resize(map.cellCount());
  stamp_.assign(map.cellCount(), 0);
}

namespace {
constexpr int kDi[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDj[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr float kCost[8] = {1.0f, 1.41421356f, 1.0f, 1.41421356f, 1.0f, 1.41421356f, 1.0f, 1.41421356f};
}  // namespace

RouteResult RouteSearch::findPath(Cell start, Cell goal) {
  RouteResult res;
  const GridMap& m = *map_;
  if (m.occupied(start)) { res.status = RouteStatus::StartOccupied; return res; }
  if (m.occupied(goal)) { res.status = RouteStatus::GoalOccupied; return res; }
  if (++current_stamp_ == 0) { std::fill(stamp_.begin(), stamp_.end(), 0); current_stamp_ = 1; }
  const auto s = static_cast<std::uint32_t>(m.index(start.i, start.j));
  const auto t = static_cast<std::uint32_t>(m.index(goal.i, goal.j));
  auto h = [&](std::uint32_t idx) {
    const Cell c = m.cellOfIndex(idx);
    return static_cast<float>(octileDistance(c, goal));
  };
  heap_.clear();
  g_[s] = 0.0f; parent_[s] = s; stamp_[s] = current_stamp_;
  heap_.push_back({h(s), s});
  auto cmp = std::greater<>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [f, u] = heap_.back();
    heap_.pop_back();
    const Cell cu = m.cellOfIndex(u);
    if (f > g_[u] + h(u) + 1e-4f) continue;  // stale entry
    ++res.expansions;
    if (u == t) break;
    for (int d = 0; d < 8; ++d) {
      const int ni = cu.i + kDi[d], nj = cu.j + kDj[d];
      if (m.occupied(ni, nj)) continue;
      if ((d & 1) && (m.occupied(cu.i + kDi[d], cu.j) || m.occupied(cu.i, cu.j + kDj[d]))) continue;
      const auto v = static_cast<std::uint32_t>(m.index(ni, nj));
      const float ng = g_[u] + kCost[d];
      if (stamp_[v] != current_stamp_ || ng < g_[v]) {
        stamp_[v] = current_stamp_; g_[v] = ng; parent_[v] = u;
        heap_.push_back({ng + h(v), v});
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    }
  }
  if (stamp_[t] != current_stamp_) { res.status = RouteStatus::Unreachable; return res; }
  res.status = RouteStatus::Ok;
  res.length = g_[t];
  for (std::uint32_t v = t;; v = parent_[v]) {
    res.cells.push_back(m.cellOfIndex(v));
    if (v == s) break;
  }
  std::reverse(res.cells.begin(), res.cells.end());
  return res;
}

std::size_t RouteSearch::distanceField(Cell source, std::vector<float>& out) {
  const GridMap& m = *map_;
  out.assign(m.cellCount(), kUnreachable);
  std::size_t expansions = 0;
  if (m.occupied(source)) return 0;
  const auto s = static_cast<std::uint32_t>(m.index(source.i, source.j));
  heap_.clear();
  out[s] = 0.0f;
  heap_.push_back({0.0f, s});
  auto cmp = std::greater<>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [d0, u] = heap_.back();
    heap_.pop_back();
    if (d0 > out[u]) continue;
    ++expansions;
    const Cell cu = m.cellOfIndex(u);
    for (int d = 0; d < 8; ++d) {
      const int ni = cu.i + kDi[d], nj = cu.j + kDj[d];
      if (m.occupied(ni, nj)) continue;
      if ((d & 1) && (m.occupied(cu.i + kDi[d], cu.j) || m.occupied(cu.i, cu.j + kDj[d]))) continue;
      const auto v = static_cast<std::uint32_t>(m.index(ni, nj));
      const float nd = out[u] + kCost[d];
      if (nd < out[v]) {
        out[v] = nd;
        heap_.push_back({nd, v});
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    }
  }
  return expansions;
}

}  // namespace sitenav
