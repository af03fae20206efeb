// Plans one query as `sitenav plan` does and prints the status and the length in metres.
// Usage: plan_once MAP sx sy syaw_deg gx gy gyaw_deg [VEHICLE.yaml [PLANNER.yaml]]
// (the vehicle default is the built-in Thor; numbers are plain decimals, as on the CLI).
#include <cstdio>
#include <sitenav/io/config_io.hpp>
#include <sitenav/io/error.hpp>
#include <sitenav/io/map_io.hpp>
#include <sitenav/io/numbers.hpp>
#include <sitenav/planning/planner.hpp>
#include <stdexcept>
#include <string>

namespace {

// Argument i as a plain decimal (sitenav's rule: "abc", "1x" or "nan" are refused).
double number(char** argv, int i, const char* name) {
  double v = 0.0;
  if (!sitenav::parseDecimal(argv[i], v))
    throw sitenav::InputError(name, std::string("not a plain decimal number: '") + argv[i] + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 8 || argc > 10) {
    std::fprintf(
        stderr,
        "usage: plan_once MAP sx sy syaw_deg gx gy gyaw_deg [VEHICLE.yaml [PLANNER.yaml]]\n");
    return 2;
  }
  try {
    const sitenav::Pose2 start{number(argv, 2, "sx"), number(argv, 3, "sy"),
                               sitenav::deg2rad(number(argv, 4, "syaw_deg"))};
    const sitenav::Pose2 goal{number(argv, 5, "gx"), number(argv, 6, "gy"),
                              sitenav::deg2rad(number(argv, 7, "gyaw_deg"))};
    sitenav::VehicleParams vehicle;  // Thor
    if (argc > 8) vehicle = sitenav::loadVehicleFile(argv[8]);
    sitenav::PlannerConfig config;  // unset margins are the vehicle's
    sitenav::TrajectoryConfig trajectory;
    if (argc > 9) sitenav::loadPlannerSettingsFile(argv[9], config, trajectory);
    // The one way in: map, vehicle and the optional settings, the vehicle's margins applied.
    const sitenav::Planner planner(sitenav::loadMap(argv[1]), vehicle, config, trajectory);
    const sitenav::PlanResult r = planner.plan(start, goal);
    std::printf("%s %.3f\n", sitenav::toString(r.status), r.stats.length_m);
    return r ? 0 : 1;
  } catch (const sitenav::InputError& e) {
    std::fprintf(stderr, "plan_once: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {  // settings the site preparation refuses
    std::fprintf(stderr, "plan_once: %s\n", e.what());
    return 2;
  }
}
