// ROS map_server maps: YAML metadata, PGM/PNG images, and the pixel -> occupancy rules.
#include <png.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "yaml_util.hpp"

namespace sitenav {

using detail::quote;

const char* toString(RosMapMode m) {
  switch (m) {
    case RosMapMode::Trinary:
      return "trinary";
    case RosMapMode::Scale:
      return "scale";
    case RosMapMode::Raw:
      return "raw";
  }
  return "unknown";
}

namespace {

// --- YAML keys ---

YAML::Node requiredKey(const YAML::Node& doc, const char* key, const std::string& src) {
  const YAML::Node n = doc[key];
  if (!n.IsDefined() || n.IsNull()) throw InputError(src, std::string("missing key '") + key + "'");
  return n;
}

double numberOf(const YAML::Node& n, const std::string& what, const std::string& src) {
  double v = 0.0;
  if (!n.IsScalar() || !detail::parseDouble(detail::trim(n.Scalar()), v))
    throw InputError(src, what + " must be a finite number" +
                              (n.IsScalar() ? ", got " + quote(n.Scalar()) : std::string()));
  return v;
}

double threshold(const YAML::Node& doc, const char* key, const std::string& src) {
  const double v = numberOf(requiredKey(doc, key, src), std::string("key '") + key + "'", src);
  if (v < 0.0 || v > 1.0)
    throw InputError(src,
                     std::string("key '") + key + "' must lie in [0, 1], got " + std::to_string(v));
  return v;
}

}  // namespace

RosMapMetadata parseRosMapYaml(const std::string& yaml_text, const std::string& src) {
  const YAML::Node doc = detail::loadYaml(yaml_text, src);
  if (!doc.IsMap()) throw InputError(src, "expected a YAML mapping of map_server keys");
  RosMapMetadata m;
  try {
    const YAML::Node image = requiredKey(doc, "image", src);
    if (!image.IsScalar() || image.Scalar().empty())
      throw InputError(src, "key 'image' must be a file name");
    m.image = image.Scalar();

    m.resolution = numberOf(requiredKey(doc, "resolution", src), "key 'resolution'", src);

    const YAML::Node origin = requiredKey(doc, "origin", src);
    if (!origin.IsSequence() || origin.size() != 3)
      throw InputError(src, "key 'origin' must be a list [x, y, yaw]");
    const double ox = numberOf(origin[0], "origin x", src);
    const double oy = numberOf(origin[1], "origin y", src);
    const double yaw = numberOf(origin[2], "origin yaw", src);
    if (std::abs(yaw) > 1e-12)
      throw InputError(
          src, "origin yaw " + std::to_string(yaw) +
                   " rad is not supported: only maps with yaw 0 (axis-aligned) can be loaded");
    detail::checkMapGeometry(m.resolution, ox, oy, src, "key 'resolution'", "key 'origin'");
    m.origin = Vec2(ox, oy);
    m.origin_yaw = 0.0;

    const YAML::Node negate = requiredKey(doc, "negate", src);
    const std::string nv =
        negate.IsScalar() ? std::string(detail::trim(negate.Scalar())) : std::string();
    if (nv == "0" || nv == "false" || nv == "False" || nv == "FALSE")
      m.negate = false;
    else if (nv == "1" || nv == "true" || nv == "True" || nv == "TRUE")
      m.negate = true;
    else
      throw InputError(src, "key 'negate' must be 0 or 1" +
                                (negate.IsScalar() ? ", got " + quote(nv) : std::string()));

    m.occupied_thresh = threshold(doc, "occupied_thresh", src);
    m.free_thresh = threshold(doc, "free_thresh", src);
    if (m.free_thresh > m.occupied_thresh)
      throw InputError(src, "free_thresh " + std::to_string(m.free_thresh) +
                                " is above occupied_thresh " + std::to_string(m.occupied_thresh));

    const YAML::Node mode = doc["mode"];
    if (mode.IsDefined() && !mode.IsNull()) {
      const std::string mv =
          mode.IsScalar() ? std::string(detail::trim(mode.Scalar())) : std::string();
      if (mv == "trinary")
        m.mode = RosMapMode::Trinary;
      else if (mv == "scale")
        m.mode = RosMapMode::Scale;
      else if (mv == "raw")
        m.mode = RosMapMode::Raw;
      else
        throw InputError(src, "key 'mode' must be trinary, scale or raw" +
                                  (mode.IsScalar() ? ", got " + quote(mv) : std::string()));
    }
  } catch (const YAML::Exception& e) {
    throw InputError(src, "invalid map_server YAML: " + e.msg);
  }
  return m;
}

// --- PGM ---

namespace {

/// Reads PGM header tokens and ASCII samples; '#' starts a comment up to the end of the line.
class PgmScanner {
 public:
  static constexpr std::uint64_t kMaxNumber = std::uint64_t{1} << 40;
  PgmScanner(const std::string& bytes, const std::string& src) : b_(bytes), src_(src) {}
  std::size_t pos = 2;

