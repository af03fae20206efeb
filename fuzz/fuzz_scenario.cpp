// libFuzzer: scenario YAML (every section: map, poses, vehicle path, planner, controller,
// localization, simulation), and as the settings of simulate(map, start, goal, ...). Relative paths
// resolve into a folder that does not exist, so a `vehicle:` key is read (and refused) through the
// bounded reader like any other file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/scenario_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sitenav::io::Scenario sc =
        sitenav::io::parseScenario(text, "fuzz.yaml", "/nonexistent-sitenav-fuzz");
    // What the loader accepts lies in the documented ranges.
    if (!(std::abs(sc.start.x) <= 1e7 && std::abs(sc.goal.y) <= 1e7 && std::isfinite(sc.start.yaw)))
      __builtin_trap();
    if (!(sc.simulation.dt >= 1e-4 && sc.simulation.dt <= 0.1 &&
          sc.simulation.max_time / sc.simulation.dt <= 1e7))
      __builtin_trap();
    if (!(sc.trajectory.check_spacing_m >= 0.001 && sc.trajectory.curve_waypoint_spacing_m >= 0.05))
      __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  // The same text as the settings of simulate(map, start, goal, ...) (the Python module).
  try {
    const sitenav::io::Scenario sc =
        sitenav::io::parseScenarioSettings(text, "fuzz", "/nonexistent-sitenav-fuzz",
                                           sitenav::Pose2{1, 2, 0}, sitenav::Pose2{3, 4, 0});
    if (!(sc.start.x == 1 && sc.goal.y == 4 && sc.simulation.dt >= 1e-4 && sc.simulation.dt <= 0.1))
      __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
