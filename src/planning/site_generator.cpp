#include "sitenav/planning/site_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/planning/planning_map.hpp"

namespace sitenav {
namespace {

/// splitmix64: small, fast, and identical everywhere (std distributions are not portable).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed ^ 0x9E3779B97F4A7C15ULL) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t s_;
};

/// Rasterises shapes in world metres onto the grid (a cell is occupied when its centre is inside).
class Painter {
 public:
  explicit Painter(GridMap& m) : m_(m) {}

  /// Rectangle centred at c with half sides (hx, hy), rotated by `angle` [rad].
  void rect(const Vec2& c, double hx, double hy, double angle) {
    const double ca = std::cos(angle), sa = std::sin(angle);
    const double ex = std::abs(ca) * hx + std::abs(sa) * hy;
    const double ey = std::abs(sa) * hx + std::abs(ca) * hy;
    forBox(c, ex, ey, [&](const Vec2& p) {
      const Vec2 d = p - c;
      const double u = ca * d.x() + sa * d.y();
      const double v = -sa * d.x() + ca * d.y();
      return std::abs(u) <= hx && std::abs(v) <= hy;
    });
  }
  /// Ellipse centred at c with half axes (ax, ay), rotated by `angle`, edge roughened by `rough`
  /// (a material pile is not a perfect ellipse).
  void pile(const Vec2& c, double ax, double ay, double angle, double rough, double phase) {
    const double ca = std::cos(angle), sa = std::sin(angle);
    const double e = std::max(ax, ay) * (1.0 + rough);
    forBox(c, e, e, [&](const Vec2& p) {
      const Vec2 d = p - c;
      const double u = (ca * d.x() + sa * d.y()) / ax;
      const double v = (-sa * d.x() + ca * d.y()) / ay;
      const double th = std::atan2(v, u);
      const double r = 1.0 + rough * std::sin(3.0 * th + phase) * std::cos(2.0 * th - phase);
      return u * u + v * v <= r * r;
    });
  }

