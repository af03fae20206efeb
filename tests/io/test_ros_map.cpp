#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "support/temp_files.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using namespace sitenav;

namespace {

using test::expectInputError;
using test::TempDir;

std::string pgm5(int w, int h, const std::vector<std::uint8_t>& px,
                 const std::string& comment = "") {
  std::string s = "P5\n" + comment + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  s.append(px.begin(), px.end());
  return s;
}

// --- a minimal PNG encoder (stored deflate blocks) so the tests need no libpng/zlib ---
std::uint32_t crc32(const std::string& data) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}
void put32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}
std::string chunk(const std::string& type, const std::string& data) {
  std::string s;
  put32(s, static_cast<std::uint32_t>(data.size()));
  const std::string td = type + data;
  s += td;
  put32(s, crc32(td));
  return s;
}
/// color_type 0 gray, 2 RGB, 4 gray+alpha, 6 RGBA; 8-bit samples, rows top first.
std::string makePng(int w, int h, int color_type, const std::vector<std::uint8_t>& samples) {
  const int ch = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
  std::string raw;
  for (int r = 0; r < h; ++r) {
    raw += '\0';  // filter: none
    for (int k = 0; k < w * ch; ++k)
      raw += static_cast<char>(samples[static_cast<std::size_t>(r * w * ch + k)]);
  }
  std::string z = "\x78\x01";
  for (std::size_t pos = 0; pos < raw.size() || pos == 0; pos += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    z += static_cast<char>(pos + n >= raw.size() ? 1 : 0);
    z += static_cast<char>(n & 0xff);
    z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xff);
    z += static_cast<char>((~n >> 8) & 0xff);
    z += raw.substr(pos, n);
    if (raw.empty()) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr, static_cast<std::uint32_t>(h));
  ihdr += static_cast<char>(8);
  ihdr += static_cast<char>(color_type);
  ihdr += std::string(3, '\0');
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) +
         chunk("IEND", "");
}

const char* kYaml =
    "image: m.pgm\nresolution: 0.1\norigin: [1.5, -2.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

}  // namespace

TEST(RosMap, TrinaryPgmFlipAndThresholds) {
  TempDir d;
  // top row: occupied, unknown(205), free(254); bottom row: free, free, occupied
  d.file("m.pgm", pgm5(3, 2, {0, 205, 254, 254, 255, 0}, "# a comment\n# another\n"));
  const GridMap m = loadMap(d.file("m.yaml", kYaml));
  ASSERT_EQ(m.width(), 3);
  ASSERT_EQ(m.height(), 2);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.1);
  EXPECT_EQ(m.origin(), Vec2(1.5, -2.0));
  EXPECT_TRUE(m.occupied(0, 1));
  EXPECT_TRUE(m.occupied(1, 1));  // unknown -> occupied by default
  EXPECT_FALSE(m.occupied(2, 1));
  EXPECT_FALSE(m.occupied(0, 0));
  EXPECT_FALSE(m.occupied(1, 0));
  EXPECT_TRUE(m.occupied(2, 0));
  MapLoadOptions o;
  o.unknown_is_occupied = false;
  EXPECT_FALSE(loadMap(d.path("m.yaml"), o).occupied(1, 1));
}

TEST(RosMap, NegateAndAsciiPgm) {
  TempDir d;
  d.file("m.pgm", "P2\n# ascii\n2 1\n# maxval next\n15\n0 15\n");
  const GridMap m = loadMap(d.file("m.yaml",
                                   "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"));
  EXPECT_FALSE(m.occupied(0, 0));  // black, negated -> free
  EXPECT_TRUE(m.occupied(1, 0));
}

TEST(RosMap, SixteenBitPgm) {
  std::string s = "P5 2 1 1000\n";
  s += std::string("\x00\x00\x03\xe8", 4);  // 0 and 1000
  const RasterImage img = decodePgm(s, "16.pgm");
  ASSERT_EQ(img.samples.size(), 2u);
  EXPECT_EQ(img.max_value, 1000);
  EXPECT_EQ(img.samples[1], 1000);
}

