// libFuzzer: vehicle YAML (required keys, `defaults: thor`, ranges).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/config_io.hpp"
#include "sitenav/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sitenav::VehicleParams v = sitenav::parseVehicleFile(text, "fuzz.yaml");
    if (!(v.wheelbase > 0.0 && v.wheelbase <= 20.0 && v.length() > 0.0 && v.width > 0.0 &&
          v.steering_dead_time <= 5.0 && v.maxCurvature() > 0.0))
      __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
