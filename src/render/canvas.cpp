// Cairo implementation of the Canvas: pictures in the style of the paper's figures.
#include "sitenav/render/canvas.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sitenav/io/error.hpp"

namespace sitenav::render {
namespace {

/// The view's scale clamped so that no image side exceeds max_pixels.
double clampedScale(const View& v) {
  const Vec2 ext = v.max - v.min;
  double ppm = v.pixels_per_metre;
  const double longest = std::max(ext.x(), ext.y());
  if (longest * ppm > v.max_pixels) ppm = v.max_pixels / longest;
  return ppm;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// A "nice" scale-bar length (1, 2 or 5 times a power of ten) not above `metres`.
double niceLength(double metres) {
  if (!(metres > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(metres)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= metres) return m * p;
  }
  return p;
}

std::string formatMetres(double m) {
  char buf[32];
  if (m >= 1.0) {
    std::snprintf(buf, sizeof buf, "%.0f m", m);
  } else {
    std::snprintf(buf, sizeof buf, "%.2g m", m);
  }
  return buf;
}

/// Premultiplied native-endian ARGB32 pixel, the layout of CAIRO_FORMAT_ARGB32.
std::uint32_t premultiplied(const Color& c) {
  auto ch = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  const double a = std::clamp(c.a, 0.0, 1.0);
  return (ch(a) << 24) | (ch(c.r * a) << 16) | (ch(c.g * a) << 8) | ch(c.b * a);
}

/// The cells [i0, i1) x [j0, j1) of `map` that a view shows (clamped in floating point first, so
/// a view far from the map cannot overflow an int).
struct CellRange {
  int i0 = 0, j0 = 0, i1 = 0, j1 = 0;
  bool empty() const { return i1 <= i0 || j1 <= j0; }
};
CellRange visibleCells(const GridMap& map, const View& view) {
  if (map.empty()) return {};
  const double res = map.resolution();
  auto cell = [](double v, int hi, bool up) {
    const double c = up ? std::ceil(v) : std::floor(v);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(hi)));
  };
  CellRange r;
  r.i0 = cell((view.min.x() - map.origin().x()) / res, map.width(), false);
  r.j0 = cell((view.min.y() - map.origin().y()) / res, map.height(), false);
  r.i1 = cell((view.max.x() - map.origin().x()) / res, map.width(), true);
  r.j1 = cell((view.max.y() - map.origin().y()) / res, map.height(), true);
  return r;
}

}  // namespace

View View::of(const GridMap& map, double pixels_per_metre) {
  View v;
  v.min = map.origin();
  v.max = map.origin() + Vec2(map.width() * map.resolution(), map.height() * map.resolution());
  const double longest = std::max({v.max.x() - v.min.x(), v.max.y() - v.min.y(), 1e-9});
  if (pixels_per_metre > 0.0) {
    v.pixels_per_metre = pixels_per_metre;
    return v;
  }
  // About 1600 px on the longer side is legible on a screen and in a document; at least 2 px
  // a cell so single cells stay visible, unless that breaks the size limit.
  double px_per_cell = 1600.0 / longest * map.resolution();
  px_per_cell = std::max(px_per_cell, 2.0);
  const double limit = v.max_pixels / longest * map.resolution();
  px_per_cell = std::min(px_per_cell, limit);
  // Whole pixels per cell give crisp, equally wide cells under the nearest filter.
  if (px_per_cell >= 1.0) px_per_cell = std::floor(px_per_cell);
  v.pixels_per_metre = px_per_cell / map.resolution();
  return v;
}

View View::around(const std::vector<Vec2>& points, double margin, double pixels_per_metre) {
  if (points.empty()) throw std::invalid_argument("View::around: no points");
  View v;
  v.min = points.front();
  v.max = points.front();
  for (const Vec2& p : points) {
    v.min = v.min.cwiseMin(p);
    v.max = v.max.cwiseMax(p);
  }
  v.min -= Vec2::Constant(margin);
  v.max += Vec2::Constant(margin);
  v.pixels_per_metre = pixels_per_metre;
  return v;
}