  void skipSpaceAndComments() {
    while (pos < b_.size()) {
      const char c = b_[pos];
      if (c == '#') {
        while (pos < b_.size() && b_[pos] != '\n' && b_[pos] != '\r') ++pos;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos;
      } else {
        break;
      }
    }
  }
  /// A non-negative decimal integer up to `limit`.
  std::uint64_t number(const char* what, std::uint64_t limit) {
    if (limit > kMaxNumber) limit = kMaxNumber;
    skipSpaceAndComments();
    if (pos >= b_.size()) throw InputError(src_, std::string("truncated PGM: missing ") + what);
    if (b_[pos] < '0' || b_[pos] > '9')
      throw InputError(src_, std::string("PGM: bad ") + what + " " +
                                 quote(detail::tokenAt(b_, pos)) +
                                 " (expected a non-negative integer)");
    std::uint64_t v = 0;
    while (pos < b_.size() && b_[pos] >= '0' && b_[pos] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(b_[pos] - '0');
      if (v > limit)
        throw InputError(src_,
                         std::string("PGM: ") + what + " is larger than " + std::to_string(limit));
      ++pos;
    }
    return v;
  }

 private:
  const std::string& b_;
  const std::string& src_;
};

}  // namespace

namespace {

struct PgmHeader {
  std::size_t width = 0, height = 0;
  int maxval = 0;
  bool binary = true;
  std::size_t data_offset = 0;  ///< the first byte after maxval (the separator of P5)
};

PgmHeader parsePgmHeader(const std::string& bytes, const std::string& src, std::size_t max_cells) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2'))
    throw InputError(src, "not a PGM image (expected magic P5 or P2)");
  PgmHeader hd;
  hd.binary = bytes[1] == '5';
  PgmScanner sc(bytes, src);
  const MapLoadOptions defaults;
  hd.width = static_cast<std::size_t>(sc.number("width", defaults.max_side));
  hd.height = static_cast<std::size_t>(sc.number("height", defaults.max_side));
  hd.maxval = static_cast<int>(sc.number("maxval", 65535));
  if (hd.width == 0 || hd.height == 0)
    throw InputError(src, "PGM has no pixels (" + std::to_string(hd.width) + " x " +
                              std::to_string(hd.height) + ")");
  if (hd.maxval == 0) throw InputError(src, "PGM maxval must be 1..65535, got 0");
  detail::checkMapSize(hd.width, hd.height, max_cells, defaults.max_side, src, "image");
  if (sc.pos >= bytes.size()) throw InputError(src, "truncated PGM: no pixel data");
  hd.data_offset = sc.pos;
  return hd;
}

}  // namespace

RasterImage decodePgm(const std::string& bytes, const std::string& src, std::size_t max_cells) {
  const PgmHeader hd = parsePgmHeader(bytes, src, max_cells);
  const bool binary = hd.binary;
  const std::size_t w = hd.width, h = hd.height;
  const int maxval = hd.maxval;
  PgmScanner sc(bytes, src);
  sc.pos = hd.data_offset;
  RasterImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.channels = 1;
  img.max_value = maxval;
  const std::size_t n = w * h;
  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    const char sep = bytes[sc.pos];
    if (sep != ' ' && sep != '\t' && sep != '\n' && sep != '\r')
      throw InputError(src, "PGM: expected whitespace after maxval");
    ++sc.pos;
    const std::size_t bps = maxval < 256 ? 1 : 2;
    const std::size_t have = bytes.size() - sc.pos;
    if (have / bps < n)
      throw InputError(src, "truncated pixel data: expected " + std::to_string(n * bps) +
                                " bytes for " + std::to_string(w) + " x " + std::to_string(h) +
                                " pixels, got " + std::to_string(have));
    img.samples.resize(n);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + sc.pos);
    for (std::size_t k = 0; k < n; ++k) {
      const int v = bps == 1 ? p[k] : (p[2 * k] << 8) | p[2 * k + 1];
      if (v > maxval)
        throw InputError(src, "PGM pixel " + std::to_string(k) + " value " + std::to_string(v) +
                                  " exceeds maxval " + std::to_string(maxval));
      img.samples[k] = static_cast<std::uint16_t>(v);
    }
  } else {
    img.samples.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      sc.skipSpaceAndComments();
      if (sc.pos >= bytes.size())
        throw InputError(src, "truncated pixel data: " + std::to_string(k) + " of " +
                                  std::to_string(n) + " samples in the P2 image");
      const auto v = static_cast<int>(sc.number("sample", 65535));
      if (v > maxval)
        throw InputError(src, "PGM sample " + std::to_string(k) + " value " + std::to_string(v) +
                                  " exceeds maxval " + std::to_string(maxval));
      img.samples[k] = static_cast<std::uint16_t>(v);
    }
  }
  return img;
}

