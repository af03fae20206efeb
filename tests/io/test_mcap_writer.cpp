// The MCAP writer against the specification's layout (https://mcap.dev/spec), walked record by
// record here (the independent reader is Foxglove's @mcap/core: CTest McapFoxglove): magic at
// both ends; Header; Schemas and Channels; Chunks whose CRC and message indexes are right; Data
// End with the CRC of everything before it; summary groups where the Summary Offsets point; the
// Footer and its CRC. Also the Foxglove log's topics and schemas.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "sitenav/io/foxglove_log.hpp"
#include "sitenav/io/mcap_writer.hpp"
#include "support/temp_files.hpp"

using namespace sitenav;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s.at(at + i));
  return v;
}

std::uint32_t crcOf(const std::string& s, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(s.data() + from), static_cast<uInt>(to - from)));
}

struct Record {
  std::uint8_t op;
  std::size_t at, content, end;  // offsets: record start, content start, record end
};

// The records from `from` up to `to`, each inside the file.
std::vector<Record> walk(const std::string& f, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  for (std::size_t at = from; at < to;) {
    const auto len = le(f, at + 1, 8);
    out.push_back({static_cast<std::uint8_t>(f[at]), at, at + 9, at + 9 + len});
    EXPECT_LE(out.back().end, to);
    at = out.back().end;
  }
  return out;
}

TEST(McapWriter, FollowsTheSpecificationsLayout) {
  test::TempDir d;
  const std::string path = d.path("t.mcap");
  {
    io::McapWriter w(path, "", 200);  // tiny chunks: several of them
    const auto s = w.addSchema("test.Thing", "jsonschema", R"({"type":"object"})");
    const auto a = w.addChannel(s, "/a", "json"), b = w.addChannel(s, "/b", "json");
    for (int i = 0; i < 20; ++i)
      w.write(i % 3 ? a : b, 1000u * i, R"({"i":)" + std::to_string(i) + "}");
    w.finish();
  }
  const std::string f = slurp(path);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 100u);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  // Footer: the last record before the magic, 20 bytes of content.
  const std::size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(f[footer], 0x02);
  const auto summary_start = le(f, footer + 9, 8), offsets_start = le(f, footer + 17, 8);
  EXPECT_EQ(le(f, footer + 25, 4), crcOf(f, summary_start, footer + 25));
  // The data section: Header, Schema, Channels, then Chunks each followed by Message Indexes,
  // and Data End with the CRC of every byte before it.
  const auto data = walk(f, 8, summary_start);
  ASSERT_GE(data.size(), 6u);
  EXPECT_EQ(data[0].op, 0x01);
  EXPECT_EQ(data[1].op, 0x03);
  EXPECT_EQ(data[2].op, 0x04);
  EXPECT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(le(f, data.back().content, 4), crcOf(f, 0, data.back().at));
  int chunks = 0, messages = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].op != 0x06) continue;
    ++chunks;
    const std::size_t c = data[i].content;
    const auto size = le(f, c + 16, 8);
    const auto compression_len = le(f, c + 28, 4);
    EXPECT_EQ(compression_len, 0u);  // uncompressed
    const std::size_t records = c + 32 + 8;
    EXPECT_EQ(le(f, c + 32, 8), size);
    EXPECT_EQ(le(f, c + 24, 4), crcOf(f, records, records + size));
    for (const Record& m : walk(f, records, records + size)) messages += m.op == 0x05;
    EXPECT_EQ(data[i + 1].op, 0x07) << "a chunk's message indexes follow it";
  }
  EXPECT_GE(chunks, 3);
  EXPECT_EQ(messages, 20);
  // Summary Offsets point at groups of one opcode each: schemas, channels, statistics, chunks.
  std::map<int, int> group_counts;
  for (const Record& o : walk(f, offsets_start, footer)) {
    ASSERT_EQ(o.op, 0x0E);
    const int op = static_cast<unsigned char>(f[o.content]);
    const auto start = le(f, o.content + 1, 8), len = le(f, o.content + 9, 8);
    for (const Record& r : walk(f, start, start + len)) {
      EXPECT_EQ(r.op, op);
      ++group_counts[op];
    }
  }
  EXPECT_EQ(group_counts[0x03], 1);
  EXPECT_EQ(group_counts[0x04], 2);
  EXPECT_EQ(group_counts[0x0B], 1);
  EXPECT_EQ(group_counts[0x08], chunks);
}

TEST(FoxgloveLog, TopicsAndTheirSchemas) {
  const auto topics = io::foxgloveTopics();
  std::map<std::string, std::string> types;
  for (const auto& t : topics) {
    types[t.topic] = t.schema_name;
    const auto schema = nlohmann::json::parse(t.schema);
    EXPECT_EQ(schema.at("title"), t.schema_name);
    EXPECT_EQ(schema.at("type"), "object");
  }
  const std::map<std::string, std::string> want = {
      {"/map", "foxglove.Grid"},          {"/plan", "foxglove.SceneUpdate"},
      {"/tf", "foxglove.FrameTransform"}, {"/machine", "foxglove.PoseInFrame"},
      {"/estimate", "foxglove.Odometry"}, {"/movers", "foxglove.SceneUpdate"},
      {"/boxes", "foxglove.SceneUpdate"}, {"/events", "foxglove.Log"}};
  EXPECT_EQ(types, want);
  // A JSON reader finds the grid's bytes by their encoding.
  for (const auto& t : topics)
    if (t.topic == "/map")
      EXPECT_EQ(nlohmann::json::parse(t.schema)["properties"]["data"]["contentEncoding"], "base64");
}

TEST(McapWriter, AnUnwritablePathIsNamed) {
  test::expectInputError([] { io::McapWriter w("/nonexistent/dir/x.mcap"); },
                         {"/nonexistent/dir/x.mcap", "cannot write"});
}

}  // namespace
