#pragma once
/// \file Fast exact test "does the machine's footprint rectangle overlap an occupied cell?" for
/// the OMPL state validity checker. The verdict on every finished path (sitenav's and the
/// peers') comes from the project's own footprint checker; this class only has to be fast and
/// never more lenient than that verdict, so it treats cells as closed squares and outside as
/// occupied.
///
/// Speed: per column prefix counts of occupied cells make the test O(columns the rectangle
/// spans) instead of O(cells under it): ~10 columns for Thor at 1 m, ~50 for a car at 0.1 m.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav::peers {

class FootprintGrid {
 public:
  /// \param margin [m] the rectangle is inflated by this much on every side.
  FootprintGrid(const GridMap& map, const VehicleParams& vehicle, double margin)
      : map_(&map), vehicle_(vehicle), margin_(margin) {
    const int w = map.width();
    const int h = map.height();
    prefix_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h + 1), 0);
    for (int i = 0; i < w; ++i) {
      std::uint32_t* col = &prefix_[static_cast<std::size_t>(i) * static_cast<std::size_t>(h + 1)];
      for (int j = 0; j < h; ++j) col[j + 1] = col[j] + (map.occupied(i, j) ? 1u : 0u);
    }
  }

  double margin() const { return margin_; }

  /// True iff the (inflated) footprint at `p` touches an occupied cell or leaves the map.
  bool collides(const Pose2& p) const {
    const Vec2 f = p.heading();
    const Vec2 l(-f.y(), f.x());
    const Vec2 o = p.position();
    const double hw = vehicle_.width / 2.0 + margin_;
    const double front = vehicle_.length_front + margin_;
    const double rear = vehicle_.length_rear + margin_;
    const std::array<Vec2, 4> c = {o - rear * f - hw * l, o + front * f - hw * l,
                                   o + front * f + hw * l, o - rear * f + hw * l};
    const double res = map_->resolution();
    const Vec2 org = map_->origin();
    double xmin = c[0].x();
    double xmax = c[0].x();
    for (const Vec2& q : c) {
      xmin = std::min(xmin, q.x());
      xmax = std::max(xmax, q.x());
    }
    const int i0 = static_cast<int>(std::floor((xmin - org.x()) / res));
    const int i1 = static_cast<int>(std::floor((xmax - org.x()) / res));
    if (i0 < 0 || i1 >= map_->width()) return true;
    const int h = map_->height();
    for (int i = i0; i <= i1; ++i) {
      // The rectangle's y-extent over the column strip [xa, xb]: a convex polygon clipped to a
      // strip has its extreme y at the clipped ends of its edges.
      const double xa = std::max(xmin, org.x() + i * res);
      const double xb = std::min(xmax, org.x() + (i + 1) * res);
      double ylo = std::numeric_limits<double>::infinity();
      double yhi = -ylo;
      for (int e = 0; e < 4; ++e) {
        const Vec2& a = c[e];
        const Vec2& b = c[(e + 1) % 4];
        const double ex0 = std::min(a.x(), b.x());
        const double ex1 = std::max(a.x(), b.x());
        if (ex1 < xa || ex0 > xb) continue;
        if (b.x() == a.x()) {
          ylo = std::min({ylo, a.y(), b.y()});
          yhi = std::max({yhi, a.y(), b.y()});
          continue;
        }
        for (double x : {std::max(xa, ex0), std::min(xb, ex1)}) {
          const double y = a.y() + (x - a.x()) * (b.y() - a.y()) / (b.x() - a.x());
          ylo = std::min(ylo, y);
          yhi = std::max(yhi, y);
        }
      }
      if (ylo > yhi) continue;  // numerically empty strip
      const int j0 = static_cast<int>(std::floor((ylo - org.y()) / res));
      const int j1 = static_cast<int>(std::floor((yhi - org.y()) / res));
      if (j0 < 0 || j1 >= h) return true;
      const std::uint32_t* col =
          &prefix_[static_cast<std::size_t>(i) * static_cast<std::size_t>(h + 1)];
      if (col[j1 + 1] != col[j0]) return true;
    }
    return false;
  }

  /// Brute-force reference (every cell in the bounding box, square-vs-rectangle separating axis
  /// test); used by the bench's self-check.
  bool collidesReference(const Pose2& p) const {
    const Vec2 f = p.heading();
    const Vec2 l(-f.y(), f.x());
    const double hw = vehicle_.width / 2.0 + margin_;
    const double front = vehicle_.length_front + margin_;
    const double rear = vehicle_.length_rear + margin_;
    const Vec2 o = p.position();
    const std::array<Vec2, 4> c = {o - rear * f - hw * l, o + front * f - hw * l,
                                   o + front * f + hw * l, o - rear * f + hw * l};
    const double res = map_->resolution();
    double xmin = c[0].x(), xmax = c[0].x(), ymin = c[0].y(), ymax = c[0].y();
    for (const Vec2& q : c) {
      xmin = std::min(xmin, q.x());
      xmax = std::max(xmax, q.x());
      ymin = std::min(ymin, q.y());
      ymax = std::max(ymax, q.y());
    }
    const Cell a = map_->worldToCell(xmin, ymin);
    const Cell b = map_->worldToCell(xmax, ymax);
    // A convex footprint leaves the map iff its bounding box does (outside = occupied).
    if (!map_->inside(a) || !map_->inside(b)) return true;
    for (int j = a.j; j <= b.j; ++j) {
      for (int i = a.i; i <= b.i; ++i) {
        if (!map_->occupied(i, j)) continue;
        const Vec2 lo = map_->origin() + Vec2(i * res, j * res);
        const Vec2 hi = lo + Vec2(res, res);
        // Separating axes: x, y (the box's) and f, l (the rectangle's).
        if (hi.x() < xmin || lo.x() > xmax || hi.y() < ymin || lo.y() > ymax) continue;
        bool separated = false;
        for (const Vec2& axis : {f, l}) {
          const double r0 = axis.dot(o);
          const double rlo = axis == f ? r0 - rear : r0 - hw;
          const double rhi = axis == f ? r0 + front : r0 + hw;
          double blo = std::numeric_limits<double>::infinity();
          double bhi = -blo;
          for (const Vec2& q : {lo, hi, Vec2(lo.x(), hi.y()), Vec2(hi.x(), lo.y())}) {
            blo = std::min(blo, axis.dot(q));
            bhi = std::max(bhi, axis.dot(q));
          }
          if (bhi < rlo || blo > rhi) separated = true;
        }
        if (!separated) return true;
      }
    }
    return false;
  }

 private:
  const GridMap* map_;
  VehicleParams vehicle_;
  double margin_;
  std::vector<std::uint32_t> prefix_;  ///< per column: occupied cells in rows [0, j)
};

}  // namespace sitenav::peers