struct Canvas::Impl {
  std::string path;
  bool svg = false;
  View view;
  double ppm = 1.0;
  int width = 1;
  int height = 1;
  Frame frame;
  int map_w = 1;  ///< [px] the map area (the whole image when unframed)
  int map_h = 1;
  bool outside = false;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool finished = false;

  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }

  Vec2 px(const Vec2& w) const {
    return {frame.left + (w.x() - view.min.x()) * ppm, frame.top + (view.max.y() - w.y()) * ppm};
  }
  bool framed() const { return !frame.empty(); }
  /// Decorations draw in the bands: lift the map area's clip until the matching restore.
  void beginDecoration() {
    cairo_save(cr);
    cairo_reset_clip(cr);
  }
  void checkOpen() const {
    if (finished) throw std::logic_error("Canvas: drawing after finish() on " + path);
  }
  void setColor(const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

  /// One map layer: the visible cells of `map` rasterised at one pixel per cell in `color`
  /// (transparent elsewhere), then scaled up with the nearest filter — one image per layer
  /// instead of one rectangle per cell keeps big maps fast and SVG files small.
  void drawLayer(const GridMap& map, const Color& color) {
    const std::uint32_t on = premultiplied(color);
    const auto& cells = map.data();
    drawRaster(map, [&](std::size_t idx, int, int) { return cells[idx] ? on : 0u; });
  }

  /// All three layers in one image when they share the original's cell grid (the usual case:
  /// the grown map has the same geometry, the block map k-times coarser cells from the same
  /// origin): one pass over the cells and one composite instead of three.
  bool drawComposite(const GridMap& original, const GridMap* grown, const GridMap* blocks) {
    const double res = original.resolution();
    auto same = [&](const GridMap& g) {
      return g.width() == original.width() && g.height() == original.height() &&
             g.resolution() == res && g.origin() == original.origin();
    };
    if (grown && !same(*grown)) return false;
    int k = 0;
    if (blocks) {
      const double ratio = blocks->resolution() / res;
      k = static_cast<int>(std::lround(ratio));
      if (k < 1 || std::abs(ratio - k) > 1e-9 || blocks->origin() != original.origin() ||
          blocks->width() < (original.width() + k - 1) / k ||
          blocks->height() < (original.height() + k - 1) / k) {
        return false;
      }
    }
    const std::uint32_t black = premultiplied(colors::kObstacle);
    const std::uint32_t orange = premultiplied(colors::kGrown);
    const std::uint32_t green = premultiplied(colors::kBlock);
    const auto& o = original.data();
    const std::uint8_t* g = grown ? grown->data().data() : nullptr;
    drawRaster(original, [&](std::size_t idx, int i, int j) -> std::uint32_t {
      if (o[idx]) return black;
      if (g && g[idx]) return orange;
      if (blocks && blocks->occupied(i / k, j / k)) return green;
      return 0u;
    });
    return true;
  }

  /// Rasterises the visible cells of `map` at one pixel per cell with `pixel(index, i, j)`
  /// (premultiplied ARGB32) and paints the image scaled to the view with the nearest filter.
  template <class PixelFn>
  void drawRaster(const GridMap& map, PixelFn pixel) {
    const CellRange r = visibleCells(map, view);
    if (r.empty()) return;
    const int w = r.i1 - r.i0;
    const int h = r.j1 - r.j0;
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(img);
      throw InputError(path, "cannot allocate a map layer of " + std::to_string(w) + " x " +
                                 std::to_string(h) + " cells");
    }
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    for (int row_k = 0; row_k < h; ++row_k) {
      const int j = r.j1 - 1 - row_k;  // image rows run top-down, grid rows bottom-up
      auto* row =
          reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(row_k) * stride);
      const std::size_t base = map.index(r.i0, j);
      for (int c = 0; c < w; ++c) row[c] = pixel(base + static_cast<std::size_t>(c), r.i0 + c, j);
    }
    cairo_surface_mark_dirty(img);

    const double res = map.resolution();
    const Vec2 top_left = px(map.origin() + Vec2(r.i0 * res, r.j1 * res));
    const double s = res * ppm;
    if (svg) {
      // SVG viewers smooth an upscaled embedded image (cairo 1.16 writes no image-rendering
      // hint), which blurs the cells: embed it already scaled to the picture's pixels instead,
      // cut to the picture (so a deep zoom cannot ask for a giant image).
      cairo_surface_t* big = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
      if (cairo_surface_status(big) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(big);
        cairo_surface_destroy(img);
        throw InputError(path, "cannot allocate a map layer of " + std::to_string(width) + " x " +
                                   std::to_string(height) + " pixels");
      }
      cairo_t* c = cairo_create(big);
      paintScaled(c, img, top_left, s, w, h);
      cairo_destroy(c);
      cairo_surface_destroy(img);
      cairo_save(cr);
      cairo_set_source_surface(cr, big, 0.0, 0.0);
      cairo_paint(cr);
      cairo_restore(cr);
      cairo_surface_destroy(big);
      return;
    }
    paintScaled(cr, img, top_left, s, w, h);
    cairo_surface_destroy(img);
  }

  /// Paints the w x h cell image `img` with its upper-left corner at `top_left` [px], each
  /// cell `s` pixels wide, nearest filter (crisp cell edges).
  static void paintScaled(cairo_t* c, cairo_surface_t* img, const Vec2& top_left, double s, int w,
                          int h) {
    cairo_save(c);
    cairo_translate(c, top_left.x(), top_left.y());
    cairo_scale(c, s, s);
    cairo_set_source_surface(c, img, 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(c), CAIRO_FILTER_NEAREST);
    cairo_rectangle(c, 0.0, 0.0, w, h);
    cairo_fill(c);
    cairo_restore(c);
  }

  /// The points as a path; a non-finite point (a NaN from a failed computation) breaks the
  /// line instead of putting the whole Cairo context into an error state.
  void moveLine(const std::vector<Vec2>& pts) {
    cairo_new_path(cr);
    bool pen_down = false;
    for (const Vec2& w : pts) {
      if (!w.allFinite()) {
        pen_down = false;
        continue;
      }
      const Vec2 p = px(w);
      if (pen_down) {
        cairo_line_to(cr, p.x(), p.y());
      } else {
        cairo_move_to(cr, p.x(), p.y());
        pen_down = true;
      }
    }
  }

  void font(double size_px, bool bold = false) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size_px);
  }
};

