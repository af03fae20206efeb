#pragma once
// Shared by the fast and the slow MovingAI checks: every `step`-th scenario of every map in
// ../shared/data/movingai must reproduce the optimal length (|diff| <= 1e-4 relative).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sitenav/grid/route_search.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/movingai.hpp"
#include "support/test_data.hpp"

namespace sitenav::test {

inline void checkMovingAiLengths(std::size_t step) {
  namespace fs = std::filesystem;
  const fs::path dir = dataDir() / "movingai";
  if (dataDir().empty() || !fs::is_directory(dir)) GTEST_SKIP() << "no ../shared/data/movingai";
  std::size_t maps = 0, checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".map" || !fs::exists(entry.path().string() + ".scen"))
      continue;
    SCOPED_TRACE(entry.path().filename().string());
    const GridMap m = loadMap(entry.path().string());
    const auto scen = loadScen(entry.path().string() + ".scen");
    RouteSearch rs(m);
    for (std::size_t k = 0; k < scen.size(); k += step) {
      const auto& s = scen[k];
      const Cell a = movingAiCell(m, s.start_x, s.start_y), b = movingAiCell(m, s.goal_x, s.goal_y);
      const RouteResult r = rs.findPath(a, b);
      if (s.optimal_length == 0.0 && !(a == b)) {
        // GPPC files mark a pair without a route by an optimum of 0.
        EXPECT_EQ(r.status, RouteStatus::Unreachable) << "line " << s.line;
      } else {
        ASSERT_TRUE(r) << "line " << s.line << ": " << toString(r.status);
        EXPECT_LE(std::abs(r.length - s.optimal_length), 1e-4 * std::max(1.0, s.optimal_length))
            << "line " << s.line << ": " << r.length << " vs optimum " << s.optimal_length;
      }
      ++checked;
    }
    ++maps;
  }
  EXPECT_GE(maps, 7u);
  std::cout << "checked " << checked << " scenario lines on " << maps << " maps\n";
}

}  // namespace sitenav::test
