#pragma once
/// \file Binary occupancy grid (paper section II: "a binary grid map", occupied = true).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"

namespace sitenav {

/// A grid cell index: i = column (east), j = row counted from the bottom (north).
struct Cell {
  int i = 0;
  int j = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// An axis-aligned rectangle of cells, bounds inclusive (i0..i1, j0..j1); empty when i1 < i0 or
/// j1 < j0. Used for what changed in a map (incremental re-preparation, docs/NAVIGATION.md).
struct CellRect {
  int i0 = 0, j0 = 0, i1 = -1, j1 = -1;
  bool empty() const { return i1 < i0 || j1 < j0; }
  /// The smallest rectangle holding this one and the cell.
  void include(Cell c);
  /// The smallest rectangle holding this one and `r`.
  void unite(const CellRect& r);
  /// Grown by r cells on every side (an empty rectangle stays empty).
  CellRect grown(int r) const;
  /// The part inside a width x height map.
  CellRect clipped(int width, int height) const;
  friend bool operator==(const CellRect&, const CellRect&) = default;
};

/// `v` as `n` copies of `value`; storage of 4 MiB and more is first offered to the kernel as
/// transparent huge pages, so that filling it costs one page fault per 2 MiB instead of per
/// 4 KiB (on a virtual machine most of the time of filling a fresh map). Advice only.
void assignLarge(std::vector<std::uint8_t>& v, std::size_t n, std::uint8_t value);

/// Binary occupancy grid with a resolution and a world origin (the lower-left corner of cell
/// (0, 0)). Cell centre = origin + ((i + 0.5) res, (j + 0.5) res). Anything outside is occupied.
class GridMap {
 public:
  GridMap() = default;
  /// \throws std::invalid_argument for negative sizes or a non-positive resolution.
  GridMap(int width, int height, double resolution, Vec2 origin = Vec2::Zero(),
          bool fill_occupied = false);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t cellCount() const { return cells_.size(); }
  double resolution() const { return resolution_; }  ///< [m] cell side
  const Vec2& origin() const { return origin_; }     ///< [m] lower-left corner of cell (0, 0)
  bool empty() const { return cells_.empty(); }

  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  bool inside(Cell c) const { return inside(c.i, c.j); }
  /// Occupancy; cells outside the map count as occupied.
  bool occupied(int i, int j) const { return !inside(i, j) || cells_[index(i, j)] != 0; }
  bool occupied(Cell c) const { return occupied(c.i, c.j); }
  /// Sets a cell; ignored outside the map.
  void set(int i, int j, bool occupied) {
    if (inside(i, j)) cells_[index(i, j)] = occupied ? 1 : 0;
  }
  void set(Cell c, bool occupied) { set(c.i, c.j, occupied); }

  /// Row-major index j * width + i (no bounds check).
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i);
  }
  Cell cellOfIndex(std::size_t idx) const {
    return {static_cast<int>(idx % static_cast<std::size_t>(width_)),
            static_cast<int>(idx / static_cast<std::size_t>(width_))};
  }
  /// The cell that contains a world point (may lie outside the map).
  Cell worldToCell(double x, double y) const;
  Cell worldToCell(const Vec2& p) const { return worldToCell(p.x(), p.y()); }
  /// World position of a cell's centre.
  Vec2 cellCenter(int i, int j) const {
    return origin_ + Vec2((i + 0.5) * resolution_, (j + 0.5) * resolution_);
  }
  Vec2 cellCenter(Cell c) const { return cellCenter(c.i, c.j); }
  /// Occupancy of the cell containing a world point.
  bool occupiedAt(const Vec2& p) const { return occupied(worldToCell(p)); }

  /// Raw cells, row-major, 1 = occupied.
  const std::vector<std::uint8_t>& data() const { return cells_; }
  std::vector<std::uint8_t>& mutableData() { return cells_; }
  std::size_t occupiedCount() const;
  /// The map's extent in world metres for messages: "x in [0, 50] m, y in [0, 40] m".
  std::string extentText() const;

  friend bool operator==(const GridMap& a, const GridMap& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.resolution_ == b.resolution_ &&
           a.origin_ == b.origin_ && a.cells_ == b.cells_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Vec2 origin_ = Vec2::Zero();
  std::vector<std::uint8_t> cells_;
};

}  // namespace sitenav
