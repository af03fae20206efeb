// Canvas: files are written in the right format, the map layers have the paper's colours at the
// right pixels, and bad paths fail with InputError.
#include <cairo/cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "sitenav/grid/block_map.hpp"
#include "sitenav/grid/region_growing.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/render/canvas.hpp"

namespace fs = std::filesystem;
using namespace sitenav;
using namespace sitenav::render;

namespace {

/// A fresh temporary folder per test, removed afterwards.
class CanvasTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sitenav_render_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

struct Rgba {
  int r, g, b, a;
};

/// Reads one pixel of a PNG back through Cairo (un-premultiplied).
Rgba pixelAt(const std::string& png, int x, int y) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  Rgba out{-1, -1, -1, -1};
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS && x >= 0 && y >= 0 &&
      x < cairo_image_surface_get_width(s) && y < cairo_image_surface_get_height(s)) {
    cairo_surface_flush(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
    const int a = static_cast<int>(v >> 24);
    auto un = [a](std::uint32_t c) { return a == 0 ? 0 : static_cast<int>((c * 255 + a / 2) / a); };
    out = {un((v >> 16) & 255), un((v >> 8) & 255), un(v & 255), a};
  }
  cairo_surface_destroy(s);
  return out;
}

std::pair<int, int> imageSize(const std::string& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  std::pair<int, int> wh{cairo_image_surface_get_width(s), cairo_image_surface_get_height(s)};
  cairo_surface_destroy(s);
  return wh;
}

/// The pixel at the centre of a cell.
std::pair<int, int> pixelOfCell(const Canvas& c, const GridMap& m, int i, int j) {
  const Vec2 p = c.toPixel(m.cellCenter(i, j));
  return {static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))};
}

/// 40 x 30 cells of 0.5 m with one obstacle cell at (10, 8) and one at (30, 20).
GridMap smallMap() {
  GridMap m(40, 30, 0.5, Vec2(-3.0, 2.0));
  m.set(10, 8, true);
  m.set(30, 20, true);
  return m;
}

void expectColor(const Rgba& px, const Color& c, int tol = 3) {
  EXPECT_EQ(px.a, 255);
  EXPECT_NEAR(px.r, c.r * 255, tol);
  EXPECT_NEAR(px.g, c.g * 255, tol);
  EXPECT_NEAR(px.b, c.b * 255, tol);
}

/// Cairo keeps font caches for the life of the process; hand them back at the end so that
/// LeakSanitizer (the ASan run of the suite) sees only real leaks.
class ReleaseCairoCaches : public ::testing::Environment {
 public:
  void TearDown() override { cairo_debug_reset_static_data(); }
};
const auto* const kReleaseCaches = ::testing::AddGlobalTestEnvironment(new ReleaseCairoCaches);

}  // namespace

/// Fontconfig's configuration lives until exit by design (only FcFini frees it, and cairo does
/// not call it): not a leak of ours. LeakSanitizer reads this hook in sanitizer builds.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

