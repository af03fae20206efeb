// The built-in construction site of the demo (see demo_site.hpp for the layout).
#include "sitenav/grid/demo_site.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace sitenav {
namespace {

constexpr int kWidth = 200;   // [cells] = [m]
constexpr int kHeight = 120;  // [cells] = [m]

/// Marks every cell whose centre lies in [x0, x1) x [y0, y1) (world metres).
void fillRect(GridMap& m, double x0, double y0, double x1, double y1) {
  const double r = m.resolution();
  const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - m.origin().x()) / r - 0.5)));
  const int i1 = std::min(m.width(), static_cast<int>(std::ceil((x1 - m.origin().x()) / r - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - m.origin().y()) / r - 0.5)));
  const int j1 = std::min(m.height(), static_cast<int>(std::ceil((y1 - m.origin().y()) / r - 0.5)));
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) m.set(i, j, true);
}

/// Marks every cell whose centre lies within `radius` of (cx, cy): a material pile.
void fillDisc(GridMap& m, double cx, double cy, double radius) {
  for (int j = 0; j < m.height(); ++j) {
    for (int i = 0; i < m.width(); ++i) {
      const Vec2 c = m.cellCenter(i, j);
      if ((c - Vec2(cx, cy)).squaredNorm() <= radius * radius) m.set(i, j, true);
    }
  }
}

/// Marks every cell whose centre lies inside a simple polygon (even-odd rule).
void fillPolygon(GridMap& m, std::initializer_list<Vec2> pts) {
  const std::vector<Vec2> p(pts);
  for (int j = 0; j < m.height(); ++j) {
    for (int i = 0; i < m.width(); ++i) {
      const Vec2 c = m.cellCenter(i, j);
      bool in = false;
      for (std::size_t a = 0, b = p.size() - 1; a < p.size(); b = a++) {
        if ((p[a].y() > c.y()) != (p[b].y() > c.y()) &&
            c.x() < (p[b].x() - p[a].x()) * (c.y() - p[a].y()) / (p[b].y() - p[a].y()) + p[a].x()) {
          in = !in;
        }
      }
      if (in) m.set(i, j, true);
    }
  }
}

}  // namespace

GridMap demoSite() {
  GridMap m(kWidth, kHeight, 1.0);

  // Site fence, 1 m, all round.
  fillRect(m, 0, 0, kWidth, 1);
  fillRect(m, 0, kHeight - 1, kWidth, kHeight);
  fillRect(m, 0, 0, 1, kHeight);
  fillRect(m, kWidth - 1, 0, kWidth, kHeight);

  // --- West yard ------------------------------------------------------------------------------
  // Site office: two rows of three 6 m x 3 m containers, a toilet unit and a skip beside them.
  for (double x : {5.0, 13.0, 21.0}) {
    fillRect(m, x, 103, x + 6, 106);
    fillRect(m, x, 109, x + 6, 112);
  }
  fillRect(m, 30, 109, 32, 112);
  fillRect(m, 30, 102, 35, 105);
  // Gravel pile right on the straight line east: the long drive must go around it (Fig. 12a).
  fillDisc(m, 52, 38, 5.5);
  // Sand piles in the north of the yard.
  fillDisc(m, 47, 95, 6.0);
  fillDisc(m, 62, 101, 4.5);
  // Precast concrete elements stacked 6 m in front of the parallel-move start (Fig. 13).
  fillRect(m, 42, 53, 45, 72);
  // A skip and a parked roller in the south.
  fillRect(m, 68, 12, 74, 15);
  fillRect(m, 8, 8, 12, 10);

  // --- Construction fence and the walled passage between the yards ----------------------------
  // The fence at x = 85 closes the site from south to north except for the passage, whose two
  // walls run 40 m east; 18 m between the walls leaves about 14 m after region growing.
  fillRect(m, 85, 1, 86, 49);
  fillRect(m, 85, 69, 86, kHeight - 1);
  fillRect(m, 85, 49, 125, 50);
  fillRect(m, 85, 68, 125, 69);

  // --- East yard ------------------------------------------------------------------------------
  // Building under construction: outer walls with a 4 m opening in the south and east walls,
  // and a grid of columns inside.
  fillRect(m, 92, 78, 104, 79);
  fillRect(m, 108, 78, 122, 79);
  fillRect(m, 92, 111, 122, 112);
  fillRect(m, 92, 78, 93, 112);
  fillRect(m, 121, 78, 122, 92);
  fillRect(m, 121, 96, 122, 112);
  for (double x : {98.0, 104.0, 110.0, 116.0})
    for (double y : {84.0, 90.0, 96.0, 102.0}) fillRect(m, x, y, x + 1, y + 1);
  // Tower crane base beside the building.
  fillRect(m, 127, 100, 133, 106);
  // Stacked rebar and pipes along the north fence.
  fillRect(m, 138, 110, 152, 113);
  fillRect(m, 156, 111, 172, 114);
  // The open excavation pit (an octagon, 38 m x 30 m) and its spoil heap.
  fillPolygon(
      m,
      {{148, 72}, {176, 72}, {182, 78}, {182, 96}, {176, 102}, {150, 102}, {144, 96}, {144, 78}});
  fillDisc(m, 191, 88, 5.0);
  // Storage yard south of the passage: formwork stacks; material containers further east.
  fillRect(m, 96, 18, 112, 24);
  fillRect(m, 96, 30, 112, 36);
  fillRect(m, 140, 10, 146, 13);
  fillRect(m, 150, 10, 156, 13);
  fillRect(m, 172, 22, 182, 25);
  return m;
}

std::vector<DemoTask> demoTasks() {
  return {
      // West yard, heading east, to the south edge of the excavation pit heading north: through
      // the passage and around the gravel pile.
      {Pose2{20.0, 30.0, 0.0}, Pose2{160.0, 58.0, deg2rad(90.0)}, "long_drive"},
      // 5 m to the left, same heading, with the concrete stack 6 m in front of the machine.
      {Pose2{30.0, 60.0, 0.0}, Pose2{30.0, 65.0, 0.0}, "parallel_move"},
  };
}

}  // namespace sitenav
