// libFuzzer: ROS map_server YAML keys, then the pixel rules on a small image.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sitenav::RosMapMetadata meta = sitenav::parseRosMapYaml(text, "fuzz.yaml");
    sitenav::RasterImage img;
    img.width = 4;
    img.height = 2;
    img.channels = 2;
    img.samples = {0, 255, 10, 255, 128, 0, 205, 255, 254, 255, 255, 255, 100, 255, 50, 128};
    const sitenav::GridMap m = sitenav::rosImageToGrid(meta, img, "fuzz.pgm");
    if (m.width() != 4 || m.height() != 2) __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
