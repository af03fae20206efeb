#pragma once
/// \file The obstacles of a site as the configuration space reads them (issue 25 point 2, issue
/// 28 point 3): the padded obstacle bits, their boundary bits and the exact Euclidean distance
/// field at the cell corners, built in linear time in integers (squared distances in cells are
/// integers) and in about 4.3 bytes per cell.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <utility>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/padded_bits.hpp"

namespace sitenav {

/// Allocator of large grids: blocks of 4 MiB and more are aligned to 2 MiB and offered to the
/// kernel as transparent huge pages (one page fault per 2 MiB instead of per 4 KiB, the larger
/// part of filling a fresh field on a virtual machine), and elements are default-initialised
/// (no zeroing pass before the field is written). Elsewhere: malloc.
template <class T>
struct GridAllocator {
  using value_type = T;
  GridAllocator() = default;
  template <class U>
  GridAllocator(const GridAllocator<U>&) {}
  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
  template <class U>
  friend bool operator==(const GridAllocator&, const GridAllocator<U>&) {
    return true;
  }
};

/// GridAllocator's allocation: `bytes` from malloc, or for 4 MiB and more aligned to 2 MiB and
/// advised as huge pages. \throws std::bad_alloc.
void* allocateGrid(std::size_t bytes);

template <class T>
T* GridAllocator<T>::allocate(std::size_t n) {
  if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_alloc();
  return static_cast<T*>(allocateGrid(n * sizeof(T)));
}

/// Padded cells (I, J) are the map's cells (I - 1, J - 1) with a one-cell frame, which counts as
/// occupied (as does everything beyond it). Corner (A, B), A in [0, width + 2], B in
/// [0, height + 2], is the lower-left corner of padded cell (A, B). Immutable once built.
class ObstacleField {
 public:
  ObstacleField() = default;
  /// The field of `map`: distances up to `cap_m` [m] (a lower bound >= cap_m beyond it; a
  /// finite cap lets withChanges() update locally). \throws std::invalid_argument for a cap <= 0.
  explicit ObstacleField(const GridMap& map,
                         double cap_m = std::numeric_limits<double>::infinity());

  /// The field of `map`, which differs from this field's map only inside `changed` (map cells):
  /// with a finite cap only what the change can reach is redone; the result equals
  /// ObstacleField(map, cap). \throws std::invalid_argument for a map of another size or frame.
  ObstacleField withChanges(const GridMap& map, const CellRect& changed) const;

  /// Bytes an ObstacleField of a width x height map holds (and, within a few rows, the most its
  /// construction allocates): for memory limits before anything is allocated.
  static std::size_t bytesFor(std::size_t width, std::size_t height);

  bool empty() const { return dist_.empty(); }
  int paddedWidth() const { return pw_; }
  int paddedHeight() const { return ph_; }
  double resolution() const { return resolution_; }
  Vec2 origin() const { return origin_; }
  double cap() const { return cap_m_; }  ///< [m]

  /// Padded occupancy: bit (I, J) is the map's cell (I - 1, J - 1); the frame is occupied.
  const PaddedBits& occupancy() const { return occ_; }
  /// Occupied padded cells with a free 4-neighbour (the obstacles' boundary): the nearest point
  /// of the obstacles to a footprint that touches none of them lies on one of these.
  const PaddedBits& boundary() const { return boundary_; }
  /// Padded cell (I, J) is occupied; anything beyond the padded map is.
  bool occupied(int I, int J) const {
    return I < 0 || J < 0 || I >= pw_ || J >= ph_ || occ_.test(I, J);
  }
  /// [cells] exact distance of corner (A, B) to the nearest obstacle square, at most the cap,
  /// rounded down to float (a lower bound).
  float cornerDistance(int A, int B) const {
    return dist_[static_cast<std::size_t>(B) * (static_cast<std::size_t>(pw_) + 1) +
                 static_cast<std::size_t>(A)];
  }
  /// The corner row B (width + 3 values).
  const float* cornerRow(int B) const {
    return &dist_[static_cast<std::size_t>(B) * (static_cast<std::size_t>(pw_) + 1)];
  }

 private:
  // occ_ in the padded-cell rectangle and boundary_ one cell around it, from `map`.
  void updateCells(const GridMap& map, const CellRect& padded);
  // The distance field at the corners `write`, from the sites at the corners `from`.
  void updateField(const CellRect& from, const CellRect& write);

  int pw_ = 0, ph_ = 0;  // padded size (map + one cell frame)
  double resolution_ = 1.0;
  Vec2 origin_ = Vec2::Zero();
  double cap_m_ = std::numeric_limits<double>::infinity();
  PaddedBits occ_;
  PaddedBits boundary_;
  std::vector<float, GridAllocator<float>> dist_;  // (pw_ + 1) x (ph_ + 1) corners [cells]
};

}  // namespace sitenav