TEST_F(CanvasTest, WritesNonEmptyPngAndSvg) {
  const GridMap m = smallMap();
  const GridMap g = regionGrowing(m, 2);
  for (const char* name : {"a.png", "b.svg", "C.PNG"}) {
    {
      Canvas c(file(name), View::of(m, 16.0));
      c.drawMap(m, &g);
      c.drawPolyline({{0, 5}, {10, 10}, {12, 15}}, colors::kForward);
      c.drawPose({2.0, 6.0, 0.3}, VehicleParams{}, colors::kStart);
      c.drawScaleBar();
      c.finish();
    }
    ASSERT_TRUE(fs::exists(file(name))) << name;
    EXPECT_GT(fs::file_size(file(name)), 200u) << name;
  }
  std::ifstream png(file("a.png"), std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream svg(file("b.svg"));
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

TEST_F(CanvasTest, DestructorWritesWithoutFinish) {
  const GridMap m = smallMap();
  { Canvas c(file("d.png"), View::of(m, 8.0)); }
  EXPECT_GT(fs::file_size(file("d.png")), 0u);
}

TEST_F(CanvasTest, LayersHaveThePapersColours) {
  const GridMap m = smallMap();
  const GridMap g = regionGrowing(m, 2);
  const GridMap b = makeBlockMap(g, 8);
  const std::string png = file("layers.png");
  Canvas c(png, View::of(m, 12.0));
  c.drawMap(m, &g, &b);
  c.finish();
  // Original obstacle cells are black.
  auto [ox, oy] = pixelOfCell(c, m, 10, 8);
  expectColor(pixelAt(png, ox, oy), colors::kObstacle);
  auto [ox2, oy2] = pixelOfCell(c, m, 30, 20);
  expectColor(pixelAt(png, ox2, oy2), colors::kObstacle);
  // Grown (but not original) cells are orange: two cells to the left and up of (10, 8).
  for (auto [i, j] : {std::pair{8, 8}, std::pair{12, 10}, std::pair{10, 6}}) {
    ASSERT_TRUE(g.occupied(i, j));
    auto [gx, gy] = pixelOfCell(c, m, i, j);
    expectColor(pixelAt(png, gx, gy), colors::kGrown);
  }
  // A block cell that is neither grown nor an obstacle is translucent green over white.
  ASSERT_FALSE(g.occupied(15, 15));
  ASSERT_TRUE(b.occupiedAt(m.cellCenter(15, 15)));
  auto [bx, by] = pixelOfCell(c, m, 15, 15);
  const Rgba green = pixelAt(png, bx, by);
  const Color& k = colors::kBlock;
  expectColor(green, {k.r * k.a + (1 - k.a), k.g * k.a + (1 - k.a), k.b * k.a + (1 - k.a)});
  // Free cells far from anything are white.
  ASSERT_FALSE(b.occupiedAt(m.cellCenter(35, 2)));
  auto [fx, fy] = pixelOfCell(c, m, 35, 2);
  expectColor(pixelAt(png, fx, fy), {1, 1, 1});
}

TEST_F(CanvasTest, WorldYPointsUp) {
  // An obstacle in the top row of the map must land in the top rows of the image.
  GridMap m(20, 10, 1.0);
  m.set(3, 9, true);
  const std::string png = file("flip.png");
  Canvas c(png, View::of(m, 6.0));
  c.drawMap(m);
  c.finish();
  auto [x, y] = pixelOfCell(c, m, 3, 9);
  EXPECT_LT(y, c.heightPx() / 10);
  expectColor(pixelAt(png, x, y), colors::kObstacle);
  auto [x2, y2] = pixelOfCell(c, m, 3, 0);
  expectColor(pixelAt(png, x2, y2), {1, 1, 1});
}

TEST_F(CanvasTest, RandomMapsMatchCellByCell) {
  // Every cell of seeded random maps, read back at its centre pixel, has its layer's colour.
  std::mt19937 rng(20261214);
  for (int trial = 0; trial < 5; ++trial) {
    std::uniform_int_distribution<int> size(5, 60);
    GridMap m(size(rng), size(rng), 0.2 + 0.3 * trial);
    std::bernoulli_distribution occ(0.05);
    for (int j = 0; j < m.height(); ++j)
      for (int i = 0; i < m.width(); ++i) m.set(i, j, occ(rng));
    const GridMap g = regionGrowing(m, 1);
    const std::string png = file("rand" + std::to_string(trial) + ".png");
    View v = View::of(m);
    v.max_pixels = 400;  // keeps the test fast; View::of's own choice is tested below
    Canvas c(png, v);
    c.drawMap(m, &g);
    c.finish();
    cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
    ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    int wrong = 0;
    for (int j = 0; j < m.height(); ++j) {
      for (int i = 0; i < m.width(); ++i) {
        auto [x, y] = pixelOfCell(c, m, i, j);
        const std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
        const int r = (v >> 16) & 255, gg = (v >> 8) & 255, b = v & 255;
        const bool black = r == 0 && gg == 0 && b == 0;
        const bool orange = r == 255 && gg == 140 && b == 0;
        const bool white = r == 255 && gg == 255 && b == 255;
        if (m.occupied(i, j) ? !black : (g.occupied(i, j) ? !orange : !white)) ++wrong;
      }
    }
    cairo_surface_destroy(s);
    EXPECT_EQ(wrong, 0) << "trial " << trial;
  }
}

TEST_F(CanvasTest, ViewOfClampsToMaxPixelsAndKeepsCellsVisible) {
  const GridMap big(5000, 3000, 0.1);
  View v = View::of(big);
  EXPECT_LE(v.pixels_per_metre * 500.0, v.max_pixels + 1e-9);
  const GridMap site(200, 120, 1.0);
  v = View::of(site);
  EXPECT_GE(v.pixels_per_metre * 1.0, 2.0);
  EXPECT_DOUBLE_EQ(v.pixels_per_metre, std::floor(v.pixels_per_metre));  // whole px per cell
  const std::string png = file("site.png");
  {
    Canvas c(png, v);
    EXPECT_EQ(c.widthPx(), static_cast<int>(200 * v.pixels_per_metre));
    EXPECT_EQ(c.heightPx(), static_cast<int>(120 * v.pixels_per_metre));
  }
  auto [w, h] = imageSize(png);
  EXPECT_EQ(w, static_cast<int>(200 * v.pixels_per_metre));
  EXPECT_EQ(h, static_cast<int>(120 * v.pixels_per_metre));
  // An explicit scale that would exceed the limit is clamped by the canvas.
  View huge = View::of(site, 1000.0);
  huge.max_pixels = 300;
  Canvas c(file("clamped.png"), huge);
  EXPECT_LE(c.widthPx(), huge.max_pixels);
  EXPECT_LE(c.heightPx(), huge.max_pixels);
}

TEST_F(CanvasTest, ViewAroundAddsMargin) {
  const View v = View::around({{1, 2}, {5, -1}}, 3.0);
  EXPECT_DOUBLE_EQ(v.min.x(), -2.0);
  EXPECT_DOUBLE_EQ(v.min.y(), -4.0);
  EXPECT_DOUBLE_EQ(v.max.x(), 8.0);
  EXPECT_DOUBLE_EQ(v.max.y(), 5.0);
}

TEST_F(CanvasTest, PoseIsDrawnAroundItsFootprint) {
  GridMap m(40, 40, 1.0);
  const std::string png = file("pose.png");
  const VehicleParams thor;
  const Pose2 pose{20.0, 20.0, 0.0};
  Canvas c(png, View::of(m, 10.0));
  c.drawMap(m);
  c.drawPose(pose, thor, colors::kTarget, 2.0);
  c.finish();
  // The outline passes through the front-left corner's edge; far outside stays white; the
  // arrow shaft runs along the heading from the rear axle.
  const Vec2 front_mid = c.toPixel(pose.position() + Vec2(thor.length_front, 0.0));
  const Rgba edge =
      pixelAt(png, static_cast<int>(front_mid.x()), static_cast<int>(front_mid.y()) - 8);
  EXPECT_GT(edge.r, 150);
  EXPECT_LT(edge.g, 120);
  const Vec2 shaft = c.toPixel(pose.position() + Vec2(2.0, 0.0));
  const Rgba s = pixelAt(png, static_cast<int>(shaft.x()), static_cast<int>(shaft.y()));
  EXPECT_GT(s.r, 150);
  EXPECT_LT(s.g, 120);
  const Vec2 out = c.toPixel(pose.position() + Vec2(0.0, 5.0));
  expectColor(pixelAt(png, static_cast<int>(out.x()), static_cast<int>(out.y())), {1, 1, 1});
}

TEST_F(CanvasTest, BadExtensionIsInputError) {
  const GridMap m = smallMap();
  for (const char* name : {"x.jpg", "x", "x.png.txt", "x.pdf"}) {
    try {
      Canvas c(file(name), View::of(m, 4.0));
      FAIL() << name << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("extension"), std::string::npos) << e.what();
    }
  }
}

TEST_F(CanvasTest, UnwritablePathIsInputError) {
  const GridMap m = smallMap();
  const std::string missing_dir = file("no/such/folder/x.png");
  EXPECT_THROW(
      {
        Canvas c(missing_dir, View::of(m, 4.0));
        c.finish();
      },
      InputError);
  EXPECT_THROW(
      {
        Canvas c(file("no/such/folder/x.svg"), View::of(m, 4.0));
        c.finish();
      },
      InputError);
  // A folder where the file should be.
  fs::create_directories(file("taken.png"));
  EXPECT_THROW(
      {
        Canvas c(file("taken.png"), View::of(m, 4.0));
        c.finish();
      },
      InputError);
}

TEST_F(CanvasTest, DrawingAfterFinishIsMisuse) {
  const GridMap m = smallMap();
  Canvas c(file("f.png"), View::of(m, 4.0));
  c.finish();
  EXPECT_NO_THROW(c.finish());
  EXPECT_THROW(c.drawScaleBar(), std::logic_error);
}

TEST_F(CanvasTest, SamplesAreColouredByDirection) {
  GridMap m(30, 20, 1.0);
  std::vector<TrajectorySample> samples;
  for (int k = 0; k <= 20; ++k) {  // forward along y = 5, then backward along y = 15
    TrajectorySample s;
    s.pose = {5.0 + k, 5.0, 0.0};
    s.segment = 0;
    samples.push_back(s);
  }
  for (int k = 0; k <= 20; ++k) {
    TrajectorySample s;
    s.pose = {25.0 - k, 15.0, 0.0};
    s.direction = Gear::Backward;
    s.segment = 1;
    samples.push_back(s);
  }
  const std::string png = file("samples.png");
  Canvas c(png, View::of(m, 10.0));
  c.drawMap(m);
  c.drawSamples(samples, 5.0);
  c.drawWaypoints({PathSegment{Gear::Forward, {{5, 5, 0}, {25, 5, 0}}}});
  c.finish();
  const Vec2 f = c.toPixel({15.0, 5.0});
  expectColor(pixelAt(png, static_cast<int>(f.x()), static_cast<int>(f.y())), colors::kForward);
  const Vec2 b = c.toPixel({15.0, 15.0});
  expectColor(pixelAt(png, static_cast<int>(b.x()), static_cast<int>(b.y())), colors::kBackward);
  // No connecting line between the two pieces (a new piece starts at the segment change).
  const Vec2 mid = c.toPixel({25.0, 10.0});
  expectColor(pixelAt(png, static_cast<int>(mid.x()), static_cast<int>(mid.y())), {1, 1, 1});
  const Vec2 w = c.toPixel({5.0, 5.0});
  expectColor(pixelAt(png, static_cast<int>(w.x()), static_cast<int>(w.y())), colors::kForward);
}

TEST_F(CanvasTest, CellGridShowsOnFreeGroundOnlyAndOnlyWhenCellsAreLarge) {
  GridMap m(10, 10, 1.0);
  m.set(5, 5, true);
  const Color line{0.5, 0.5, 0.5};
  {
    const std::string png = file("grid.png");
    Canvas c(png, View::of(m, 20.0));
    c.drawCellGrid(m, line, 8.0);
    c.drawMap(m);
    c.finish();
    // The boundary between cells 2 and 3 at x = 3 m, in the middle of row 2.
    const Vec2 on = c.toPixel({3.0, 2.5});
    expectColor(pixelAt(png, static_cast<int>(std::round(on.x())), static_cast<int>(on.y())), line);
    const Vec2 inside = c.toPixel({2.5, 2.5});
    expectColor(pixelAt(png, static_cast<int>(inside.x()), static_cast<int>(inside.y())),
                {1, 1, 1});
    // Covered by the obstacle cell.
    const Vec2 occ = c.toPixel({5.0, 5.5});
    expectColor(pixelAt(png, static_cast<int>(std::round(occ.x())) + 2, static_cast<int>(occ.y())),
                colors::kObstacle);
  }
  const std::string png = file("nogrid.png");
  Canvas c(png, View::of(m, 4.0));
  c.drawCellGrid(m, line, 8.0);
  c.finish();
  const Vec2 on = c.toPixel({3.0, 2.5});
  expectColor(pixelAt(png, static_cast<int>(std::round(on.x())), static_cast<int>(on.y())),
              {1, 1, 1});
}

TEST_F(CanvasTest, NonFiniteCoordinatesAreSkippedNotFatal) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GridMap m(20, 20, 1.0);
  const std::string png = file("nan.png");
  Canvas c(png, View::of(m, 10.0));
  c.drawMap(m);
  c.drawPolyline({{2, 2}, {nan, 5}, {18, 2}, {18, 18}}, colors::kForward, 4.0);
  c.drawPoints({{nan, nan}, {10, 10}}, colors::kGps, 3.0);
  c.drawPose({nan, 1.0, 0.0}, VehicleParams{}, colors::kTarget);
  c.drawArrow({1, 1}, {nan, 1}, colors::kTarget);
  c.drawText({nan, 0}, "x");
  EXPECT_NO_THROW(c.finish());
  // The piece after the NaN is still drawn; the piece across it is not.
  const Vec2 right = c.toPixel({18.0, 10.0});
  expectColor(pixelAt(png, static_cast<int>(right.x()), static_cast<int>(right.y())),
              colors::kForward);
  const Vec2 gap = c.toPixel({10.0, 2.0});
  expectColor(pixelAt(png, static_cast<int>(gap.x()), static_cast<int>(gap.y())), {1, 1, 1});
}

