// libFuzzer: MovingAI .map text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sitenav::MapLoadOptions opts;
  opts.max_cells = 1u << 22;
  try {
    const sitenav::GridMap m = sitenav::parseMovingAiMap(text, "fuzz.map", opts);
    if (m.cellCount() > opts.max_cells) __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
