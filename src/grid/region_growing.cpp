#include "sitenav/grid/region_growing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sitenav {
namespace {

// One pass of a 1-D running "any occupied within radius r" along a line of n values, reading
// with stride `in_stride` and writing with `out_stride`. Uses a prefix count so each output is
// O(1): O(n) per line whatever r.
void dilateLine(const std::uint8_t* in, std::size_t in_stride, std::uint8_t* out,
                std::size_t out_stride, int n, int r, std::vector<int>& prefix) {
  prefix.resize(static_cast<std::size_t>(n) + 1);
  prefix[0] = 0;
  for (int k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + (in[k * in_stride] != 0 ? 1 : 0);
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - r);
    const int hi = std::min(n, k + r + 1);
    out[k * out_stride] = (prefix[hi] - prefix[lo]) > 0 ? 1 : 0;
  }
}

}  // namespace

GridMap regionGrowing(const GridMap& map, int growth, GrowthShape shape) {
  if (growth < 0) throw std::invalid_argument("regionGrowing: negative growth");
  if (growth == 0 || map.empty()) return map;
  const int w = map.width();
  const int h = map.height();
  GridMap out(w, h, map.resolution(), map.origin());
  if (shape == GrowthShape::Square) {
    // Chebyshev dilation = row dilation followed by column dilation (separable max filter).
    std::vector<std::uint8_t> tmp(map.cellCount());
    std::vector<int> prefix;
    const auto& src = map.data();
    for (int j = 0; j < h; ++j)
      dilateLine(&src[map.index(0, j)], 1, &tmp[map.index(0, j)], 1, w, growth, prefix);
    auto& dst = out.mutableData();
    for (int i = 0; i < w; ++i)
      dilateLine(&tmp[map.index(i, 0)], static_cast<std::size_t>(w), &dst[map.index(i, 0)],
                 static_cast<std::size_t>(w), h, growth, prefix);
    return out;
  }
  // Disc: for each row offset dy, the horizontal half-width is floor(sqrt(r^2 - dy^2)); dilate
  // each row once per half-width and OR the shifted rows. O(cells * growth), growth is small.
  const int r = growth;
  std::vector<std::vector<std::uint8_t>> rows_by_halfwidth(static_cast<std::size_t>(r) + 1);
  std::vector<int> prefix;
  const auto& src = map.data();
  for (int hw = 0; hw <= r; ++hw) {
    auto& buf = rows_by_halfwidth[static_cast<std::size_t>(hw)];
    buf.resize(map.cellCount());
    for (int j = 0; j < h; ++j)
      dilateLine(&src[map.index(0, j)], 1, &buf[map.index(0, j)], 1, w, hw, prefix);
  }
  auto& dst = out.mutableData();
  for (int dy = -r; dy <= r; ++dy) {
    const int hw = static_cast<int>(std::floor(std::sqrt(static_cast<double>(r * r - dy * dy)) + 1e-9));
    const auto& buf = rows_by_halfwidth[static_cast<std::size_t>(hw)];
    for (int j = 0; j < h; ++j) {
      const int sj = j + dy;
      if (sj < 0 || sj >= h) continue;
      const std::uint8_t* s = &buf[map.index(0, sj)];
      std::uint8_t* d = &dst[map.index(0, j)];
      for (int i = 0; i < w; ++i) d[i] |= s[i];
    }
  }
  return out;
}

GridMap regionGrowingReference(const GridMap& map, int growth) {
  GridMap cur = map;
  for (int it = 0; it < growth; ++it) {
    GridMap next = cur;
    for (int j = 0; j < cur.height(); ++j)
      for (int i = 0; i < cur.width(); ++i) {
        if (cur.data()[cur.index(i, j)] == 0) continue;  // FindAllOccupiedCells
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) next.set(i + di, j + dj, true);  // 8 neighbours
      }
    cur = std::move(next);
  }
  return cur;
}

int defaultGrowth(double vehicle_width, double safety_margin, double resolution) {
  return static_cast<int>(std::ceil((vehicle_width / 2.0 + safety_margin) / resolution - 1e-9));
}

}  // namespace sitenav