TEST_F(CanvasTest, LayersOnDifferentGridsAreDrawnOneByOne) {
  // A block map that does not share the original's cell grid (other origin) takes the
  // per-layer path; the colours must be the same as on the composite path.
  GridMap m(20, 20, 1.0);
  m.set(10, 10, true);
  const GridMap g = regionGrowing(m, 1);
  GridMap blocks(7, 7, 3.0, Vec2(-0.5, -0.5));
  blocks.set(1, 1, true);  // covers x, y in [2.5, 5.5)
  const std::string png = file("mixed.png");
  Canvas c(png, View::of(m, 10.0));
  c.drawMap(m, &g, &blocks);
  c.finish();
  auto at = [&](double x, double y) {
    const Vec2 p = c.toPixel({x, y});
    return pixelAt(png, static_cast<int>(p.x()), static_cast<int>(p.y()));
  };
  expectColor(at(10.5, 10.5), colors::kObstacle);
  expectColor(at(11.5, 10.5), colors::kGrown);
  const Color& k = colors::kBlock;
  expectColor(at(4.0, 4.0), {k.r * k.a + (1 - k.a), k.g * k.a + (1 - k.a), k.b * k.a + (1 - k.a)});
  expectColor(at(6.0, 4.0), {1, 1, 1});
}