TEST(RosMap, ScaleAndRawModes) {
  RosMapMetadata meta;
  meta.resolution = 1.0;
  meta.mode = RosMapMode::Scale;
  RasterImage img;
  img.width = 3;
  img.height = 1;
  img.channels = 2;
  img.samples = {0, 255, 0, 100, 255, 255};  // black opaque, black transparent, white opaque
  GridMap m = rosImageToGrid(meta, img, "s");
  EXPECT_TRUE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(1, 0));  // transparent -> unknown -> occupied
  EXPECT_FALSE(m.occupied(2, 0));
  meta.mode = RosMapMode::Raw;
  img.channels = 1;
  img.samples = {0, 100, 255};
  m = rosImageToGrid(meta, img, "r");
  EXPECT_FALSE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(1, 0));
  EXPECT_TRUE(m.occupied(2, 0));  // > 100 unknown
  MapLoadOptions o;
  o.unknown_is_occupied = false;
  EXPECT_FALSE(rosImageToGrid(meta, img, "r", o).occupied(2, 0));
}

TEST(RosMap, PngGrayRgbAndAlpha) {
  TempDir d;
  d.file("g.png", makePng(2, 2, 0, {0, 254, 254, 0}));
  GridMap m = loadMap(d.file("g.yaml", std::string(kYaml).replace(7, 5, "g.png")));
  ASSERT_EQ(m.width(), 2);
  EXPECT_TRUE(m.occupied(0, 1));
  EXPECT_FALSE(m.occupied(1, 1));
  EXPECT_FALSE(m.occupied(0, 0));
  EXPECT_TRUE(m.occupied(1, 0));
  const RasterImage rgb = decodePng(makePng(2, 1, 2, {255, 255, 255, 0, 0, 0}), "c.png");
  EXPECT_EQ(rgb.channels, 3);
  EXPECT_EQ(rgb.samples[0], 255);
  EXPECT_EQ(rgb.samples[5], 0);
  const RasterImage rgba = decodePng(makePng(1, 1, 6, {10, 20, 30, 40}), "a.png");
  EXPECT_EQ(rgba.channels, 4);
  EXPECT_EQ(rgba.samples[3], 40);
  const RasterImage ga = decodePng(makePng(1, 1, 4, {10, 40}), "ga.png");
  EXPECT_EQ(ga.channels, 2);
}

TEST(RosMap, WriterRoundTrip) {
  TempDir d;
  std::mt19937 rng(11);
  for (int t = 0; t < 20; ++t) {
    const int w = 1 + static_cast<int>(rng() % 40), h = 1 + static_cast<int>(rng() % 40);
    GridMap m(w, h, 0.05 * (1 + rng() % 7), Vec2(-10.3 + 0.7 * (rng() % 30), 1.0 / 7.0));
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) m.set(i, j, rng() % 4 == 0);
    const std::string yaml = d.path("rt" + std::to_string(t) + ".yaml");
    saveRosMap(m, yaml);
    EXPECT_TRUE(fs::exists(d.path("rt" + std::to_string(t) + ".pgm")));
    EXPECT_EQ(loadMap(yaml), m) << "trial " << t;
  }
  expectInputError([&] { saveRosMap(GridMap(2, 2, 1.0), d.path("no/such/dir/x.yaml")); },
                   {"x.pgm", "cannot write"});
}

