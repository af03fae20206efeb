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
  assignLarge(mask_.free,
              static_cast<std::size_t>(occ.width) * static_cast<std::size_t>(occ.height), 0);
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

namespace {

// Row `x` of `n` words dilated horizontally by `d` bits (every bit set within d of a set bit),
// into `out`, in O(log d) passes: a row dilated by m, ORed with itself shifted by t <= 2m + 1
// both ways, is the row dilated by m + t. `tmp`: scratch of n words.
void dilateRow(const std::uint64_t* x, int n, int d, std::uint64_t* out, std::uint64_t* tmp) {
  std::copy_n(x, n, out);
  const auto at = [&](int k) { return k >= 0 && k < n ? tmp[k] : std::uint64_t{0}; };
  for (int m = 0; m < d;) {
    const int t = std::min(2 * m + 1, d - m), q = t / 64, b = t % 64;
    std::copy_n(out, n, tmp);
    for (int k = 0; k < n; ++k) {
      const std::uint64_t up = b ? (at(k - q) << b) | (at(k - q - 1) >> (64 - b)) : at(k - q);
      const std::uint64_t down = b ? (at(k + q) >> b) | (at(k + q + 1) << (64 - b)) : at(k + q);
      out[k] |= up | down;
    }
    m += t;
  }
}

}  // namespace

void AxleCells::update(const PaddedBits& occ, const CellRect& padded) {
  // A cell is blocked when an occupied padded cell lies in its disc. The disc's half-width
  // hw(dy) falls as |dy| grows, so with V_y the rows J - y .. J + y ORed and the levels
  // h_1 > h_2 > ... of hw reached up to |dy| <= y_1 < y_2 < ...:
  //   blocked = D_h1(V_y1) | D_h2(V_y2) | ... = D_hK(V_yK | D_(hK-1 - hK)(... | D_(h1 - h2)(V_y1)))
  // (D_h: dilation by h columns, D_a D_b = D_(a+b), D distributes over OR), a few word passes
  // per row whatever the disc. Rows beyond the frame need no test (the frame row is nearer and
  // at least as wide in the disc).
  const int pw = occ.width, ph = occ.height;
  const CellRect r = padded.clipped(pw, ph);
  if (r.empty()) return;
  const int g = static_cast<int>(disc_.size() / 2);
  // Words the dilation of the rectangle's columns reads (a bit reaches at most g columns).
  const int w0 = std::max(0, std::max(r.i0, 1) - g) >> 6;
  const int w1 = std::min(occ.words - 1, (std::min(r.i1, pw - 2) + g) >> 6);
  const int n = w1 - w0 + 1;
  std::vector<std::uint64_t> v(n), acc(n), tmp(n), dil(n);
  for (int J = std::max(r.j0, 1); J <= std::min(r.j1, ph - 2); ++J) {
    std::fill(v.begin(), v.end(), 0);
    bool started = false;
    for (int k = 0; k <= g; ++k) {
      const int dy = disc_[static_cast<std::size_t>(g + k)].first;  // 0 .. g
      const int hw = disc_[static_cast<std::size_t>(g + k)].second;
      for (int row : {J + dy, J - dy}) {  // V grows by its rows
        if (row < 0 || row >= ph) continue;
        const std::uint64_t* bits = occ.row(row) + w0;
        for (int i = 0; i < n; ++i) v[i] |= bits[i];
      }
      const int next_hw = k < g ? disc_[static_cast<std::size_t>(g + k + 1)].second : -1;
      if (next_hw == hw) continue;  // V_y of this level is not complete yet
      if (!started) {
        acc = v;
        started = true;
      } else {
        for (int i = 0; i < n; ++i) acc[i] |= v[i];
      }
      // acc = V_y | D(...): dilate by the step down to the next level (the last: by hw).
      const int step = next_hw < 0 ? hw : hw - next_hw;
      if (step > 0) {
        dilateRow(acc.data(), n, step, dil.data(), tmp.data());
        acc.swap(dil);
      }
    }
    const int lo = std::max(r.i0, 1), hi = std::min(r.i1, pw - 2);
    std::uint8_t* out = &mask_.free[static_cast<std::size_t>(J) * pw];
    for (int I = lo; I <= hi; ++I) out[I] = ((acc[(I >> 6) - w0] >> (I & 63)) & 1u) ? 0 : 1;
  }
}

}  // namespace sitenav
