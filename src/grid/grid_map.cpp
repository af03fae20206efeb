#include "sitenav/grid/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace sitenav {

void assignLarge(std::vector<std::uint8_t>& v, std::size_t n, std::uint8_t value) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (n >= 2 * kHuge && v.capacity() < n) {
    std::vector<std::uint8_t>().swap(v);
    v.reserve(n);  // not yet touched: the advice applies to the first fill
#ifdef __linux__
    const auto at = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t begin = (at + kHuge - 1) / kHuge * kHuge, end = (at + n) / kHuge * kHuge;
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  }
  v.assign(n, value);
}

GridMap::GridMap(int width, int height, double resolution, Vec2 origin, bool fill_occupied)
    : width_(width), height_(height), resolution_(resolution), origin_(std::move(origin)) {
  if (width < 0 || height < 0) throw std::invalid_argument("GridMap: negative size");
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("GridMap: resolution must be positive");
  assignLarge(cells_, static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
              fill_occupied ? 1 : 0);
}

Cell GridMap::worldToCell(double x, double y) const {
  const double fx = std::floor((x - origin_.x()) / resolution_);
  const double fy = std::floor((y - origin_.y()) / resolution_);
  // Clamp far-away points to just outside the map so the int conversion stays defined.
  auto clampToInt = [](double v, int n) {
    if (!std::isfinite(v)) return -1;
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n)));
  };
  return {clampToInt(fx, width_), clampToInt(fy, height_)};
}

std::string GridMap::extentText() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "x in [%g, %g] m, y in [%g, %g] m", origin_.x(),
                origin_.x() + width_ * resolution_, origin_.y(),
                origin_.y() + height_ * resolution_);
  return buf;
}

void CellRect::include(Cell c) {
  if (empty()) {
    *this = {c.i, c.j, c.i, c.j};
    return;
  }
  i0 = std::min(i0, c.i);
  j0 = std::min(j0, c.j);
  i1 = std::max(i1, c.i);
  j1 = std::max(j1, c.j);
}

void CellRect::unite(const CellRect& r) {
  if (r.empty()) return;
  include(Cell{r.i0, r.j0});
  include(Cell{r.i1, r.j1});
}

CellRect CellRect::grown(int r) const {
  if (empty()) return *this;
  return {i0 - r, j0 - r, i1 + r, j1 + r};
}

CellRect CellRect::clipped(int width, int height) const {
  CellRect c{std::max(i0, 0), std::max(j0, 0), std::min(i1, width - 1), std::min(j1, height - 1)};
  return c.empty() ? CellRect{} : c;
}

std::size_t GridMap::occupiedCount() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), std::uint8_t{1}));
}

}  // namespace sitenav
