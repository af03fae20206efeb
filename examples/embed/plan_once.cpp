// Plans one query with sitenav's defaults (Thor) and prints the status and the length in metres.
// Usage: plan_once MAP sx sy syaw_deg gx gy gyaw_deg
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sitenav/io/error.hpp>
#include <sitenav/io/map_io.hpp>
#include <sitenav/planning/planner.hpp>

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: plan_once MAP sx sy syaw_deg gx gy gyaw_deg\n");
    return 2;
  }
  try {
    auto map = std::make_shared<const sitenav::PlanningMap>(sitenav::loadMap(argv[1]),
                                                            sitenav::VehicleParams{});
    const sitenav::Planner planner(map);
    const auto num = [&](int i) { return std::strtod(argv[i], nullptr); };
    const sitenav::Pose2 start{num(2), num(3), sitenav::deg2rad(num(4))};
    const sitenav::Pose2 goal{num(5), num(6), sitenav::deg2rad(num(7))};
    const sitenav::PlanResult r = planner.plan(start, goal);
    std::printf("%s %.3f\n", sitenav::toString(r.status), r.stats.length_m);
    return r ? 0 : 1;
  } catch (const sitenav::InputError& e) {
    std::fprintf(stderr, "plan_once: %s\n", e.what());
    return 2;
  }
}
