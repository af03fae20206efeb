#include "sitenav/grid/region_growing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sitenav {
namespace {

// 1-D "any occupied within radius r" along one contiguous row of n values: a running count of
// the occupied cells in the window [k - r, k + r], O(n) whatever r. The row is first copied into
// `pad` with r free cells on either side so the loop has no edge branches.
void dilateRow(const std::uint8_t* in, std::uint8_t* out, int n, int r,
               std::vector<std::uint8_t>& pad) {
  const auto ur = static_cast<std::size_t>(r);
  pad.assign(static_cast<std::size_t>(n) + 2 * ur + 1, 0);
  // Raw local pointers: byte stores may alias anything, so going through the vector would
  // force a reload of its data pointer in every iteration.
  std::uint8_t* p = pad.data();
  for (int k = 0; k < n; ++k) p[ur + static_cast<std::size_t>(k)] = in[k] != 0 ? 1 : 0;
  unsigned count = 0;
  for (std::size_t k = 0; k < 2 * ur; ++k) count += p[k];
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    count += p[k + 2 * ur];  // window [k - r, k + r] in row coordinates
    out[k] = count > 0 ? 1 : 0;
    count -= p[k];
  }
}

}  // namespace

GridMap regionGrowing(const GridMap& map, int growth, GrowthShape shape) {
  if (growth < 0) throw std::invalid_argument("regionGrowing: negative growth");
  if (growth == 0 || map.empty()) return map;
  const int w = map.width();
  const int h = map.height();
  growth = std::min(growth, std::max(w, h));  // a larger growth cannot reach further
  GridMap out(w, h, map.resolution(), map.origin());
  if (shape == GrowthShape::Square) {
    // Chebyshev dilation = row dilation followed by column dilation (separable max filter).
    // Both passes walk memory row by row: the column pass keeps a running count of occupied
    // cells per column over the sliding window of 2 * growth + 1 rows.
    // The row-dilated rows live in a ring of 2 * growth + 2 rows (cache-resident), so no
    // second full-size buffer is needed.
    const auto uw = static_cast<std::size_t>(w);
    const int ring_rows = 2 * growth + 2;
    std::vector<std::uint8_t> ring_storage(static_cast<std::size_t>(ring_rows) * uw);
    std::uint8_t* ring = ring_storage.data();  // raw pointers: see dilateRow
    const auto& src = map.data();
    std::vector<std::uint8_t> pad;
    auto rowOf = [ring, ring_rows, uw](int row) {
      return ring + static_cast<std::size_t>(row % ring_rows) * uw;
    };
    std::vector<std::uint32_t> count_storage(uw, 0);
    std::uint32_t* count = count_storage.data();
    auto addRow = [count, w](const std::uint8_t* r, std::uint32_t sign) {
      for (int i = 0; i < w; ++i) count[i] += sign * r[i];
    };
    auto& dst = out.mutableData();
    int next = 0;  // next source row to dilate into the ring
    for (int j = 0; j < h; ++j) {
      while (next < h && next <= j + growth) {
        dilateRow(&src[map.index(0, next)], rowOf(next), w, growth, pad);
        addRow(rowOf(next), 1u);
        ++next;
      }
      if (j - growth - 1 >= 0) addRow(rowOf(j - growth - 1), static_cast<std::uint32_t>(-1));
      std::uint8_t* d = &dst[map.index(0, j)];
      for (int i = 0; i < w; ++i) d[i] = count[i] != 0 ? 1 : 0;
    }
    return out;
  }
  // Disc: for each row offset dy, the horizontal half-width is floor(sqrt(r^2 - dy^2)); dilate
  // each row once per half-width and OR the shifted rows. O(cells * growth), growth is small.
  const int r = growth;
  std::vector<std::vector<std::uint8_t>> rows_by_halfwidth(static_cast<std::size_t>(r) + 1);
  const auto& src = map.data();
  std::vector<std::uint8_t> pad;
  for (int hw = 0; hw <= r; ++hw) {
    auto& buf = rows_by_halfwidth[static_cast<std::size_t>(hw)];
    buf.resize(map.cellCount());
    for (int j = 0; j < h; ++j) dilateRow(&src[map.index(0, j)], &buf[map.index(0, j)], w, hw, pad);
  }
  auto& dst = out.mutableData();
  for (int dy = -r; dy <= r; ++dy) {
    const int hw =
        static_cast<int>(std::floor(std::sqrt(static_cast<double>(r * r - dy * dy)) + 1e-9));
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

CellRect regrowRegion(const GridMap& original, int growth, const CellRect& changed, GridMap& grown,
                      GrowthShape shape) {
  if (growth < 0) throw std::invalid_argument("regrowRegion: negative growth");
  if (grown.width() != original.width() || grown.height() != original.height())
    throw std::invalid_argument("regrowRegion: the grown map and the original differ in size");
  const int w = original.width(), h = original.height();
  const int g = std::min(growth, std::max(w, h));
  const CellRect out = changed.grown(g).clipped(w, h);
  if (out.empty()) return out;
  // Every original cell within `growth` of the window: the sub-map grows exactly as the whole.
  const CellRect src = out.grown(g).clipped(w, h);
  GridMap sub(src.i1 - src.i0 + 1, src.j1 - src.j0 + 1, original.resolution());
  for (int j = src.j0; j <= src.j1; ++j)
    std::copy_n(&original.data()[original.index(src.i0, j)], sub.width(),
                &sub.mutableData()[sub.index(0, j - src.j0)]);
  const GridMap sub_grown = regionGrowing(sub, g, shape);
  for (int j = out.j0; j <= out.j1; ++j)
    std::copy_n(&sub_grown.data()[sub_grown.index(out.i0 - src.i0, j - src.j0)],
                out.i1 - out.i0 + 1, &grown.mutableData()[grown.index(out.i0, j)]);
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