// --- PNG ---

namespace {

/// Finishes a PNG read begun from memory or from a stream; frees `png` in every case.
RasterImage finishPng(png_image& png, bool begun, const std::string& src, std::size_t max_cells) {
  if (!begun) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw InputError(src, "invalid PNG: " + msg);
  }
  const std::size_t w = png.width, h = png.height;
  if (w == 0 || h == 0) {
    png_image_free(&png);
    throw InputError(src, "PNG has no pixels");
  }
  try {
    detail::checkMapSize(w, h, max_cells, MapLoadOptions{}.max_side, src, "image");
  } catch (const InputError&) {
    png_image_free(&png);
    throw;
  }
  const bool color = (png.format & PNG_FORMAT_FLAG_COLOR) != 0;
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = (color ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY) | (alpha ? PNG_FORMAT_FLAG_ALPHA : 0u);
  std::vector<unsigned char> buffer(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, buffer.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw InputError(src, "invalid or truncated PNG: " + msg);
  }
  png_image_free(&png);
  RasterImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.channels = static_cast<int>(PNG_IMAGE_PIXEL_CHANNELS(png.format));
  img.max_value = 255;
  img.samples.assign(buffer.begin(), buffer.end());
  return img;
}

png_image newPng() {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  return png;
}

constexpr unsigned char kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// The head of an image file read first: magic bytes, and the whole PGM header with its comments.
constexpr std::size_t kPgmHeadBytes = std::size_t{64} << 10;

bool isPng(const std::string& bytes) {
  return bytes.size() >= 8 && std::memcmp(bytes.data(), kPngMagic, 8) == 0;
}
bool isPgm(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2');
}

}  // namespace

RasterImage decodePng(const std::string& bytes, const std::string& src, std::size_t max_cells) {
  png_image png = newPng();
  const bool begun = png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()) != 0;
  return finishPng(png, begun, src, max_cells);
}

RasterImage decodeImage(const std::string& bytes, const std::string& src, std::size_t max_cells) {
  if (isPng(bytes)) return decodePng(bytes, src, max_cells);
  if (isPgm(bytes)) return decodePgm(bytes, src, max_cells);
  throw InputError(src, "unsupported image format (expected a PGM P5/P2 or a PNG)");
}

RasterImage readImageFile(const std::string& path, std::size_t max_cells) {
  InputFile file(path);
  std::string bytes = file.read(kPgmHeadBytes);
  if (isPng(bytes)) {
    // libpng reads the stream chunk by chunk up to IEND: what follows is never read.
    file.rewind();
    png_image png = newPng();
    const bool begun = png_image_begin_read_from_stdio(&png, file.stream()) != 0;
    return finishPng(png, begun, path, max_cells);
  }
  if (!isPgm(bytes))
    throw InputError(path, "unsupported image format (expected a PGM P5/P2 or a PNG)");
  PgmHeader hd;
  try {
    hd = parsePgmHeader(bytes, path, max_cells);
  } catch (const InputError&) {
    if (bytes.size() < file.size())
      throw InputError(path, "PGM header (with its comments) longer than 64 KiB, or malformed");
    throw;
  }
  // What the header declares, and no more: P5 one or two bytes per pixel after one separator;
  // P2 at most 8 characters per sample (5 digits and separators) plus 64 KiB for comments.
  const std::size_t n = hd.width * hd.height;
  const std::size_t declared =
      hd.binary ? 1 + n * (hd.maxval < 256 ? 1 : 2) : 8 * n + kPgmHeadBytes;
  const std::size_t total = hd.data_offset + declared;
  if (total > bytes.size())
    file.readAppend(bytes, total - bytes.size());
  else
    bytes.resize(total);
  return decodePgm(bytes, path, max_cells);
}

// --- pixels -> occupancy ---

