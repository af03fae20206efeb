#pragma once
/// \file TPCAP parking cases (IEEE ITSC 2022 trajectory planning competition) for the peer
/// benchmark: the CSV loader and the polygon rasteriser that turns a case into a GridMap.
///
/// Format (see ../shared/data/README.md): one comma-separated row
///   x0, y0, theta0, xf, yf, thetaf, N, n_1 .. n_N, then the (x, y) vertex pairs of each polygon.
/// Poses are rear-axle poses in radians. Three cases (13-15) use projected coordinates around
/// 4.5e9 m; every case is shifted to a local frame (origin near its lower-left map corner) at load
/// time so that the rasteriser works with small numbers.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/io/error.hpp"

namespace sitenav::peers {

/// One parking problem in a local frame.
struct TpcapCase {
  std::string name;                         ///< e.g. "Case7"
  Pose2 start;                              ///< [m, rad] local frame
  Pose2 goal;                               ///< [m, rad] local frame
  std::vector<std::vector<Vec2>> polygons;  ///< obstacle polygons [m], local frame
  Vec2 shift = Vec2::Zero();                ///< [m] subtracted from the file's coordinates
};

/// Parses one TPCAP row. \throws InputError naming `source` for anything malformed
/// (non-numbers, wrong counts, polygons with fewer than 3 vertices, non-finite values).
inline TpcapCase parseTpcap(const std::string& text, const std::string& source) {
  std::vector<double> v;
  {
    std::string item;
    std::stringstream ss(text);
    while (std::getline(ss, item, ',')) {
      // Trailing newline / blank fields at the end of the row are not values.
      const auto first = item.find_first_not_of(" \t\r\n");
      if (first == std::string::npos) continue;
      std::size_t used = 0;
      double d = 0.0;
      try {
        d = std::stod(item.substr(first), &used);
      } catch (const std::exception&) {
        throw InputError(
            source, "field " + std::to_string(v.size() + 1) + " is not a number: '" + item + "'");
      }
      if (item.substr(first + used).find_first_not_of(" \t\r\n") != std::string::npos)
        throw InputError(source, "field " + std::to_string(v.size() + 1) +
                                     " has trailing characters: '" + item + "'");
      if (!std::isfinite(d))
        throw InputError(source, "field " + std::to_string(v.size() + 1) + " is not finite");
      v.push_back(d);
    }
  }
  if (v.size() < 7) throw InputError(source, "needs at least 7 fields (start, goal, N)");
  const double n_obst = v[6];
  if (n_obst < 0 || n_obst != std::floor(n_obst) || n_obst > 100000)
    throw InputError(source, "obstacle count N must be a non-negative integer");
  const auto n = static_cast<std::size_t>(n_obst);
  if (v.size() < 7 + n) throw InputError(source, "row ends inside the vertex counts");
  std::vector<std::size_t> counts;
  std::size_t total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = v[7 + k];
    if (c < 3 || c != std::floor(c) || c > 100000)
      throw InputError(
          source, "vertex count of obstacle " + std::to_string(k + 1) + " must be an integer >= 3");
    counts.push_back(static_cast<std::size_t>(c));
    total += counts.back();
  }
  if (v.size() != 7 + n + 2 * total)
    throw InputError(source, "expected " + std::to_string(7 + n + 2 * total) + " fields, found " +
                                 std::to_string(v.size()));

  TpcapCase c;
  c.name = source;
  // Local frame: a whole-metre origin below both poses, so the numbers stay small and a
  // cell boundary of any resolution that divides 1 m stays on a whole metre.
  c.shift = Vec2(std::floor(std::min(v[0], v[3])), std::floor(std::min(v[1], v[4])));
  c.start = {v[0] - c.shift.x(), v[1] - c.shift.y(), normalizeAngle(v[2])};
  c.goal = {v[3] - c.shift.x(), v[4] - c.shift.y(), normalizeAngle(v[5])};
  std::size_t at = 7 + n;
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<Vec2> poly;
    for (std::size_t q = 0; q < counts[k]; ++q, at += 2)
      poly.emplace_back(v[at] - c.shift.x(), v[at + 1] - c.shift.y());
    c.polygons.push_back(std::move(poly));
  }
  return c;
}

