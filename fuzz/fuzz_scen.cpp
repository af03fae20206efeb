// libFuzzer: MovingAI .scen text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& s : sitenav::parseScen(text, "fuzz.scen"))
      if (s.start_x >= s.map_width || s.goal_y >= s.map_height || !(s.optimal_length >= 0))
        __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