namespace {

/// The cell of every gray sample 0 .. max_value (map_server's rule, as rosImageToGrid applies it
/// to each pixel of a colour image).
std::vector<std::uint8_t> grayTable(const RosMapMetadata& meta, int max_value,
                                    std::uint8_t unknown) {
  std::vector<std::uint8_t> table(static_cast<std::size_t>(max_value) + 1);
  const double maxv = max_value;
  for (int v = 0; v <= max_value; ++v) {
    std::uint8_t out = unknown;
    if (meta.mode == RosMapMode::Raw) {
      if (v <= 100) {
        const double p = v / 100.0;
        out = p > meta.occupied_thresh ? 1 : (p < meta.free_thresh ? 0 : unknown);
      }
    } else {
      const double shade = v / maxv;
      const double p = meta.negate ? shade : 1.0 - shade;
      out = p > meta.occupied_thresh ? 1 : (p < meta.free_thresh ? 0 : unknown);
    }
    table[static_cast<std::size_t>(v)] = out;
  }
  return table;
}

}  // namespace

GridMap rosImageToGrid(const RosMapMetadata& meta, const RasterImage& image, const std::string& src,
                       const MapLoadOptions& options) {
  const std::size_t w = static_cast<std::size_t>(std::max(image.width, 0));
  const std::size_t h = static_cast<std::size_t>(std::max(image.height, 0));
  if (w == 0 || h == 0) throw InputError(src, "image has no pixels");
  if (image.channels < 1 || image.channels > 4 || image.max_value < 1 ||
      image.samples.size() != w * h * static_cast<std::size_t>(image.channels))
    throw InputError(src, "inconsistent image buffer");
  detail::checkMapSize(w, h, options.max_cells, options.max_side, src, "image");
  const int ch = image.channels;
  const int color_channels = ch >= 3 ? 3 : 1;
  const bool has_alpha = ch == 2 || ch == 4;
  const double maxv = image.max_value;
  const std::uint8_t unknown = options.unknown_is_occupied ? 1 : 0;
  GridMap map(image.width, image.height, meta.resolution, meta.origin);
  auto& cells = map.mutableData();
  if (ch == 1) {
    // Gray images (the usual case): one table lookup per pixel, same rule as below.
    const std::vector<std::uint8_t> table = grayTable(meta, image.max_value, unknown);
    for (std::size_t r = 0; r < h; ++r) {
      const std::uint16_t* src_row = &image.samples[r * w];
      std::uint8_t* dst =
          &cells[(h - 1 - r) * w];  // image row 0 is the top (docs/FORMATS.md, "Conventions")
      for (std::size_t i = 0; i < w; ++i)
        dst[i] = src_row[i] <= image.max_value ? table[src_row[i]] : unknown;
    }
    return map;
  }
  for (std::size_t r = 0; r < h; ++r) {
    const std::size_t j = h - 1 - r;  // image row 0 is the top (docs/FORMATS.md, "Conventions")
    for (std::size_t i = 0; i < w; ++i) {
      const std::uint16_t* px = &image.samples[(r * w + i) * static_cast<std::size_t>(ch)];
      double sum = 0.0;
      for (int c = 0; c < color_channels; ++c) sum += px[c];
      const double avg = sum / color_channels;
      std::uint8_t v = unknown;
      if (meta.mode == RosMapMode::Raw) {
        // Raw: the sample itself is the occupancy in percent; > 100 is unknown.
        if (avg <= 100.0) {
          const double p = avg / 100.0;
          v = p > meta.occupied_thresh ? 1 : (p < meta.free_thresh ? 0 : unknown);
        }
      } else if (meta.mode == RosMapMode::Scale && has_alpha && px[ch - 1] < image.max_value) {
        v = unknown;  // map_server: a transparent pixel is unknown in scale mode
      } else {
        // map_server: occupancy probability p = (255 - shade) / 255, or shade / 255 when negated.
        const double shade = avg / maxv;
        const double p = meta.negate ? shade : 1.0 - shade;
        v = p > meta.occupied_thresh ? 1 : (p < meta.free_thresh ? 0 : unknown);
      }
      cells[j * w + i] = v;
    }
  }
  return map;
}

