#pragma once
/// \file Pictures like the paper's figures (Cairo): PNG or SVG chosen by the file extension.
/// Colours follow the paper: obstacles black, grown cells orange, occupied blocks green,
/// forward path blue, backward red, driven path pink; poses as oriented rectangles with an arrow.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav::render {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};
namespace colors {
inline constexpr Color kObstacle{0.0, 0.0, 0.0};
inline constexpr Color kGrown{1.0, 0.55, 0.0};
inline constexpr Color kBlock{0.55, 0.85, 0.45, 0.6};
inline constexpr Color kForward{0.1, 0.3, 0.95};
inline constexpr Color kBackward{0.9, 0.1, 0.1};
inline constexpr Color kDriven{1.0, 0.3, 0.75};
inline constexpr Color kStart{0.2, 0.2, 0.2};
inline constexpr Color kTarget{0.65, 0.0, 0.85};  ///< violet: apart from the backward red
inline constexpr Color kFinal{0.0, 0.6, 0.2};     ///< green: apart from the planned blue
inline constexpr Color kEstimate{0.0, 0.75, 0.85};
inline constexpr Color kGps{0.5, 0.5, 0.5, 0.5};
inline constexpr Color kOutside{0.9, 0.9, 0.9};  ///< beyond the map edge (occupied)
inline constexpr Color kCellGrid{0.86, 0.86, 0.86};
inline constexpr Color kSiteBox{0.45, 0.25, 0.05};  ///< a box that appears on a changing site
inline constexpr Color kSiteBoxFill{0.45, 0.25, 0.05, 0.25};
inline constexpr Color kMover{0.95, 0.6, 0.0};  ///< a mover's path and rectangle
inline constexpr Color kMoverFill{0.95, 0.6, 0.0, 0.25};
inline constexpr Color kHold{0.0, 0.55, 0.55};               ///< where the machine held for a mover
inline constexpr Color kContact{0.85, 0.0, 0.0};             ///< what was hit; the closest approach
inline constexpr Color kNoCrossing{0.45, 0.45, 0.45, 0.35};  ///< a lane stretch not to cross
}  // namespace colors

/// What part of the world to draw and how large.
struct View {
  Vec2 min = Vec2::Zero();        ///< [m] lower-left corner of the drawn area
  Vec2 max = Vec2(100.0, 100.0);  ///< [m] upper-right corner
  double pixels_per_metre = 8.0;  ///< scale; the image is clamped to at most max_pixels a side
  int max_pixels = 4000;          ///< [px] largest image side
  /// The whole map. With pixels_per_metre <= 0 a scale is chosen: about 1600 px on the longer
  /// side, at least 2 px per cell where that fits in max_pixels, an integer number of pixels per
  /// cell when a cell is at least one pixel (crisp cell edges), never more than max_pixels a side.
  static View of(const GridMap& map, double pixels_per_metre = 0.0);
  /// A box around some points with a margin [m], clipped to nothing (may leave the map).
  static View around(const std::vector<Vec2>& points, double margin, double pixels_per_metre = 8.0);
};

/// Bands around the map area [px] that hold the title (top), the legend (right) and the scale
/// bar (bottom), so that no decoration hides part of the map. All zero: no bands, the
/// decorations are drawn over the map in its corners.
struct Frame {
  int top = 0;
  int right = 0;
  int bottom = 0;
  int left = 0;
  int min_height = 0;  ///< [px] least height of the map area's row (room for a long legend)
  /// Room for a caption of `caption_lines` lines, a legend and a scale bar.
  static Frame standard(int caption_lines = 2);
  bool empty() const { return top == 0 && right == 0 && bottom == 0 && left == 0; }
};

/// A caption made to fit a picture: its lines wrapped at spaces (a word longer than the width is
/// cut) so that each fits the top band of a Canvas of that view (the title bold, as drawCaption
/// draws it), and the standard frame with a band for all of them.
struct FittedCaption {
  std::vector<std::string> lines;
  Frame frame;
};
FittedCaption fitCaption(const View& view, const std::vector<std::string>& lines);
/// [px] the width of `text` in the caption's font (bold 15 px for the title, else 14 px).
double captionTextWidth(const std::string& text, bool title);
/// [px] the width of the caption's room in a Canvas of `view` with the standard frame.
double captionRoom(const View& view);