Frame Frame::standard(int caption_lines) {
  Frame f;
  f.top = 14 + 21 * std::max(caption_lines, 1);
  f.right = 270;
  f.bottom = 40;
  f.left = 12;
  f.min_height = 340;
  return f;
}

double captionTextWidth(const std::string& text, bool title) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(s);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         title ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, title ? 15.0 : 14.0);  // drawCaption's fonts
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_destroy(cr);
  cairo_surface_destroy(s);
  return te.x_advance;
}

double captionRoom(const View& view) {
  const Frame f = Frame::standard();
  const double map_w =
      std::clamp(std::ceil((view.max.x() - view.min.x()) * clampedScale(view) - 1e-6), 1.0,
                 static_cast<double>(view.max_pixels));
  return f.left + map_w + f.right - 2.0 * f.left;  // the band from the left margin to the right
}

namespace {
// `line` broken at spaces into pieces of at most `room` px (a longer word cut where it fits).
void wrapLine(const std::string& line, bool title, double room, std::vector<std::string>& out) {
  const auto fits = [&](const std::string& s) { return captionTextWidth(s, title) <= room; };
  std::istringstream words(line);
  std::string word, cur;
  while (words >> word) {
    if (!cur.empty() && fits(cur + " " + word)) {
      cur += " " + word;
      continue;
    }
    if (!cur.empty()) out.push_back(cur);
    cur = word;
    while (!fits(cur) && cur.size() > 1) {  // a word wider than the room: cut it
      std::size_t n = cur.size() - 1;
      while (n > 1 && !fits(cur.substr(0, n))) --n;
      out.push_back(cur.substr(0, n));
      cur = cur.substr(n);
    }
  }
  out.push_back(cur);
}
}  // namespace

