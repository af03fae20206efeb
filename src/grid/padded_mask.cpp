#include "sitenav/grid/padded_mask.hpp"

namespace sitenav {

void PaddedMask::assign(const GridMap& map) {
  width = map.width();
  height = map.height();
  stride = width + 2;
  free.assign(static_cast<std::size_t>(stride) * static_cast<std::size_t>(height + 2), 0);
  const auto& cells = map.data();
  for (int j = 0; j < height; ++j) {
    const std::uint8_t* src = &cells[map.index(0, j)];
    std::uint8_t* dst = &free[index(0, j)];
    for (int i = 0; i < width; ++i) dst[i] = src[i] == 0 ? 1 : 0;
  }
}

}  // namespace sitenav