/// How a legend entry shows its colour: a line (paths), a filled square (map layers), a dot
/// (points) or a small outlined rectangle (poses).
enum class Swatch { Line, Area, Dot, Pose };

/// One line of a legend: a colour swatch and its label.
struct LegendEntry {
  std::string label;
  Color color;
  Swatch swatch = Swatch::Line;
};

/// The legend entries of drawMap's layers: original obstacle, grown cells and occupied blocks
/// (each only when drawn: `grown` / `blocks` true).
std::vector<LegendEntry> mapLegend(bool grown, bool blocks, int block_size_cells = 0);

/// A drawing surface in world coordinates. Throws sitenav::InputError when the file cannot be
/// written or the extension is neither .png nor .svg.
class Canvas {
 public:
  Canvas(const std::string& path, const View& view, const Frame& frame = {});
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  /// The map layers: blocks (green, below), grown cells (orange), original obstacles (black).
  /// `grown` and `blocks` may be null.
  void drawMap(const GridMap& original, const GridMap* grown = nullptr,
               const GridMap* blocks = nullptr);
  /// Thin lines on the cell boundaries of `map`, only when a cell is at least
  /// `min_px_per_cell` pixels wide. Call before drawMap: the layers then cover the lines on
  /// occupied cells and the grid shows on free ground only.
  void drawCellGrid(const GridMap& map, const Color& color = colors::kCellGrid,
                    double min_px_per_cell = 8.0);
  void drawPolyline(const std::vector<Vec2>& points, const Color& color, double width_px = 2.0);
  void drawPoints(const std::vector<Vec2>& points, const Color& color, double radius_px = 1.5);
  /// The machine's footprint rectangle at a pose with an arrow to the front.
  void drawPose(const Pose2& pose, const VehicleParams& vehicle, const Color& color,
                double width_px = 2.0);
  void drawText(const Vec2& at, const std::string& text, const Color& color = {},
                double size_px = 14);
  /// A scale bar in metres in the lower-left corner (framed: in the bottom band).
  void drawScaleBar();
  /// A closed polygon in world coordinates, stroked with `stroke` and filled with `fill`
  /// (use alpha 0 for no fill).
  /// A rectangle (a site box, a mover, a footprint) outlined and filled.
  void drawBox(const OrientedBox& box, const Color& stroke, const Color& fill,
               double width_px = 2.0);
  void drawPolygon(const std::vector<Vec2>& points, const Color& stroke, const Color& fill,
                   double width_px = 1.5);
  /// An arrow from `from` to `to` (world), head size in pixels.
  void drawArrow(const Vec2& from, const Vec2& to, const Color& color, double width_px = 2.0,
                 double head_px = 10.0);
  /// A sampled trajectory (Trajectory::sample): forward pieces blue, backward red, as in the
  /// paper's Fig. 14; a new piece starts wherever the segment changes.
  void drawSamples(const std::vector<TrajectorySample>& samples, double width_px = 3.0);
  /// The planner's waypoints as dots in their segment's direction colour.
  void drawWaypoints(const std::vector<PathSegment>& segments, double radius_px = 3.0);
  /// A legend box in the upper-right corner (framed: in the right band), a swatch per entry.
  void drawLegend(const std::vector<LegendEntry>& entries);
  /// A caption (one line per entry, the first is the title) in the upper-left corner on a white
  /// backing (framed: in the top band).
  void drawCaption(const std::vector<std::string>& lines);
  /// Writes the file (also done by the destructor if not called). \throws InputError
  void finish();

  int widthPx() const;            ///< [px] image width
  int heightPx() const;           ///< [px] image height
  double pixelsPerMetre() const;  ///< [px/m] the scale actually used (after clamping)
  /// The map area [px]: x, y of its upper-left corner, width, height (the whole image unframed).
  std::array<int, 4> mapAreaPx() const;
  /// True once drawMap has shaded ground beyond the map's edge (kOutside) in the picture.
  bool shadedOutside() const;
  /// Pixel coordinates (x right, y down, origin at the image's upper-left corner) of a world point.
  Vec2 toPixel(const Vec2& world) const;

 private:
  void drawScaleBarAt(double x0, double y_top, double length_px, double bar_h);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sitenav::render