FittedCaption fitCaption(const View& view, const std::vector<std::string>& lines) {
  FittedCaption c;
  const double room = captionRoom(view);
  for (std::size_t k = 0; k < lines.size(); ++k) wrapLine(lines[k], k == 0, room, c.lines);
  c.frame = Frame::standard(static_cast<int>(c.lines.size()));
  return c;
}

std::vector<LegendEntry> mapLegend(bool grown, bool blocks, int block_size_cells) {
  std::vector<LegendEntry> out{{"obstacle (map)", colors::kObstacle, Swatch::Area}};
  if (grown) out.push_back({"grown (region growing)", colors::kGrown, Swatch::Area});
  if (blocks)
    out.push_back({block_size_cells > 0
                       ? "occupied block (" + std::to_string(block_size_cells) + " cells)"
                       : "occupied block",
                   colors::kBlock, Swatch::Area});
  return out;
}

Canvas::Canvas(const std::string& path, const View& view, const Frame& frame)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  const std::string ext = lowerExtension(path);
  if (ext == ".svg") {
    m.svg = true;
  } else if (ext != ".png") {
    throw InputError(path, "unsupported image extension '" + ext + "' (use .png or .svg)");
  }
  const Vec2 size = view.max - view.min;
  if (!(size.x() > 0.0 && size.y() > 0.0 && std::isfinite(size.x()) && std::isfinite(size.y())) ||
      !(view.pixels_per_metre > 0.0) || view.max_pixels < 1) {
    throw InputError(path, "empty or invalid picture area");
  }
  // Fail before drawing rather than after: a missing folder or a folder in the file's place.
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError(path, "cannot write image: folder '" + parent.string() + "' does not exist");
  }
  if (fs::is_directory(path, ec)) throw InputError(path, "cannot write image: is a folder");

  m.view = view;
  m.ppm = clampedScale(view);
  if (frame.top < 0 || frame.right < 0 || frame.bottom < 0 || frame.left < 0 ||
      frame.min_height < 0)
    throw std::invalid_argument("Canvas: negative frame band");
  m.frame = frame;
  m.map_w = std::clamp(static_cast<int>(std::ceil(size.x() * m.ppm - 1e-6)), 1, view.max_pixels);
  m.map_h = std::clamp(static_cast<int>(std::ceil(size.y() * m.ppm - 1e-6)), 1, view.max_pixels);
  m.width = frame.left + m.map_w + frame.right;
  m.height = frame.top + std::max(m.map_h, frame.min_height) + frame.bottom;
  if (m.svg) {
    m.surface = cairo_svg_surface_create(path.c_str(), m.width, m.height);
  } else {
    m.surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, m.width, m.height);
  }
  if (cairo_surface_status(m.surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(m.surface));
    throw InputError(path, "cannot create image: " + why);
  }
  m.cr = cairo_create(m.surface);
  // A white page; the area beyond any map stays white too until drawMap shades it.
  cairo_set_source_rgb(m.cr, 1.0, 1.0, 1.0);
  cairo_paint(m.cr);
  if (m.framed()) {
    // Everything but the decorations stays inside the map area.
    cairo_rectangle(m.cr, frame.left, frame.top, m.map_w, m.map_h);
    cairo_clip(m.cr);
  }
}

Canvas::~Canvas() {
  if (impl_ && !impl_->finished) {
    try {
      finish();
    } catch (...) {
      // A destructor must not throw; callers who care call finish() themselves.
    }
  }
}