 private:
  template <class Inside>
  void forBox(const Vec2& c, double ex, double ey, Inside&& inside) {
    const Cell lo = m_.worldToCell(c.x() - ex, c.y() - ey);
    const Cell hi = m_.worldToCell(c.x() + ex, c.y() + ey);
    for (int j = std::max(0, lo.j); j <= std::min(m_.height() - 1, hi.j); ++j)
      for (int i = std::max(0, lo.i); i <= std::min(m_.width() - 1, hi.i); ++i)
        if (inside(m_.cellCenter(i, j))) m_.set(i, j, true);
  }
  GridMap& m_;
};

struct Box {  // axis-aligned plot area [x0, x1] x [y0, y1] in metres
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

/// Cuts [lo, hi] into plots separated by roads: returns the plot intervals.
std::vector<std::pair<double, double>> cutAxis(Rng& rng, double lo, double hi,
                                               const SiteGeneratorConfig& c) {
  std::vector<std::pair<double, double>> out;
  double x = lo + rng.uniform(c.road_min_m, c.road_max_m);
  while (hi - x > c.plot_min_m + c.road_min_m) {
    double len = rng.uniform(c.plot_min_m, c.plot_max_m);
    len = std::min(len, hi - x - c.road_min_m);
    out.emplace_back(x, x + len);
    x += len + rng.uniform(c.road_min_m, c.road_max_m);
  }
  return out;
}

void building(Rng& rng, Painter& p, const Box& b, double gap) {
  // One hall, sometimes L-shaped (two overlapping rectangles), kept `gap` inside the plot.
  const double w = rng.uniform(0.5, 0.9) * b.w(), h = rng.uniform(0.4, 0.85) * b.h();
  const double cx = rng.uniform(b.x0 + w / 2, b.x1 - w / 2);
  const double cy = rng.uniform(b.y0 + h / 2, b.y1 - h / 2);
  p.rect(Vec2(cx, cy), w / 2, h / 2, 0.0);
  if (rng.uniform() < 0.5) {
    const double w2 = rng.uniform(0.2, 0.4) * b.w(),
                 h2 = std::min(b.h() - gap, h + rng.uniform(5, 25));
    const double cx2 = rng.uniform() < 0.5 ? cx - w / 2 + w2 / 2 : cx + w / 2 - w2 / 2;
    const double cy2 = std::clamp(cy + (h2 - h) / 2 * (rng.uniform() < 0.5 ? 1 : -1), b.y0 + h2 / 2,
                                  b.y1 - h2 / 2);
    p.rect(Vec2(cx2, cy2), w2 / 2, h2 / 2, 0.0);
  }
}

void piles(Rng& rng, Painter& p, const Box& b, double gap) {
  // Material piles (sand, gravel, soil): roughened ellipses at least `gap` apart.
  std::vector<std::array<double, 3>> placed;  // x, y, radius
  const int want = rng.integer(3, 8);
  for (int tries = 0; tries < 60 && static_cast<int>(placed.size()) < want; ++tries) {
    const double r = rng.uniform(2.5, std::min(9.0, std::min(b.w(), b.h()) / 3.0));
    const double x = rng.uniform(b.x0 + r, b.x1 - r), y = rng.uniform(b.y0 + r, b.y1 - r);
    bool ok = true;
    for (const auto& q : placed)
      ok = ok && std::hypot(x - q[0], y - q[1]) > r * 1.3 + q[2] * 1.3 + gap;
    if (!ok) continue;
    placed.push_back({x, y, r});
    p.pile(Vec2(x, y), r, r * rng.uniform(0.55, 1.0), rng.uniform(0, kPi), 0.12,
           rng.uniform(0, 6.28));
  }
}

void containers(Rng& rng, Painter& p, const Box& b, double gap) {
  // Rows of 20 ft / 40 ft containers (6.1 / 12.2 m x 2.44 m) with aisles of at least `gap`.
  const bool along_x = rng.uniform() < 0.5;
  const double len = along_x ? b.w() : b.h();
  const double depth = along_x ? b.h() : b.w();
  const double aisle = gap + rng.uniform(0.0, 6.0);
  const double row_depth = rng.uniform() < 0.5 ? 2.44 : 4.88;  // single or double row
  for (double d = 0.0; d + row_depth <= depth; d += row_depth + aisle) {
    double s = rng.uniform(0.0, 6.0);
    while (true) {
      const double cl = rng.uniform() < 0.5 ? 6.1 : 12.2;
      if (s + cl > len) break;
      const double mid = s + cl / 2, mid_d = d + row_depth / 2;
      const Vec2 c = along_x ? Vec2(b.x0 + mid, b.y0 + mid_d) : Vec2(b.x0 + mid_d, b.y0 + mid);
      p.rect(c, (along_x ? cl : row_depth) / 2, (along_x ? row_depth : cl) / 2, 0.0);
      s += cl + (rng.uniform() < 0.25 ? rng.uniform(2.0, 4.0) : 0.2);
    }
  }
}

void walledPassage(Rng& rng, Painter& p, const Box& b, double gap) {
  // A corridor between two long walls (site hoardings, retaining walls), open at both ends,
  // sometimes with a dog-leg: the paper's Fig. 12b "passages with obstacles on both sides".
  const bool along_x = rng.uniform() < 0.5;
  const double len = along_x ? b.w() : b.h();
  const double depth = along_x ? b.h() : b.w();
  const double width = gap + rng.uniform(0.0, 4.0);
  const double t = 1.0;  // wall thickness [m]
  if (depth < width + 2 * t) return;
  const double mid = rng.uniform(width / 2 + t, depth - width / 2 - t);
  auto wall = [&](double s0, double s1, double off) {
    const double cs = (s0 + s1) / 2, hl = (s1 - s0) / 2;
    if (along_x)
      p.rect(Vec2(b.x0 + cs, b.y0 + off), hl, t / 2, 0.0);
    else
      p.rect(Vec2(b.x0 + off, b.y0 + cs), t / 2, hl, 0.0);
  };
  wall(0.0, len, mid - width / 2 - t / 2);
  wall(0.0, len, mid + width / 2 + t / 2);
  // Blocks of material behind the walls, out of the corridor.
  const double side = mid - width / 2 - t;
  if (side > 6.0) {
    const double bl = rng.uniform(0.3, 0.7) * len, bs = rng.uniform(0.0, len - bl);
    const double bd = std::min(side - 1.0, rng.uniform(3.0, 10.0));
    if (along_x)
      p.rect(Vec2(b.x0 + bs + bl / 2, b.y0 + bd / 2), bl / 2, bd / 2, 0.0);
    else
      p.rect(Vec2(b.x0 + bd / 2, b.y0 + bs + bl / 2), bd / 2, bl / 2, 0.0);
  }
}

}  // namespace

GridMap generateSite(const SiteGeneratorConfig& c) {
  if (!(c.size_m > 0.0) || !std::isfinite(c.size_m))
    throw std::invalid_argument("generateSite: size_m must be > 0");
  if (!(c.resolution > 0.0) || !std::isfinite(c.resolution))
    throw std::invalid_argument("generateSite: resolution must be > 0");
  const double cells = std::ceil(c.size_m / c.resolution);
  if (cells * cells > 1e8) throw std::invalid_argument("generateSite: more than 100 million cells");
  const int n = static_cast<int>(cells);
  GridMap m(n, n, c.resolution);
  Painter p(m);
  Rng rng(c.seed);
  const double s = n * c.resolution;
  const double ft = std::max(c.fence_thickness_m, c.resolution);
  // The fence around the yard.
  p.rect(Vec2(s / 2, ft / 2), s / 2, ft / 2, 0.0);
  p.rect(Vec2(s / 2, s - ft / 2), s / 2, ft / 2, 0.0);
  p.rect(Vec2(ft / 2, s / 2), ft / 2, s / 2, 0.0);
  p.rect(Vec2(s - ft / 2, s / 2), ft / 2, s / 2, 0.0);
  // Plots between a connected grid of roads; every object stays inside its plot, so the roads
  // (>= road_min_m wide) always connect the whole site.
  const double gap = std::max(c.min_passage_m, 0.0);
  const auto xs = cutAxis(rng, ft, s - ft, c);
  const auto ys = cutAxis(rng, ft, s - ft, c);
  for (const auto& [x0, x1] : xs)
    for (const auto& [y0, y1] : ys) {
      const Box b{x0, y0, x1, y1};
      const double u = rng.uniform();
      if (u < c.open_plot_share) {
        // An open storage / parking area: a few parked machines and skips, far apart.
        const int k = rng.integer(0, 3);
        for (int e = 0; e < k; ++e) {
          const double hl = rng.uniform(1.5, 4.5), hw = rng.uniform(1.0, 1.5);
          const double m = std::max(hl, hw) + 1.0;
          if (b.w() < 2 * m || b.h() < 2 * m) break;
          p.rect(Vec2(rng.uniform(b.x0 + m, b.x1 - m), rng.uniform(b.y0 + m, b.y1 - m)), hl, hw,
                 rng.uniform(0.0, kPi));
        }
        continue;
      }
      const double v = (u - c.open_plot_share) / (1.0 - c.open_plot_share);
      if (v < 0.3)
        building(rng, p, b, gap);
      else if (v < 0.55)
        piles(rng, p, b, gap);
      else if (v < 0.75)
        containers(rng, p, b, gap);
      else if (v < 0.92)
        walledPassage(rng, p, b, gap);
      else {
        // A mixed plot: a smaller building and piles on the other half.
        const bool split_x = b.w() > b.h();
        const Box a = split_x ? Box{b.x0, b.y0, b.x0 + b.w() * 0.45, b.y1}
                              : Box{b.x0, b.y0, b.x1, b.y0 + b.h() * 0.45};
        const Box r = split_x ? Box{b.x0 + b.w() * 0.45 + gap, b.y0, b.x1, b.y1}
                              : Box{b.x0, b.y0 + b.h() * 0.45 + gap, b.x1, b.y1};
        building(rng, p, a, gap);
        if (r.w() > 8 && r.h() > 8) piles(rng, p, r, gap);
      }
    }
  return m;
}

bool footprintFree(const PlanningMap& map, const Pose2& pose) {
  const GridMap& g = map.original();
  const auto fp = map.vehicle().footprint(pose);
  double x0 = fp[0].x(), x1 = x0, y0 = fp[0].y(), y1 = y0;
  for (const Vec2& q : fp) {
    x0 = std::min(x0, q.x());
    x1 = std::max(x1, q.x());
    y0 = std::min(y0, q.y());
    y1 = std::max(y1, q.y());
  }
  const Cell lo = g.worldToCell(x0, y0), hi = g.worldToCell(x1, y1);
  const Vec2 f = pose.heading(), l(-f.y(), f.x());
  const double hw = map.vehicle().width / 2.0, half = g.resolution() / 2.0;
  const double lf = map.vehicle().length_front, lr = map.vehicle().length_rear;
  for (int j = lo.j; j <= hi.j; ++j)
    for (int i = lo.i; i <= hi.i; ++i) {
      // Separating axes of a square cell and the rectangle: the two world axes (covered by the
      // bounding box) and the rectangle's own axes.
      const Vec2 d = g.cellCenter(i, j) - pose.position();
      const double rf = half * (std::abs(f.x()) + std::abs(f.y()));
      const double u = d.dot(f), v = d.dot(l);
      if (u + rf < -lr || u - rf > lf || std::abs(v) - rf > hw) continue;  // no overlap
      if (g.occupied(i, j)) return false;  // outside the map counts as occupied
    }
  return true;
}

std::vector<std::pair<Pose2, Pose2>> generateQueries(const PlanningMap& map, std::size_t n,
                                                     double min_dist, double max_dist,
                                                     std::uint64_t seed) {
  std::vector<std::pair<Pose2, Pose2>> out;
  const GridMap& grown = map.grown();
  if (grown.empty() || n == 0 || !(max_dist >= min_dist)) return out;
  // 8-connected components of the grown map's free space (the lattice lives inside them).
  std::vector<std::uint32_t> label(grown.cellCount(), 0);
  std::vector<std::uint32_t> stack;
  std::uint32_t next = 0;
  for (std::size_t idx = 0; idx < grown.cellCount(); ++idx) {
    if (grown.data()[idx] != 0 || label[idx] != 0) continue;
    label[idx] = ++next;
    stack.assign(1, static_cast<std::uint32_t>(idx));
    while (!stack.empty()) {
      const Cell c = grown.cellOfIndex(stack.back());
      stack.pop_back();
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (grown.occupied(c.i + di, c.j + dj)) continue;
          const std::size_t v = grown.index(c.i + di, c.j + dj);
          if (label[v] == 0) {
            label[v] = next;
            stack.push_back(static_cast<std::uint32_t>(v));
          }
        }
    }
  }
  Rng rng(seed);
  const Vec2 o = grown.origin();
  const double w = grown.width() * grown.resolution(), h = grown.height() * grown.resolution();
  auto randomPose = [&]() -> std::optional<Pose2> {
    for (int t = 0; t < 1000; ++t) {
      const Pose2 p{o.x() + rng.uniform(0, w), o.y() + rng.uniform(0, h), rng.uniform(-kPi, kPi)};
      if (grown.occupiedAt(p.position()) || !footprintFree(map, p)) continue;
      return p;
    }
    return std::nullopt;
  };
  const std::size_t max_attempts = 200 * n + 1000;
  for (std::size_t a = 0; a < max_attempts && out.size() < n; ++a) {
    const auto s = randomPose();
    if (!s) break;
    const std::uint32_t ls =
        label[grown.index(grown.worldToCell(s->position()).i, grown.worldToCell(s->position()).j)];
    for (int t = 0; t < 50; ++t) {
      const double r = rng.uniform(min_dist, max_dist), th = rng.uniform(-kPi, kPi);
      const Pose2 g{s->x + r * std::cos(th), s->y + r * std::sin(th), rng.uniform(-kPi, kPi)};
      const Cell gc = grown.worldToCell(g.position());
      if (grown.occupied(gc) || label[grown.index(gc.i, gc.j)] != ls || !footprintFree(map, g))
        continue;
      out.emplace_back(*s, g);
      break;
    }
  }
  return out;
}

