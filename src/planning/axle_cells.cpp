#include "sitenav/planning/axle_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace sitenav {

AxleCells::AxleCells(const FootprintChecker& checker) {
  const GridMap& map = checker.map();
  const VehicleParams& vehicle = checker.vehicle();
  const PaddedBits& occ = checker.occupancy();
  const double res = map.resolution();
  const double r_in =
      std::max(0.0, std::min({0.5 * vehicle.width, vehicle.length_rear, vehicle.length_front}));
  const int grow = std::max(0, static_cast<int>(std::ceil((r_in - 0.2072 * res) / res)) - 1);
  for (int dy = -grow; dy <= grow; ++dy)
    disc_.push_back(
        {dy, static_cast<int>(std::floor(std::sqrt(double(grow) * grow - double(dy) * dy)))});
  mask_.width = map.width();
  mask_.height = map.height();
  mask_.stride = occ.width;
  mask_.free.assign(static_cast<std::size_t>(occ.width) * static_cast<std::size_t>(occ.height), 0);
  update(occ, CellRect{0, 0, occ.width - 1, occ.height - 1});
}

AxleCells AxleCells::withChanges(const FootprintChecker& checker, const CellRect& changed) const {
  const PaddedBits& occ = checker.occupancy();
  if (occ.width != mask_.width + 2 || occ.height != mask_.height + 2)
    throw std::invalid_argument("AxleCells::withChanges: the checker's map has another size");
  AxleCells out = *this;
  const CellRect cells =
      CellRect{changed.i0 + 1, changed.j0 + 1, changed.i1 + 1, changed.j1 + 1}.clipped(occ.width,
                                                                                       occ.height);
  if (cells.empty()) return out;
  out.update(occ, cells.grown(static_cast<int>(disc_.size() / 2)));
  return out;
}

void AxleCells::update(const PaddedBits& occ, const CellRect& padded) {
  // A cell is blocked when an occupied padded cell lies in its disc: per row, the occupancy of
  // the disc's rows dilated by their half-widths, a 64-bit word at a time. Rows beyond the
  // frame need no test (the frame row is nearer and at least as wide in the disc).
  const int pw = occ.width, ph = occ.height;
  const CellRect r = padded.clipped(pw, ph);
  const int words = occ.words;
  const auto shifted = [&](const std::uint64_t* row, int w, int s) {  // columns I - s and I + s
    if (s >= 64) {  // a very fine map: whole words (rarely)
      const int q = s / 64, b = s % 64;
      const auto at = [&](int k) { return k >= 0 && k < words ? row[k] : std::uint64_t{0}; };
      const std::uint64_t left = b ? (at(w - q) << b) | (at(w - q - 1) >> (64 - b)) : at(w - q);
      const std::uint64_t right = b ? (at(w + q) >> b) | (at(w + q + 1) << (64 - b)) : at(w + q);
      return left | right;
    }
    const std::uint64_t left = (row[w] << s) | (w > 0 ? row[w - 1] >> (64 - s) : 0);
    const std::uint64_t right = (row[w] >> s) | (w + 1 < words ? row[w + 1] << (64 - s) : 0);
    return left | right;
  };
  for (int J = std::max(r.j0, 1); J <= std::min(r.j1, ph - 2); ++J) {
    for (int w = std::max(r.i0, 1) >> 6; w <= std::min(r.i1, pw - 2) >> 6; ++w) {
      std::uint64_t blocked = 0;
      for (const auto& [dy, hw] : disc_) {
        const int row = J + dy;
        if (row < 0 || row >= ph) continue;
        const std::uint64_t* bits = occ.row(row);
        std::uint64_t d = bits[w];
        for (int sft = 1; sft <= hw; ++sft) d |= shifted(bits, w, sft);
        blocked |= d;
      }
      const int lo = std::max({r.i0, 1, w * 64}), hi = std::min({r.i1, pw - 2, w * 64 + 63});
      std::uint8_t* out = &mask_.free[static_cast<std::size_t>(J) * pw];
      for (int I = lo; I <= hi; ++I) out[I] = ((blocked >> (I & 63)) & 1u) ? 0 : 1;
    }
  }
}

}  // namespace sitenav
