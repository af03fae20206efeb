// Framed pictures: title, legend and scale bar in bands outside the map area, never over the map
// (golden-image style: regions and pixel colours, not exact bytes), on a map whose start pose is
// in a corner; and the plan picture of the CLI with every legend colour.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/read_file.hpp"
#include "sitenav/render/canvas.hpp"
#include "support/cli_run.hpp"

using namespace sitenav;

namespace {

RasterImage readPng(const std::string& path) {
  return decodePng(readFileBytes(path, 1u << 28), path);
}

std::array<int, 3> rgb(const RasterImage& img, int x, int y) {
  const std::size_t k = (static_cast<std::size_t>(y) * img.width + x) * img.channels;
  return {img.samples[k], img.samples[k + 1], img.samples[k + 2]};
}

std::array<int, 3> rgb(const render::Color& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}

/// Pixels of `color` (within 2 of 255 a channel: rounding) inside [x0, x1) x [y0, y1).
int count(const RasterImage& img, const std::array<int, 3>& color, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) {
      const auto p = rgb(img, x, y);
      n += std::abs(p[0] - color[0]) <= 2 && std::abs(p[1] - color[1]) <= 2 &&
           std::abs(p[2] - color[2]) <= 2;
    }
  return n;
}

// A 40 x 25 m yard, the start pose in its upper-left corner (where an unframed caption sits) and
// the target in the upper-right corner (where an unframed legend sits).
struct CornerSite {
  GridMap map{40, 25, 1.0};
  VehicleParams vehicle;
  Pose2 start{4.0, 21.0, 0.0};
  Pose2 goal{36.0, 21.0, 0.0};
  CornerSite() {
    vehicle.length_front = 2.0;
    vehicle.length_rear = 1.0;
    vehicle.width = 2.0;
    for (int i = 0; i < 40; ++i) map.set(i, 0, true);
  }
  void draw(const std::string& path, bool decorations) const {
    render::Canvas c(path, render::View::of(map, 16.0), render::Frame::standard(2));
    c.drawMap(map);
    c.drawPose(start, vehicle, render::colors::kStart, 3.0);
    c.drawPose(goal, vehicle, render::colors::kTarget, 3.0);
    if (!decorations) return;
    c.drawCaption(
        {"a title that is long enough to run over the whole map area if it were drawn there",
         "second line"});
    c.drawLegend({{"obstacle", render::colors::kObstacle, render::Swatch::Area},
                  {"start pose", render::colors::kStart, render::Swatch::Pose},
                  {"target pose", render::colors::kTarget, render::Swatch::Pose}});
    c.drawScaleBar();
  }
};

TEST(Frame, BandsSurroundTheMapArea) {
  test::TempDir dir;
  const GridMap map(40, 25, 1.0);
  const render::Frame f = render::Frame::standard(2);
  render::Canvas c(dir.path("a.png"), render::View::of(map, 16.0), f);
  const auto area = c.mapAreaPx();
  EXPECT_EQ(area[0], f.left);
  EXPECT_EQ(area[1], f.top);
  EXPECT_EQ(area[2], 640);
  EXPECT_EQ(area[3], 400);
  EXPECT_EQ(c.widthPx(), f.left + 640 + f.right);
  EXPECT_EQ(c.heightPx(), f.top + 400 + f.bottom);
  // The world's upper-left corner is the map area's upper-left pixel.
  EXPECT_NEAR(c.toPixel({0.0, 25.0}).x(), f.left, 1e-9);
  EXPECT_NEAR(c.toPixel({0.0, 25.0}).y(), f.top, 1e-9);
}

TEST(Frame, DecorationsLeaveTheMapAreaUntouched) {
  test::TempDir dir;
  const CornerSite site;
  site.draw(dir.path("bare.png"), false);
  site.draw(dir.path("decorated.png"), true);
  const RasterImage bare = readPng(dir.path("bare.png")), deco = readPng(dir.path("decorated.png"));
  ASSERT_EQ(bare.width, deco.width);
  ASSERT_EQ(bare.height, deco.height);
  const render::Frame f = render::Frame::standard(2);
  const int x0 = f.left, y0 = f.top, x1 = f.left + 640, y1 = f.top + 400;
  int differ = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) differ += rgb(bare, x, y) != rgb(deco, x, y);
  EXPECT_EQ(differ, 0) << "decorations drew over the map area";
  // The start pose in the corner is there, in its colour, and so is the target.
  const int start_px = count(deco, rgb(render::colors::kStart), x0, y0, x0 + 120, y0 + 120);
  EXPECT_GT(start_px, 50);
  EXPECT_GT(count(deco, rgb(render::colors::kTarget), x1 - 120, y0, x1, y0 + 120), 50);
  // The title is in the top band, the legend in the right band, the scale bar in the bottom band.
  EXPECT_GT(count(deco, {0, 0, 0}, 0, 0, deco.width, y0), 100);
  EXPECT_GT(count(deco, rgb(render::colors::kTarget), x1, y0, deco.width, deco.height), 10);
  EXPECT_GT(count(deco, {0, 0, 0}, x0, y1, x1, deco.height), 50);
  EXPECT_EQ(count(bare, {0, 0, 0}, 0, 0, deco.width, y0), 0);
}

