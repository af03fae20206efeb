// libFuzzer: the ASCII .grid format; every accepted map must survive toAsciiGrid unchanged.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sitenav::MapLoadOptions opts;
  opts.max_cells = 1u << 22;
  try {
    const sitenav::GridMap m = sitenav::parseAsciiGrid(text, "fuzz.grid", opts);
    if (!(sitenav::parseAsciiGrid(sitenav::toAsciiGrid(m), "again", opts) == m)) __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