TEST(RosMap, BadYaml) {
  TempDir d;
  d.file("m.pgm", pgm5(1, 1, {0}));
  auto withYaml = [&](const std::string& yaml) {
    return [&d, yaml] { loadMap(d.file("b.yaml", yaml)); };
  };
  const std::string ok = kYaml;
  auto without = [&](const std::string& key) {
    std::string s;
    std::size_t pos = 0;
    while (pos < ok.size()) {
      const std::size_t e = ok.find('\n', pos);
      const std::string line = ok.substr(pos, e - pos + 1);
      if (line.rfind(key + ":", 0) != 0) s += line;
      pos = e + 1;
    }
    return s;
  };
  auto replaced = [&](const std::string& key, const std::string& value) {
    return without(key) + key + ": " + value + "\n";
  };
  EXPECT_NO_THROW(withYaml(ok)());
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    expectInputError(withYaml(without(key)), {"b.yaml", std::string("missing key '") + key + "'"});
  expectInputError(withYaml(replaced("resolution", "abc")), {"b.yaml", "resolution", "'abc'"});
  expectInputError(withYaml(replaced("resolution", "0.1x")), {"resolution"});
  expectInputError(withYaml(replaced("resolution", "-1")), {"resolution", "[0.001, 100]"});
  expectInputError(withYaml(replaced("resolution", "[1, 2]")), {"resolution", "number"});
  expectInputError(withYaml(replaced("origin", "[0, 0]")), {"origin", "[x, y, yaw]"});
  expectInputError(withYaml(replaced("origin", "5")), {"origin"});
  expectInputError(withYaml(replaced("origin", "[0, a, 0]")), {"origin y"});
  expectInputError(withYaml(replaced("origin", "[0, 0, 0.5]")), {"b.yaml", "yaw", "not supported"});
  expectInputError(withYaml(replaced("negate", "2")), {"negate"});
  expectInputError(withYaml(replaced("occupied_thresh", "1.5")), {"occupied_thresh", "[0, 1]"});
  expectInputError(withYaml(replaced("free_thresh", "0.9")), {"free_thresh", "above"});
  expectInputError(withYaml(ok + "mode: fancy\n"), {"mode", "'fancy'"});
  expectInputError(withYaml("image: [unclosed\n"), {"b.yaml", "not valid YAML"});
  expectInputError(withYaml("- a\n- b\n"), {"b.yaml", "mapping"});
  expectInputError(withYaml(""), {"b.yaml"});
  expectInputError(withYaml(replaced("image", "nothere.pgm")),
                   {"b.yaml", "nothere.pgm", "cannot open"});
  d.file("t.txt", "hello");
  expectInputError(withYaml(replaced("image", "t.txt")), {"t.txt", "unsupported image format"});
}

TEST(RosMap, BadPgm) {
  expectInputError([] { decodePgm("P6\n1 1\n255\n\x01\x02\x03", "x.pgm"); }, {"x.pgm", "P5 or P2"});
  expectInputError([] { decodePgm("P5\n2 2\n255\n\x01\x02\x03", "x.pgm"); },
                   {"x.pgm", "truncated pixel data", "expected 4"});
  expectInputError([] { decodePgm("P5\n2 2\n255", "x.pgm"); }, {"truncated"});
  expectInputError([] { decodePgm("P5\n2\n", "x.pgm"); }, {"truncated", "height"});
  expectInputError([] { decodePgm("P5\n2 x\n255\n", "x.pgm"); }, {"bad height"});
  expectInputError([] { decodePgm("P5\n0 2\n255\n", "x.pgm"); }, {"no pixels"});
  expectInputError([] { decodePgm("P5\n1 1\n0\n\x01", "x.pgm"); }, {"maxval"});
  expectInputError([] { decodePgm("P5\n1 1\n70000\n\x01", "x.pgm"); },
                   {"maxval", "larger than 65535"});
  expectInputError([] { decodePgm("P5\n99999999999 1\n255\n", "x.pgm"); },
                   {"width", "larger than"});
  expectInputError([] { decodePgm("P5\n20000 20000\n255\n", "x.pgm"); },
                   {"exceeds the limit of 100000000"});
  expectInputError([] { decodePgm("P5\n3 3\n255\n", "x.pgm", 8); }, {"limit of 8"});
  expectInputError([] { decodePgm("P2\n2 1\n255\n1\n", "x.pgm"); },
                   {"truncated pixel data", "1 of 2"});
  expectInputError([] { decodePgm("P2\n2 1\n10\n1 11\n", "x.pgm"); }, {"exceeds maxval"});
  expectInputError([] { decodePgm("P5\n1 1\n100\n\xc8", "x.pgm"); }, {"exceeds maxval"});
  expectInputError([] { decodePgm("P5\n1 1\n255x", "x.pgm"); }, {"whitespace"});
}