TEST(Frame, PlanPictureOfACornerStartShowsEveryLegendColour) {
  if (test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
  test::TempDir dir;
  // 60 x 40 m, an obstacle in the middle; Thor starts in the upper-left corner of the yard.
  const std::string map = dir.file("corner.grid", test::fencedGrid(60, 40, [](int c, int r) {
                                     return c >= 28 && c < 32 && r >= 12 && r < 30;
                                   }));
  const std::string png = dir.path("plan.png");
  const auto r =
      test::runCli(dir, "plan --map " + map + " --start 8,32,0 --goal 50,10,-90 --image " + png);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const RasterImage img = readPng(png);
  const render::Frame f = render::Frame::standard(2);
  // The view is the whole yard (the box around the drive is clipped to the map).
  const double ppm = (img.width - f.left - f.right) / 60.0;
  const int map_h = static_cast<int>(std::ceil(40.0 * ppm - 1e-6));
  ASSERT_EQ(img.height, f.top + std::max(map_h, f.min_height) + f.bottom);
  // The start pose (rear axle at 8, 32; Thor reaches 6 m ahead, 3 m behind): its colour inside
  // the map area around it, which no band overlaps.
  const auto px = [&](double x, double y) {
    return std::array<int, 2>{f.left + static_cast<int>(x * ppm),
                              f.top + static_cast<int>((40.0 - y) * ppm)};
  };
  const auto lo = px(4.0, 35.0), hi = px(15.0, 29.0);
  EXPECT_GT(count(img, rgb(render::colors::kStart), lo[0], lo[1], hi[0], hi[1]), 50);
  // Every colour of the legend appears in the right band (swatches), the title in the top band.
  const int band_x = img.width - f.right;
  for (const render::Color& c :
       {render::colors::kObstacle, render::colors::kGrown, render::colors::kForward,
        render::colors::kStart, render::colors::kTarget, render::colors::kBackward})
    EXPECT_GT(count(img, rgb(c), band_x, f.top, img.width, img.height), 5)
        << c.r << " " << c.g << " " << c.b;
  EXPECT_GT(count(img, {0, 0, 0}, 0, 0, img.width, f.top), 100);
}

}  // namespace

namespace {

// Titles that fit (issue 27): a long failure message is wrapped at spaces into as many caption
// lines as it needs, each within the picture's width, every word kept; the band grows with it.
TEST(Frame, CaptionsAreWrappedToThePicturesWidth) {
  const GridMap map(40, 25, 1.0);
  const render::View view = render::View::of(map, 8.0);  // a narrow picture: 320 px of map
  const std::string message =
      "the start footprint overlaps an obstacle by 1.275 m at (40.50, 20.50); the target "
      "position (45.00, 20.00) lies in an obstacle (a plan keeps more than 0.250 m, and 2.3 mm "
      "more to prove it clear) " +
      std::string(90, 'x');  // a word wider than the picture, cut
  const render::FittedCaption c = render::fitCaption(view, {"plan: start_occupied", message});
  ASSERT_GE(c.lines.size(), 4u);
  EXPECT_EQ(c.lines.front(), "plan: start_occupied");
  const double room = render::captionRoom(view);
  EXPECT_GT(room, 300.0);
  std::string joined;
  for (std::size_t k = 0; k < c.lines.size(); ++k) {
    EXPECT_LE(render::captionTextWidth(c.lines[k], k == 0), room) << c.lines[k];
    if (k > 0) joined += c.lines[k] + (c.lines[k].find('x') == 0 ? "" : " ");
  }
  EXPECT_NE(joined.find("lies in an obstacle (a plan keeps more than 0.250 m,"), std::string::npos)
      << joined;
  EXPECT_NE(joined.find(std::string(90, 'x')), std::string::npos) << joined;
  EXPECT_EQ(c.frame.top, render::Frame::standard(static_cast<int>(c.lines.size())).top);
  // A short caption stays as it is.
  EXPECT_EQ(render::fitCaption(view, {"title", "line"}).lines.size(), 2u);
}

}  // namespace
