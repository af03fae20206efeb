// Peer comparison: Boost Graph Library astar_search versus sitenav's RouteSearch on the same
// MovingAI grid, same rule (8-connected, costs 1 and sqrt 2, no corner cutting), same queries,
// in the same process. BGL gets a compressed sparse row graph (its fastest static graph), the
// octile heuristic and a visitor that stops at the goal; graph building is not timed.
#include <benchmark/benchmark.h>

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"

using namespace sitenav;

namespace {

struct EdgeProps {
  double weight = 1.0;
};
using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeProps>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

Graph buildGraph(const GridMap& m) {
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<EdgeProps> props;
  for (int j = 0; j < m.height(); ++j)
    for (int i = 0; i < m.width(); ++i) {
      if (m.occupied(i, j)) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((!dx && !dy) || m.occupied(i + dx, j + dy)) continue;
          if (dx && dy && (m.occupied(i + dx, j) || m.occupied(i, j + dy))) continue;
          edges.emplace_back(m.index(i, j), m.index(i + dx, j + dy));
          props.push_back({(dx && dy) ? std::sqrt(2.0) : 1.0});
        }
    }
  return Graph(boost::edges_are_sorted, edges.begin(), edges.end(), props.begin(), m.cellCount());
}

struct FoundGoal {};
struct GoalVisitor : boost::default_astar_visitor {
  Vertex goal;
  explicit GoalVisitor(Vertex g) : goal(g) {}
  void examine_vertex(Vertex u, const Graph&) const {
    if (u == goal) throw FoundGoal();
  }
};
class Octile : public boost::astar_heuristic<Graph, double> {
 public:
  Octile(const GridMap& m, Cell goal) : m_(&m), goal_(goal) {}
  double operator()(Vertex v) const { return octileDistance(m_->cellOfIndex(v), goal_); }

 private:
  const GridMap* m_;
  Cell goal_;
};

double bglLength(const Graph& g, const GridMap& m, Cell a, Cell b, std::vector<Vertex>& pred,
                 std::vector<double>& dist) {
  const Vertex s = m.index(a.i, a.j), t = m.index(b.i, b.j);
  try {
    boost::astar_search(g, s, Octile(m, b),
                        boost::visitor(GoalVisitor(t))
                            .predecessor_map(boost::make_iterator_property_map(
                                pred.begin(), get(boost::vertex_index, g)))
                            .distance_map(boost::make_iterator_property_map(
                                dist.begin(), get(boost::vertex_index, g)))
                            .weight_map(get(&EdgeProps::weight, g)));
  } catch (const FoundGoal&) {
    return dist[t];
  }
  return -1.0;
}

/// Runs every `step`-th query of the scenario file with both searches; reports both means and
/// the speed-up. One iteration (a full pass of BGL takes minutes).
void BM_RouteVsBgl(benchmark::State& state, const std::string& name) {
  const int step = static_cast<int>(state.range(0));
  const auto dir = [] {
    if (const char* env = std::getenv("SITENAV_DATA"); env && *env)
      return std::filesystem::path(env);
    return std::filesystem::path(SITENAV_SOURCE_DIR) / ".." / "shared" / "data";
  }() / "movingai";
  const std::string map_path = (dir / name).string();
  if (!std::filesystem::exists(map_path)) {
    state.SkipWithError("MovingAI data not found");
    return;
  }
  const GridMap m = loadMap(map_path);
  const auto scen = loadScen(map_path + ".scen");
  const Graph g = buildGraph(m);
  RouteSearch rs(m);
  std::vector<Vertex> pred(m.cellCount());
  std::vector<double> dist(m.cellCount());
  using Clock = std::chrono::steady_clock;
  double bgl_us = 0, ours_us = 0;
  std::size_t queries = 0, bgl_wrong = 0, ours_wrong = 0;
  auto wrong = [](double len, double opt) {
    return !(len >= 0) || std::abs(len - opt) > 1e-4 * std::max(1.0, opt);
  };
  for (auto _ : state) {
    for (std::size_t k = 0; k < scen.size(); k += static_cast<std::size_t>(step)) {
      const auto& s = scen[k];
      const Cell a = movingAiCell(m, s.start_x, s.start_y), b = movingAiCell(m, s.goal_x, s.goal_y);
      const auto t0 = Clock::now();
      const double lb = bglLength(g, m, a, b, pred, dist);
      const auto t1 = Clock::now();
      const RouteResult r = rs.findPath(a, b);
      const auto t2 = Clock::now();
      bgl_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
      ours_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
      bgl_wrong += wrong(lb, s.optimal_length);
      ours_wrong += wrong(r ? r.length : -1.0, s.optimal_length);
      ++queries;
    }
  }
  const double q = static_cast<double>(queries);
  state.counters["queries"] = q;
  state.counters["bgl_us_per_query"] = bgl_us / q;
  state.counters["sitenav_us_per_query"] = ours_us / q;
  state.counters["speedup"] = bgl_us / ours_us;
  state.counters["bgl_mismatches"] = static_cast<double>(bgl_wrong);
  state.counters["sitenav_mismatches"] = static_cast<double>(ours_wrong);
}
BENCHMARK_CAPTURE(BM_RouteVsBgl, Boston_1_1024, std::string("Boston_1_1024.map"))
    ->Arg(10)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
