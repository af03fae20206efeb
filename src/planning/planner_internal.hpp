#pragma once
// The Planner's internal pieces shared by planner.cpp and planner_strategies.cpp: its
// messages and its pool of lattice workspaces.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "planning/heuristic.hpp"
#include "sitenav/planning/planner.hpp"

namespace sitenav::detail {

/// `v` with `prec` decimals.
std::string fmt(double v, int prec = 2);
/// "lattice shortcut by N curve(s), ..." / "analytic shot, ..." of a curve plan.
std::string curveMessage(const PlanResult& r);

}  // namespace sitenav::detail

namespace sitenav {

// The lattice workspaces of a planner's concurrent plan() calls: a call takes one (or makes
// one) and gives it back; the first is prepared with the planner. All share the pool's
// free-space heuristic tables (FreeSpaceTables, thread-safe): each computed once per planner,
// by the first query that needs it, whichever thread runs it.
class Planner::WorkspacePool {
 public:
  std::unique_ptr<LatticeWorkspace> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<LatticeWorkspace>(tables_);
    std::unique_ptr<LatticeWorkspace> w = std::move(free_.back());
    free_.pop_back();
    return w;
  }
  void give(std::unique_ptr<LatticeWorkspace> w) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(w));
  }
  void prepared(const PlanningMap& map) {
    std::unique_ptr<LatticeWorkspace> w = take();
    w->prepare(map);
    give(std::move(w));
  }

 private:
  const std::shared_ptr<FreeSpaceTables> tables_ = std::make_shared<FreeSpaceTables>();
  std::mutex mutex_;
  std::vector<std::unique_ptr<LatticeWorkspace>> free_;
};

}  // namespace sitenav
