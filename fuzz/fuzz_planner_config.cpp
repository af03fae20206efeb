// libFuzzer: planner settings YAML (PlannerConfig keys and the trajectory: mapping).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    sitenav::PlannerConfig c;
    sitenav::TrajectoryConfig t;
    sitenav::parsePlannerSettings(text, "fuzz.yaml", c, t);
    if (!(c.max_time_s > 0.0 && c.max_time_s <= 3600.0 && c.max_expansions <= 100'000'000 &&
          t.curvature_margin > 0.0 && t.curvature_margin <= 1.0 &&
          !t.curve_radius_factors.empty() && t.check_spacing_m >= 0.001))
      __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