void Canvas::drawMap(const GridMap& original, const GridMap* grown, const GridMap* blocks) {
  Impl& m = *impl_;
  m.checkOpen();
  if (original.empty()) return;
  // Beyond the map edge everything counts as occupied (docs/FORMATS.md, "Conventions"): shade it
  // light grey.
  const Vec2 lo = m.px(original.origin());
  const Vec2 hi = m.px(original.origin() + Vec2(original.width() * original.resolution(),
                                                original.height() * original.resolution()));
  const double x0 = m.frame.left, y0 = m.frame.top;
  const bool covers =
      lo.x() <= x0 && hi.y() <= y0 && hi.x() >= x0 + m.map_w && lo.y() >= y0 + m.map_h;
  cairo_save(m.cr);
  m.setColor(colors::kOutside);
  if (!covers) {
    m.outside = true;
    cairo_rectangle(m.cr, x0, y0, m.map_w, m.map_h);
    cairo_rectangle(m.cr, lo.x(), hi.y(), hi.x() - lo.x(), lo.y() - hi.y());
    cairo_set_fill_rule(m.cr, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_fill(m.cr);
  }
  cairo_restore(m.cr);
  // Paper Fig. 2 / Fig. 12 layering: coarse blocks below, grown cells, real obstacles on top.
  if (!m.drawComposite(original, grown, blocks)) {
    if (blocks) m.drawLayer(*blocks, colors::kBlock);
    if (grown) m.drawLayer(*grown, colors::kGrown);
    m.drawLayer(original, colors::kObstacle);
  }
  cairo_save(m.cr);
  cairo_set_source_rgb(m.cr, 0.45, 0.45, 0.45);
  cairo_set_line_width(m.cr, 1.0);
  cairo_rectangle(m.cr, lo.x(), hi.y(), hi.x() - lo.x(), lo.y() - hi.y());
  cairo_stroke(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawCellGrid(const GridMap& map, const Color& color, double min_px_per_cell) {
  Impl& m = *impl_;
  m.checkOpen();
  const double res = map.resolution();
  if (map.empty() || res * m.ppm < min_px_per_cell) return;
  const CellRange r = visibleCells(map, m.view);
  if (r.empty()) return;
  const int i0 = r.i0, j0 = r.j0, i1 = r.i1, j1 = r.j1;
  cairo_save(m.cr);
  m.setColor(color);
  cairo_set_line_width(m.cr, 1.0);
  const Vec2 lo = m.px(map.origin() + Vec2(i0 * res, j0 * res));
  const Vec2 hi = m.px(map.origin() + Vec2(i1 * res, j1 * res));
  // Half-pixel offsets put the 1 px lines on pixel centres (sharp, not two grey pixels).
  for (int i = i0; i <= i1; ++i) {
    const double x = std::round(m.px(map.origin() + Vec2(i * res, 0.0)).x()) + 0.5;
    cairo_move_to(m.cr, x, hi.y());
    cairo_line_to(m.cr, x, lo.y());
  }
  for (int j = j0; j <= j1; ++j) {
    const double y = std::round(m.px(map.origin() + Vec2(0.0, j * res)).y()) + 0.5;
    cairo_move_to(m.cr, lo.x(), y);
    cairo_line_to(m.cr, hi.x(), y);
  }
  cairo_stroke(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawPolyline(const std::vector<Vec2>& points, const Color& color, double width_px) {
  Impl& m = *impl_;
  m.checkOpen();
  if (points.size() < 2) return;
  cairo_save(m.cr);
  m.moveLine(points);
  m.setColor(color);
  cairo_set_line_width(m.cr, width_px);
  cairo_set_line_join(m.cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(m.cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawPoints(const std::vector<Vec2>& points, const Color& color, double radius_px) {
  Impl& m = *impl_;
  m.checkOpen();
  cairo_save(m.cr);
  m.setColor(color);
  cairo_new_path(m.cr);
  for (const Vec2& w : points) {
    if (!w.allFinite()) continue;
    const Vec2 p = m.px(w);
    cairo_new_sub_path(m.cr);
    cairo_arc(m.cr, p.x(), p.y(), radius_px, 0.0, 2.0 * kPi);
  }
  cairo_fill(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawBox(const OrientedBox& b, const Color& stroke, const Color& fill,
                     double width_px) {
  const Vec2 u(std::cos(b.yaw), std::sin(b.yaw)), w(-u.y(), u.x());
  drawPolygon({b.centre + b.half_length * u + b.half_width * w,
               b.centre - b.half_length * u + b.half_width * w,
               b.centre - b.half_length * u - b.half_width * w,
               b.centre + b.half_length * u - b.half_width * w},
              stroke, fill, width_px);
}

void Canvas::drawPolygon(const std::vector<Vec2>& points, const Color& stroke, const Color& fill,
                         double width_px) {
  Impl& m = *impl_;
  m.checkOpen();
  if (points.size() < 2) return;
  cairo_save(m.cr);
  m.moveLine(points);
  cairo_close_path(m.cr);
  if (fill.a > 0.0) {
    m.setColor(fill);
    cairo_fill_preserve(m.cr);
  }
  m.setColor(stroke);
  cairo_set_line_width(m.cr, width_px);
  cairo_set_line_join(m.cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawArrow(const Vec2& from, const Vec2& to, const Color& color, double width_px,
                       double head_px) {
  Impl& m = *impl_;
  m.checkOpen();
  if (!from.allFinite() || !to.allFinite()) return;
  const Vec2 a = m.px(from);
  const Vec2 b = m.px(to);
  const Vec2 d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) return;
  const Vec2 u = d / len;
  const Vec2 n(-u.y(), u.x());
  const double head = std::min(head_px, 0.6 * len);
  const Vec2 base = b - head * u;  // the shaft ends where the head begins, so the tip is sharp
  cairo_save(m.cr);
  m.setColor(color);
  cairo_set_line_width(m.cr, width_px);
  cairo_set_line_cap(m.cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(m.cr, a.x(), a.y());
  cairo_line_to(m.cr, base.x(), base.y());
  cairo_stroke(m.cr);
  const Vec2 l = base + 0.5 * head * n;
  const Vec2 r = base - 0.5 * head * n;
  cairo_move_to(m.cr, b.x(), b.y());
  cairo_line_to(m.cr, l.x(), l.y());
  cairo_line_to(m.cr, r.x(), r.y());
  cairo_close_path(m.cr);
  cairo_fill(m.cr);
  cairo_restore(m.cr);
}

void Canvas::drawPose(const Pose2& pose, const VehicleParams& vehicle, const Color& color,
                      double width_px) {
  Impl& m = *impl_;
  m.checkOpen();
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) return;
  const auto fp = vehicle.footprint(pose);
  Color fill = color;
  fill.a = 0.12;
  drawPolygon({fp.begin(), fp.end()}, color, fill, width_px);
  // The arrow runs from the rear axle (the reference point) to near the front edge, as in the
  // paper's figures, so heading and reference point are both readable.
  const Vec2 from = pose.position();
  const Vec2 to = pose.position() + pose.heading() * (0.85 * vehicle.length_front);
  const double head_px = std::clamp(0.45 * vehicle.width * m.ppm, 5.0, 18.0);
  drawArrow(from, to, color, width_px, head_px);
  drawPoints({from}, color, std::max(1.5, 1.2 * width_px));
}

void Canvas::drawText(const Vec2& at, const std::string& text, const Color& color, double size_px) {
  Impl& m = *impl_;
  m.checkOpen();
  if (!at.allFinite()) return;
  const Vec2 p = m.px(at);
  cairo_save(m.cr);
  m.font(size_px);
  m.setColor(color);
  cairo_move_to(m.cr, p.x(), p.y());
  cairo_show_text(m.cr, text.c_str());
  cairo_restore(m.cr);
}

void Canvas::drawSamples(const std::vector<TrajectorySample>& samples, double width_px) {
  impl_->checkOpen();
  std::size_t a = 0;
  while (a < samples.size()) {
    std::size_t b = a;
    std::vector<Vec2> piece;
    while (b < samples.size() && samples[b].segment == samples[a].segment &&
           samples[b].direction == samples[a].direction) {
      piece.push_back(samples[b].pose.position());
      ++b;
    }
    drawPolyline(piece,
                 samples[a].direction == Gear::Forward ? colors::kForward : colors::kBackward,
                 width_px);
    a = b;
  }
}

void Canvas::drawWaypoints(const std::vector<PathSegment>& segments, double radius_px) {
  impl_->checkOpen();
  for (const PathSegment& s : segments) {
    std::vector<Vec2> pts;
    for (const Pose2& p : s.waypoints) pts.push_back(p.position());
    const Color c = s.direction == Gear::Forward ? colors::kForward : colors::kBackward;
    drawPoints(pts, {1, 1, 1}, radius_px + 1.0);
    drawPoints(pts, c, radius_px);
  }
}

void Canvas::drawScaleBar() {
  Impl& m = *impl_;
  m.checkOpen();
  // About a fifth of the map area wide, rounded to 1/2/5 x 10^n metres.
  const double metres = niceLength(0.2 * m.map_w / m.ppm);
  const double len = metres * m.ppm;
  const std::string label = formatMetres(metres);
  m.beginDecoration();
  if (m.framed()) {
    // In the bottom band, just under the map's lower-left corner, the label beside the bar.
    const double fs = 12.0, bar_h = 6.0;
    const double x0 = m.frame.left, yb = m.frame.top + m.map_h + 0.5 * (m.frame.bottom - bar_h);
    drawScaleBarAt(x0, yb, len, bar_h);
    m.font(fs);
    cairo_set_source_rgb(m.cr, 0, 0, 0);
    cairo_move_to(m.cr, x0 + len + 8.0, yb + bar_h);
    cairo_show_text(m.cr, label.c_str());
    cairo_restore(m.cr);
    return;
  }
  const double fs = std::clamp(m.height / 40.0, 10.0, 16.0);
  const double bar_h = std::max(4.0, 0.4 * fs);
  const double pad = 0.5 * fs;
  const double x0 = 1.2 * fs;
  const double y_bottom = m.height - 1.0 * fs;
  m.font(fs);
  cairo_text_extents_t te;
  cairo_text_extents(m.cr, label.c_str(), &te);
  const double box_w = std::max(len, te.x_advance) + 2 * pad;
  const double box_h = bar_h + fs + 2.5 * pad;
  cairo_set_source_rgba(m.cr, 1, 1, 1, 0.85);
  cairo_rectangle(m.cr, x0 - pad, y_bottom - box_h + pad, box_w, box_h);
  cairo_fill(m.cr);
  const double yb = y_bottom - bar_h;
  drawScaleBarAt(x0, yb, len, bar_h);
  cairo_move_to(m.cr, x0, yb - 0.5 * pad);
  cairo_show_text(m.cr, label.c_str());
  cairo_restore(m.cr);
}

void Canvas::drawScaleBarAt(double x0, double yb, double len, double bar_h) {
  cairo_t* cr = impl_->cr;
  // Two halves, black and white, like a surveyor's bar.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, x0, yb, len / 2, bar_h);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0 + 0.5, yb + 0.5, len - 1.0, bar_h - 1.0);
  cairo_stroke(cr);
}

void Canvas::drawLegend(const std::vector<LegendEntry>& entries) {
  Impl& m = *impl_;
  m.checkOpen();
  if (entries.empty()) return;
  const double fs = m.framed() ? 13.0 : std::clamp(m.height / 45.0, 10.0, 15.0);
  const double line_h = 1.45 * fs;
  const double swatch = 1.8 * fs;
  const double pad = 0.6 * fs;
  m.beginDecoration();
  m.font(fs);
  double text_w = 0.0;
  for (const auto& e : entries) {
    cairo_text_extents_t te;
    cairo_text_extents(m.cr, e.label.c_str(), &te);
    text_w = std::max(text_w, te.x_advance);
  }
  const double box_w = swatch + pad + text_w + 2 * pad;
  const double box_h = 2 * pad + (entries.size() - 1) * line_h + 1.1 * fs;
  // Framed: in the right band beside the map's top; otherwise over the map's upper-right corner.
  const double x0 = m.framed() ? m.frame.left + m.map_w + 12.0 : m.width - box_w - pad;
  const double y0 = m.framed() ? m.frame.top : pad;
  cairo_set_source_rgba(m.cr, 1, 1, 1, 0.88);
  cairo_rectangle(m.cr, x0, y0, box_w, box_h);
  cairo_fill_preserve(m.cr);
  cairo_set_source_rgb(m.cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(m.cr, 1.0);
  cairo_stroke(m.cr);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double yc = y0 + pad + k * line_h + 0.55 * fs;
    const double sx = x0 + pad;
    m.setColor(entries[k].color);  // translucent as on the map: the swatch shows what one sees
    switch (entries[k].swatch) {
      case Swatch::Line:
        cairo_rectangle(m.cr, sx, yc - 0.15 * fs, swatch, 0.3 * fs);
        cairo_fill(m.cr);
        break;
      case Swatch::Area:
        cairo_rectangle(m.cr, sx + 0.2 * swatch, yc - 0.45 * fs, 0.9 * fs, 0.9 * fs);
        cairo_fill_preserve(m.cr);
        cairo_set_source_rgb(m.cr, 0.5, 0.5, 0.5);
        cairo_set_line_width(m.cr, 0.8);
        cairo_stroke(m.cr);
        break;
      case Swatch::Dot:
        cairo_arc(m.cr, sx + 0.5 * swatch, yc, 0.25 * fs, 0.0, 2 * std::numbers::pi);
        cairo_fill(m.cr);
        break;
      case Swatch::Pose:
        cairo_set_line_width(m.cr, 2.0);
        cairo_rectangle(m.cr, sx + 1.0, yc - 0.3 * fs, swatch - 2.0, 0.6 * fs);
        cairo_stroke(m.cr);
        break;
    }
    cairo_set_source_rgb(m.cr, 0, 0, 0);
    cairo_move_to(m.cr, sx + swatch + pad, yc + 0.35 * fs);
    cairo_show_text(m.cr, entries[k].label.c_str());
  }
  cairo_restore(m.cr);
}

void Canvas::drawCaption(const std::vector<std::string>& lines) {
  Impl& m = *impl_;
  m.checkOpen();
  if (lines.empty()) return;
  m.beginDecoration();
  if (m.framed()) {
    // In the top band, on the white page: the title bold, then the details.
    const double fs = 14.0, line_h = 21.0;
    cairo_set_source_rgb(m.cr, 0, 0, 0);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      m.font(k == 0 ? 15.0 : fs, k == 0);
      cairo_move_to(m.cr, m.frame.left, 8.0 + k * line_h + fs);
      cairo_show_text(m.cr, lines[k].c_str());
    }
    cairo_restore(m.cr);
    return;
  }
  const double fs = std::clamp(m.height / 45.0, 10.0, 15.0);
  const double line_h = 1.4 * fs;
  const double pad = 0.6 * fs;
  double text_w = 0.0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    m.font(fs, k == 0);
    cairo_text_extents_t te;
    cairo_text_extents(m.cr, lines[k].c_str(), &te);
    text_w = std::max(text_w, te.x_advance);
  }
  const double box_h = 2 * pad + (lines.size() - 1) * line_h + 1.1 * fs;
  cairo_set_source_rgba(m.cr, 1, 1, 1, 0.88);
  cairo_rectangle(m.cr, pad, pad, text_w + 2 * pad, box_h);
  cairo_fill_preserve(m.cr);
  cairo_set_source_rgb(m.cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(m.cr, 1.0);
  cairo_stroke(m.cr);
  cairo_set_source_rgb(m.cr, 0, 0, 0);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    m.font(fs, k == 0);  // the first line is the title
    cairo_move_to(m.cr, 2 * pad, 2 * pad + k * line_h + 0.8 * fs);
    cairo_show_text(m.cr, lines[k].c_str());
  }
  cairo_restore(m.cr);
}

void Canvas::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  cairo_status_t st = cairo_status(m.cr);
  if (st == CAIRO_STATUS_SUCCESS) {
    if (m.svg) {
      cairo_surface_finish(m.surface);
      st = cairo_surface_status(m.surface);
    } else {
      cairo_surface_flush(m.surface);
      st = cairo_surface_write_to_png(m.surface, m.path.c_str());
    }
  }
  if (st != CAIRO_STATUS_SUCCESS) {
    throw InputError(m.path, std::string("cannot write image: ") + cairo_status_to_string(st));
  }
}

int Canvas::widthPx() const { return impl_->width; }
std::array<int, 4> Canvas::mapAreaPx() const {
  return {impl_->frame.left, impl_->frame.top, impl_->map_w, impl_->map_h};
}
bool Canvas::shadedOutside() const { return impl_->outside; }
int Canvas::heightPx() const { return impl_->height; }
double Canvas::pixelsPerMetre() const { return impl_->ppm; }
Vec2 Canvas::toPixel(const Vec2& world) const { return impl_->px(world); }

}  // namespace sitenav::render
