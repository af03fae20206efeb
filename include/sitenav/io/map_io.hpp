#pragma once
/// \file Site map files -> GridMap (occupied = true) and back. Formats: ROS map_server YAML with
/// a PGM (P5/P2) or PNG image, MovingAI `.map`, and the ASCII `.grid` test format; see
/// docs/FORMATS.md for the exact rules. Every fault throws sitenav::InputError naming the file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/io/read_file.hpp"

namespace sitenav {

/// How loaders turn pixels into binary occupancy.
struct MapLoadOptions {
  bool unknown_is_occupied = true;      ///< ROS cells between the thresholds (unknown) occupied?
  std::size_t max_cells = 100'000'000;  ///< larger maps are refused (width * height)
  std::size_t max_side = 200'000;       ///< wider or taller maps are refused [cells]
};

/// The valid geometry of a map file (docs/FORMATS.md): resolution and origin outside these are
/// refused, naming the key.
namespace map_limits {
inline constexpr double kMinResolution = 1e-3;   ///< [m / cell]
inline constexpr double kMaxResolution = 100.0;  ///< [m / cell]
inline constexpr double kMaxOriginAbs = 1e7;     ///< [m] |origin x|, |origin y|
}  // namespace map_limits

/// A position given for `map`: \throws InputError "<what>: (x, y) lies outside the map[ <name>]
/// (x in [..] m, y in [..] m)" when it is not on it (e.g. what = "--start", "s.yaml: start").
void requireOnMap(const GridMap& map, const Vec2& position, const std::string& what,
                  const std::string& map_name = "");

/// Loads any supported map, chosen by the extension: `.yaml`/`.yml` (ROS map_server), `.map`
/// (MovingAI), `.grid` (ASCII). \throws InputError on any fault.
GridMap loadMap(const std::string& path, const MapLoadOptions& options = {});

// --- ASCII `.grid` ----------------------------------------------------------------------------

/// Parses the ASCII test format (`sitenav-grid`, optional `resolution R` / `origin X Y`, `map`,
/// rows top first, `.` free, `#` or `@` occupied). \throws InputError naming `source_name`.
GridMap parseAsciiGrid(const std::string& text, const std::string& source_name,
                       const MapLoadOptions& options = {});
/// The ASCII form of a map (exact round trip through parseAsciiGrid).
std::string toAsciiGrid(const GridMap& map);

// --- ROS map_server ---------------------------------------------------------------------------

/// ROS map_server interpretation modes.
enum class RosMapMode { Trinary, Scale, Raw };
const char* toString(RosMapMode m);

/// The keys of a map_server YAML file.
struct RosMapMetadata {
  std::string image;              ///< image path as written in the YAML
  double resolution = 0.0;        ///< [m / pixel]
  Vec2 origin = Vec2::Zero();     ///< [m] world position of the lower-left pixel's corner
  double origin_yaw = 0.0;        ///< [rad] always 0 after parsing (other values are refused)
  bool negate = false;            ///< true: white = occupied
  double occupied_thresh = 0.65;  ///< occupancy probability above which a pixel is occupied
  double free_thresh = 0.196;     ///< occupancy probability below which a pixel is free
  RosMapMode mode = RosMapMode::Trinary;
};

/// A decoded image: samples row-major with row 0 at the TOP, `channels` interleaved samples per
/// pixel (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA), each in 0..max_value.
struct RasterImage {
  int width = 0;
  int height = 0;
  int channels = 1;
  int max_value = 255;
  std::vector<std::uint16_t> samples;
};

/// Parses the YAML text of a map_server file (keys only; the image is not read).
RosMapMetadata parseRosMapYaml(const std::string& yaml_text, const std::string& source_name);
/// Decodes a binary (P5) or ASCII (P2) PGM, header comments allowed. \throws InputError
RasterImage decodePgm(const std::string& bytes, const std::string& source_name,
                      std::size_t max_cells = MapLoadOptions{}.max_cells);
/// Decodes a PNG (gray, gray+alpha, RGB, RGBA, palette) with libpng. \throws InputError
RasterImage decodePng(const std::string& bytes, const std::string& source_name,
                      std::size_t max_cells = MapLoadOptions{}.max_cells);
/// Decodes PGM or PNG, recognised by the magic bytes. \throws InputError
RasterImage decodeImage(const std::string& bytes, const std::string& source_name,
                        std::size_t max_cells = MapLoadOptions{}.max_cells);
/// Reads a PGM or PNG file, no more of it than the image header declares (bytes after the
/// raster or after the PNG's end are never read). \throws InputError naming the file
RasterImage readImageFile(const std::string& path,
                          std::size_t max_cells = MapLoadOptions{}.max_cells);
/// Applies map_server's thresholds and mode to an image; flips it so that row 0 is the bottom.
GridMap rosImageToGrid(const RosMapMetadata& meta, const RasterImage& image,
                       const std::string& source_name, const MapLoadOptions& options = {});
/// Loads a map_server YAML and its image (a relative image path is relative to the YAML).
GridMap loadRosMap(const std::string& yaml_path, const MapLoadOptions& options = {});

/// Writes `yaml_path` and a binary PGM beside it (same stem, `.pgm`): occupied black (0), free
/// white (254), mode trinary, the map's resolution and origin (exact round trip through loadMap).
/// \throws InputError when a file cannot be written.
void saveRosMap(const GridMap& map, const std::string& yaml_path);

}  // namespace sitenav