TEST_F(CanvasTest, AreaBeyondTheMapIsShaded) {
  GridMap m(10, 10, 1.0);
  const std::string png = file("beyond.png");
  Canvas c(png, View::around({{0, 0}, {10, 10}}, 5.0, 10.0));
  c.drawMap(m);
  c.finish();
  const Vec2 out = c.toPixel({-2.0, 5.0});
  const Rgba px = pixelAt(png, static_cast<int>(out.x()), static_cast<int>(out.y()));
  EXPECT_LT(px.r, 250);
  EXPECT_GT(px.r, 150);
  const Vec2 in = c.toPixel({5.0, 5.0});
  expectColor(pixelAt(png, static_cast<int>(in.x()), static_cast<int>(in.y())), {1, 1, 1});
}

TEST_F(CanvasTest, ExtremeViewsAreSafe) {
  GridMap m(50, 50, 1.0);
  m.set(25, 25, true);
  const GridMap g = regionGrowing(m, 2);
  // A deep zoom into one cell (thousands of pixels per cell), as PNG and SVG.
  for (const char* name : {"zoom.png", "zoom.svg"}) {
    View v = View::around({{25.5, 25.5}}, 0.2, 5000.0);
    v.max_pixels = 800;
    Canvas c(file(name), v);
    c.drawCellGrid(m);
    c.drawMap(m, &g);
    c.finish();
    EXPECT_GT(fs::file_size(file(name)), 0u);
  }
  {  // the centre of an obstacle cell fills the zoomed PNG
    View v = View::around({{25.5, 25.5}}, 0.2, 5000.0);
    v.max_pixels = 800;
    Canvas c(file("zoom2.png"), v);
    c.drawMap(m, &g);
    c.finish();
    expectColor(pixelAt(file("zoom2.png"), c.widthPx() / 2, c.heightPx() / 2), colors::kObstacle);
  }
  // A view far away from the map: nothing of the map, no overflow.
  Canvas c(file("far.png"), View::around({{1e12, -1e12}}, 10.0, 4.0));
  c.drawCellGrid(m);
  c.drawMap(m, &g);
  EXPECT_NO_THROW(c.finish());
}