namespace {

// --- the direct readers: gray images straight into the grid ---
// The usual maps (8-bit binary PGM, gray PNG without alpha) are read into the grid's own rows
// and mapped through the 256-entry gray table in place: no copy of the file, no 16-bit image.
// Anything else, or anything wrong with the file, is left to the general path
// (readImageFile + rosImageToGrid), which reads the file again and names the fault: the cells
// and every error message are the same either way.

bool fitsLimits(std::size_t w, std::size_t h, const MapLoadOptions& options) {
  const std::size_t side = std::min(options.max_side, MapLoadOptions{}.max_side);
  return w > 0 && h > 0 && w <= side && h <= side && w <= options.max_cells / h;
}

/// Every cell through the table (entries 0 .. 255); false if one was `kBad`.
constexpr std::uint8_t kBad = 2;
bool mapCells(std::uint8_t* cells, std::size_t n, const std::vector<std::uint8_t>& table) {
  std::uint8_t seen = 0;
  for (std::size_t k = 0; k < n; ++k) {
    cells[k] = table[cells[k]];
    seen |= cells[k];
  }
  return (seen & kBad) == 0;
}

std::optional<GridMap> readGrayPgm(InputFile& file, const std::string& head,
                                   const RosMapMetadata& meta, const MapLoadOptions& options) {
  if (head.size() < 2 || head[0] != 'P' || head[1] != '5') return std::nullopt;
  const PgmHeader hd = parsePgmHeader(head, file.path(), options.max_cells);
  const std::size_t w = hd.width, h = hd.height, start = hd.data_offset + 1;
  const char sep = head[hd.data_offset];
  if (hd.maxval > 255 || !fitsLimits(w, h, options) ||
      (sep != ' ' && sep != '\t' && sep != '\n' && sep != '\r') || file.size() < start ||
      file.size() - start < w * h)
    return std::nullopt;
  std::vector<std::uint8_t> table = grayTable(meta, hd.maxval, options.unknown_is_occupied ? 1 : 0);
  table.resize(256, kBad);  // a sample above maxval: the general path refuses it
  GridMap map(static_cast<int>(w), static_cast<int>(h), meta.resolution, meta.origin);
  std::uint8_t* cells = map.mutableData().data();
  const std::size_t in_head = std::min(w * h, head.size() - start);
  for (std::size_t r = 0; r < h; ++r) {
    std::uint8_t* dst = cells + (h - 1 - r) * w;  // image row 0 is the top
    const std::size_t k = r * w;
    const std::size_t got = k < in_head ? std::min(w, in_head - k) : 0;
    if (got > 0) std::memcpy(dst, head.data() + start + k, got);
    if (got < w && std::fread(dst + got, 1, w - got, file.stream()) != w - got) return std::nullopt;
    if (!mapCells(dst, w, table)) return std::nullopt;
  }
  return map;
}

std::optional<GridMap> readGrayPng(InputFile& file, const RosMapMetadata& meta,
                                   const MapLoadOptions& options) {
  file.rewind();
  png_image png = newPng();
  if (!png_image_begin_read_from_stdio(&png, file.stream())) {
    png_image_free(&png);
    return std::nullopt;
  }
  const std::size_t w = png.width, h = png.height;
  if ((png.format & (PNG_FORMAT_FLAG_COLOR | PNG_FORMAT_FLAG_ALPHA)) != 0 ||
      !fitsLimits(w, h, options)) {
    png_image_free(&png);
    return std::nullopt;
  }
  png.format = PNG_FORMAT_GRAY;
  GridMap map(static_cast<int>(w), static_cast<int>(h), meta.resolution, meta.origin);
  std::vector<std::uint8_t>& cells = map.mutableData();
  // A negative stride: the bottom image row first, as the grid's row 0.
  const bool read =
      png_image_finish_read(&png, nullptr, cells.data(), -static_cast<png_int_32>(w), nullptr) != 0;
  png_image_free(&png);
  if (!read) return std::nullopt;
  const std::vector<std::uint8_t> table = grayTable(meta, 255, options.unknown_is_occupied ? 1 : 0);
  mapCells(cells.data(), cells.size(), table);
  return map;
}

/// The map of a gray image read directly, or nothing (then the general path reads it).
std::optional<GridMap> readGrayDirect(const std::string& path, const RosMapMetadata& meta,
                                      const MapLoadOptions& options) {
  try {
    InputFile file(path);
    const std::string head = file.read(kPgmHeadBytes);
    if (isPng(head)) return readGrayPng(file, meta, options);
    return readGrayPgm(file, head, meta, options);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace

GridMap loadRosMap(const std::string& yaml_path, const MapLoadOptions& options) {
  const RosMapMetadata meta =
      parseRosMapYaml(readFileBytes(yaml_path, file_limits::kSettings), yaml_path);
  std::filesystem::path image_path(meta.image);
  if (image_path.is_relative())
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  const std::string ip = image_path.string();
  if (std::optional<GridMap> direct = readGrayDirect(ip, meta, options)) return std::move(*direct);
  RasterImage image;
  try {
    image = readImageFile(ip, options.max_cells);
  } catch (const InputError& e) {
    throw InputError(yaml_path, "image " + quote(meta.image, 200) + ": " + e.what());
  }
  return rosImageToGrid(meta, image, ip, options);
}

}  // namespace sitenav
