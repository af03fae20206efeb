// Geometry of a changing site: boxes on the grid, oriented rectangles, movers on their paths.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/navigation/site_changes.hpp"

using namespace sitenav;

TEST(SiteChanges, BoxCellsAreThoseWhoseCentresLieInside) {
  GridMap map(20, 10, 1.0);
  // 4 m along x, 2 m across, centred at (10, 5): centres x 8.5..11.5, y 4.5, 5.5.
  const std::vector<Cell> cells = cellsInside(map, SiteBox{10.0, 5.0, 0.0, 4.0, 2.0});
  EXPECT_EQ(cells.size(), 8u);
  for (const Cell& c : cells) {
    EXPECT_GE(c.i, 8);
    EXPECT_LE(c.i, 11);
    EXPECT_GE(c.j, 4);
    EXPECT_LE(c.j, 5);
  }
  // Turned by 90 degrees: 2 along x, 4 along y.
  EXPECT_EQ(cellsInside(map, SiteBox{10.0, 5.0, kPi / 2, 4.0, 2.0}).size(), 8u);
  EXPECT_TRUE(cellsInside(map, SiteBox{100.0, 5.0, 0.0, 4.0, 2.0}).empty());  // off the map
}

TEST(SiteChanges, RectanglesOverlapByTheSeparatingAxes) {
  const OrientedBox a{Vec2(0, 0), 0.0, 2.0, 1.0};
  EXPECT_TRUE(overlap(a, OrientedBox{Vec2(3.9, 0), 0.0, 2.0, 1.0}));
  EXPECT_FALSE(overlap(a, OrientedBox{Vec2(4.1, 0), 0.0, 2.0, 1.0}));
  EXPECT_TRUE(overlap(a, OrientedBox{Vec2(4.1, 0), 0.0, 2.0, 1.0}, 0.1));  // margin 0.1 each side
  // Diamond beside a corner: apart although the bounding boxes overlap.
  EXPECT_FALSE(overlap(a, OrientedBox{Vec2(2.9, 1.9), kPi / 4, 0.5, 0.5}));
  EXPECT_NEAR(distance(a, OrientedBox{Vec2(6.0, 0), 0.0, 2.0, 1.0}), 2.0, 1e-12);
  EXPECT_NEAR(distance(Vec2(3.0, 2.0), a), std::hypot(1.0, 1.0), 1e-12);
  EXPECT_EQ(distance(Vec2(1.0, 0.5), a), 0.0);
}

TEST(SiteChanges, TheMachinesFootprintSitsAheadOfItsRearAxle) {
  const VehicleParams thor;  // 6 m ahead, 3 m behind, 2.55 m wide
  const OrientedBox b = footprintBox(Pose2{10.0, 5.0, 0.0}, thor);
  EXPECT_NEAR(b.centre.x(), 11.5, 1e-12);
  EXPECT_NEAR(b.half_length, 4.5, 1e-12);
  EXPECT_NEAR(b.half_width, 1.275, 1e-12);
}

TEST(SiteChanges, MoversStandDriveAndLoop) {
  Mover m;
  m.speed = 2.0;
  m.start_t = 5.0;
  m.path = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)};
  EXPECT_EQ(moverAt(m, 3.0).box.centre, Vec2(0, 0));  // before start_t: at the first point
  EXPECT_EQ(moverAt(m, 3.0).velocity, Vec2(0, 0));
  const MoverState a = moverAt(m, 7.0);  // 4 m along the first piece
  EXPECT_NEAR(a.box.centre.x(), 4.0, 1e-12);
  EXPECT_NEAR(a.velocity.x(), 2.0, 1e-12);
  const MoverState b = moverAt(m, 11.0);  // 12 m: 2 m up the second piece, heading +y
  EXPECT_NEAR(b.box.centre.y(), 2.0, 1e-12);
  EXPECT_NEAR(b.box.yaw, kPi / 2, 1e-12);
  EXPECT_EQ(moverAt(m, 100.0).box.centre, Vec2(10, 10));  // arrived: stands at the end
  m.loop = true;
  const MoverState c = moverAt(m, 5.0 + 13.0);  // 26 m of a 20 m path: back 6 m from the end
  EXPECT_NEAR(c.box.centre.x(), 10.0, 1e-12);
  EXPECT_NEAR(c.box.centre.y(), 4.0, 1e-12);
  EXPECT_NEAR(c.velocity.y(), -2.0, 1e-12);
}

TEST(SiteChanges, ABoxThatGoesLeavesTheOriginalAndTheBoxesStillThere) {
  GridMap original(20, 20, 1.0);
  original.set(5, 5, true);
  GridMap map = original;
  const SiteBox a{5.0, 5.0, 0.0, 4.0, 4.0}, b{8.0, 5.0, 0.0, 4.0, 2.0};
  const CellRect ra = applyBox(map, original, a, true);
  EXPECT_EQ(ra, (CellRect{3, 3, 6, 6}));
  applyBox(map, original, b, true);
  EXPECT_TRUE(map.occupied(6, 5));
  applyBox(map, original, a, false, {b});
  EXPECT_TRUE(map.occupied(5, 5));   // the original obstacle
  EXPECT_TRUE(map.occupied(6, 5));   // still b's
  EXPECT_FALSE(map.occupied(4, 4));  // a's alone: free again
}