const char* toString(ManoeuvreFamily f) {
  switch (f) {
    case ManoeuvreFamily::ParallelMove:
      return "parallel";
    case ManoeuvreFamily::Bay:
      return "bay";
    case ManoeuvreFamily::DeadEnd:
      return "dead_end";
    case ManoeuvreFamily::Yard:
      return "yard";
  }
  return "unknown";
}

namespace {

// A scene in its own frame (x along the start heading), placed on a map at a yaw about the map
// centre: rectangles to paint and the two poses.
struct Scene {
  double width_m = 80.0, height_m = 60.0;
  double yaw = 0.0;                          // of the whole scene in the world
  std::vector<std::array<double, 4>> boxes;  // centre x, y, half x, half y (scene frame)
  Pose2 start, goal;                         // scene frame, relative to the scene centre
};

Manoeuvre place(const Scene& sc, ManoeuvreFamily family, std::uint64_t seed) {
  Manoeuvre m;
  m.family = family;
  m.seed = seed;
  const double res = 0.5;
  m.map = GridMap(static_cast<int>(sc.width_m / res), static_cast<int>(sc.height_m / res), res);
  const Vec2 centre(0.5 * sc.width_m, 0.5 * sc.height_m);
  const double c = std::cos(sc.yaw), sn = std::sin(sc.yaw);
  const auto world = [&](double x, double y) -> Vec2 {
    return centre + Vec2(c * x - sn * y, sn * x + c * y);
  };
  Painter paint(m.map);
  for (const auto& b : sc.boxes) paint.rect(world(b[0], b[1]), b[2], b[3], sc.yaw);
  // The map's border is a fence.
  for (int i = 0; i < m.map.width(); ++i)
    m.map.set(i, 0, true), m.map.set(i, m.map.height() - 1, true);
  for (int j = 0; j < m.map.height(); ++j)
    m.map.set(0, j, true), m.map.set(m.map.width() - 1, j, true);
  const auto pose = [&](const Pose2& p) {
    const Vec2 w = world(p.x, p.y);
    return Pose2{w.x(), w.y(), normalizeAngle(p.yaw + sc.yaw)};
  };
  m.start = pose(sc.start);
  m.goal = pose(sc.goal);
  return m;
}

Scene parallelMove(Rng& rng) {
  Scene sc;
  const double side = rng.uniform(4.0, 8.0) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
  const double along = rng.uniform(-6.0, 6.0);
  const double ahead = rng.uniform(3.0, 8.0);  // gap from the front of the machine to the obstacle
  const bool turned = rng.uniform() < 0.5;
  sc.start = {0.0, 0.0, 0.0};
  sc.goal = {along, side, turned ? kPi : 0.0};
  // The obstacle in front of both poses (Fig. 13): a wall across, 20-34 m long.
  const double front = std::max(0.0, along) + 6.0 + ahead;
  sc.boxes.push_back({front + 1.0, 0.5 * side, 1.0, rng.uniform(10.0, 17.0)});
  sc.yaw = rng.uniform(-kPi, kPi);
  return sc;
}

Scene bay(Rng& rng) {
  Scene sc;
  sc.width_m = 90.0;
  sc.height_m = 70.0;
  const double gap = rng.uniform(4.8, 6.5), aisle = rng.uniform(14.0, 20.0);
  const double len = 12.2, wid = 2.5;  // a 40 ft container, its long side across the row
  // A row of containers below the aisle (their long axis along y), the bay between two of them.
  const double row_y = -0.5 * aisle - 0.5 * len;
  for (int k = -4; k <= 4; ++k) {
    if (k == 0) continue;
    const double x = k < 0 ? k * (wid + 0.3) - 0.5 * gap + 0.5 * wid + 0.3
                           : k * (wid + 0.3) + 0.5 * gap - 0.5 * wid - 0.3;
    sc.boxes.push_back({x, row_y, 0.5 * wid, 0.5 * len});
  }
  sc.boxes.push_back({0.0, row_y - 0.5 * len - 1.0, 6.0, 0.5});  // the bay's back wall
  // The row across the aisle.
  sc.boxes.push_back({0.0, 0.5 * aisle + 0.5 * len, 30.0, 0.5 * len});
  const double start_x = rng.uniform(-25.0, -12.0);
  sc.start = {start_x, rng.uniform(-2.0, 2.0), 0.0};
  // Reversed into the bay: heading out of it (+y), the rear axle 4-6 m inside the row.
  sc.goal = {rng.uniform(-0.1, 0.1) * (gap - 2.55), row_y + 0.5 * len - rng.uniform(4.0, 6.0),
             kPi / 2};
  sc.yaw = rng.uniform(-kPi, kPi);
  return sc;
}

Scene deadEnd(Rng& rng) {
  Scene sc;
  // Square: the machine, up to 26 m from the centre, stays clear of the map's fence at any yaw.
  sc.width_m = 72.0;
  sc.height_m = 72.0;
  const double w = rng.uniform(13.0, 17.0);
  // Walls along x, closed at the west end (x = -30).
  sc.boxes.push_back({0.0, 0.5 * w + 3.0, 40.0, 3.0});
  sc.boxes.push_back({0.0, -0.5 * w - 3.0, 40.0, 3.0});
  sc.boxes.push_back({-33.0, 0.0, 3.0, 0.5 * w + 6.0});
  const double x = rng.uniform(-20.0, -12.0), y = rng.uniform(-0.15, 0.15) * (w - 9.0);
  sc.start = {x, y, kPi};  // facing the dead end
  sc.goal = {x + rng.uniform(-3.0, 3.0), y, 0.0};
  sc.yaw = rng.uniform(-kPi, kPi);
  return sc;
}

}  // namespace

Manoeuvre generateManoeuvre(ManoeuvreFamily family, std::uint64_t seed) {
  Rng rng(seed * 0x2545F4914F6CDD1DULL + static_cast<std::uint64_t>(family));
  if (family == ManoeuvreFamily::Yard) {
    SiteGeneratorConfig sc;
    sc.size_m = std::round(rng.uniform(250.0, 1000.0));
    sc.seed = rng.next();
    Manoeuvre m;
    m.family = family;
    m.seed = seed;
    m.map = generateSite(sc);
    const PlanningMap pm(m.map, VehicleParams{});
    const auto q = generateQueries(pm, 1, 30.0, sc.size_m, rng.next());
    if (!q.empty()) {
      m.start = q.front().first;
      m.goal = q.front().second;
    }
    return m;
  }
  const Scene sc = family == ManoeuvreFamily::ParallelMove ? parallelMove(rng)
                   : family == ManoeuvreFamily::Bay        ? bay(rng)
                                                           : deadEnd(rng);
  return place(sc, family, seed);
}

}  // namespace sitenav