TEST(RosMap, BadPng) {
  const std::string good = makePng(2, 2, 0, {0, 1, 2, 3});
  EXPECT_EQ(decodePng(good, "ok.png").samples.size(), 4u);
  expectInputError([&] { decodePng(good.substr(0, 40), "t.png"); }, {"t.png", "PNG"});
  std::string corrupt = good;
  corrupt[good.size() - 20] ^= 0x55;  // inside IDAT: CRC mismatch
  expectInputError([&] { decodePng(corrupt, "c.png"); }, {"c.png", "PNG"});
  expectInputError([&] { decodePng("not a png at all", "n.png"); }, {"n.png", "invalid PNG"});
  expectInputError(
      [&] { decodePng(makePng(10, 10, 0, std::vector<std::uint8_t>(100, 0)), "big.png", 50); },
      {"big.png", "limit of 50"});
}

TEST(RosMap, SharedMapsLoad) {
  const fs::path dir = test::dataDir() / "ros_maps";
  if (test::dataDir().empty() || !fs::is_directory(dir))
    GTEST_SKIP() << "no ../shared/data/ros_maps";
  struct Expect {
    const char* name;
    int w, h;
    double res, ox, oy;
  };
  const Expect expected[] = {
      {"depot", 604, 307, 0.05, 0.0, 0.0},
      {"warehouse", 1006, 1674, 0.03, -15.1, -25.0},
      {"tb3_sandbox", 384, 384, 0.05, -10.0, -10.0},
      {"turtlebot3_world", 384, 384, 0.05, -10.0, -10.0},
      {"100by100_10", 2000, 2000, 0.05, 0.0, 0.0},
      {"100by100_20", 2000, 2000, 0.05, 0.0, 0.0},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.name);
    const std::string yaml = (dir / (std::string(e.name) + ".yaml")).string();
    const GridMap m = loadMap(yaml);
    EXPECT_EQ(m.width(), e.w);
    EXPECT_EQ(m.height(), e.h);
    EXPECT_DOUBLE_EQ(m.resolution(), e.res);
    EXPECT_DOUBLE_EQ(m.origin().x(), e.ox);
    EXPECT_DOUBLE_EQ(m.origin().y(), e.oy);
    // Some free space and some obstacles; the flip puts image row 0 at the top.
    EXPECT_GT(m.occupiedCount(), 0u);
    EXPECT_LT(m.occupiedCount(), m.cellCount());
    const RasterImage img = decodePgm(
        readFileBytes((dir / (std::string(e.name) + ".pgm")).string(), file_limits::kTable), "pgm");
    const RosMapMetadata meta = parseRosMapYaml(readFileBytes(yaml, file_limits::kSettings), yaml);
    for (int r : {0, e.h / 3, e.h - 1}) {
      for (int i : {0, e.w / 2, e.w - 1}) {
        const int v = img.samples[static_cast<std::size_t>(r) * static_cast<std::size_t>(e.w) +
                                  static_cast<std::size_t>(i)];
        const double p = meta.negate ? v / 255.0 : 1.0 - v / 255.0;
        if (p > meta.occupied_thresh) {
          EXPECT_TRUE(m.occupied(i, e.h - 1 - r));
        }
        if (p < meta.free_thresh) {
          EXPECT_FALSE(m.occupied(i, e.h - 1 - r));
        }
      }
    }
  }
}