/// Reads a TPCAP case file. \throws InputError when it cannot be read or parsed.
inline TpcapCase loadTpcap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open TPCAP case");
  std::stringstream ss;
  ss << in.rdbuf();
  TpcapCase c = parseTpcap(ss.str(), path);
  const auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.size() > 4 && base.substr(base.size() - 4) == ".csv") base.resize(base.size() - 4);
  c.name = base;
  return c;
}

namespace detail {
/// Even-odd point-in-polygon test.
inline bool pointInPolygon(const Vec2& p, const std::vector<Vec2>& poly) {
  bool in = false;
  for (std::size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++) {
    const Vec2& pa = poly[a];
    const Vec2& pb = poly[b];
    if ((pa.y() > p.y()) != (pb.y() > p.y())) {
      const double x = pa.x() + (p.y() - pa.y()) * (pb.x() - pa.x()) / (pb.y() - pa.y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

/// Does the closed segment p-q meet the closed axis-aligned box [lo, hi]? (Liang-Barsky clip.)
inline bool segmentHitsBox(const Vec2& p, const Vec2& q, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec2 d = q - p;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (p[axis] < lo[axis] || p[axis] > hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - p[axis]) / d[axis];
    double tb = (hi[axis] - p[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}
}  // namespace detail

/// Rasterises polygons conservatively: a cell is occupied iff its closed square meets the
/// polygon (interior or boundary). A free cell therefore never holds obstacle area, so a
/// footprint that clears every occupied cell clears the true polygons too; the price is that
/// obstacles grow by less than one cell (0.1 m at the benchmark's resolution).
inline void rasterizePolygons(GridMap& map, const std::vector<std::vector<Vec2>>& polygons) {
  const double res = map.resolution();
  const Vec2 o = map.origin();
  for (const auto& poly : polygons) {
    if (poly.size() < 3) continue;
    Vec2 lo = poly[0];
    Vec2 hi = poly[0];
    for (const Vec2& p : poly) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - o.x()) / res)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - o.y()) / res)));
    const int i1 = std::min(map.width() - 1, static_cast<int>(std::floor((hi.x() - o.x()) / res)));
    const int j1 = std::min(map.height() - 1, static_cast<int>(std::floor((hi.y() - o.y()) / res)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        if (map.occupied(i, j)) continue;
        const Vec2 clo = o + Vec2(i * res, j * res);
        const Vec2 chi = clo + Vec2(res, res);
        bool hit = detail::pointInPolygon(map.cellCenter(i, j), poly);
        for (std::size_t a = 0, b = poly.size() - 1; !hit && a < poly.size(); b = a++)
          hit = detail::segmentHitsBox(poly[b], poly[a], clo, chi);
        if (hit) map.set(i, j, true);
      }
    }
  }
}

/// The case as a grid: the area of interest (the box around start and goal grown by `margin`
/// metres, as the TPCAP rules define it) at `resolution`, polygons rasterised; everything
/// outside the area is occupied (GridMap convention).
inline GridMap tpcapGrid(const TpcapCase& c, double resolution, double margin = 8.0) {
  const Vec2 lo = c.start.position().cwiseMin(c.goal.position()) - Vec2(margin, margin);
  const Vec2 hi = c.start.position().cwiseMax(c.goal.position()) + Vec2(margin, margin);
  // Snap the origin down to the resolution so cell edges sit on round coordinates.
  const Vec2 origin((std::floor(lo.x() / resolution)) * resolution,
                    (std::floor(lo.y() / resolution)) * resolution);
  const int w = static_cast<int>(std::ceil((hi.x() - origin.x()) / resolution));
  const int h = static_cast<int>(std::ceil((hi.y() - origin.y()) / resolution));
  GridMap map(w, h, resolution, origin);
  rasterizePolygons(map, c.polygons);
  return map;
}

}  // namespace sitenav::peers
