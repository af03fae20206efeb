// libFuzzer: image bytes (PGM P5/P2 or PNG) -> RasterImage -> occupancy.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const sitenav::RasterImage img = sitenav::decodeImage(bytes, "fuzz.img", 1u << 22);
    if (img.samples.size() != static_cast<std::size_t>(img.width) *
                                  static_cast<std::size_t>(img.height) *
                                  static_cast<std::size_t>(img.channels))
      __builtin_trap();
    sitenav::RosMapMetadata meta;
    meta.resolution = 0.05;
    for (auto mode :
         {sitenav::RosMapMode::Trinary, sitenav::RosMapMode::Scale, sitenav::RosMapMode::Raw}) {
      meta.mode = mode;
      const sitenav::GridMap m = sitenav::rosImageToGrid(meta, img, "fuzz.img");
      if (m.width() != img.width || m.height() != img.height) __builtin_trap();
    }
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
