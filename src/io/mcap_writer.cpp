// MCAP records as the specification lays them out (https://mcap.dev/spec): every integer little
// endian; a record is <opcode u8><content length u64><content>; a string is <length u32><bytes>;
// a map is <byte length u32><entries>.
#include "sitenav/io/mcap_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>

#include "sitenav/io/error.hpp"

namespace sitenav::io {
namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

/// Little-endian fields appended to a byte string.
struct Bytes {
  std::string s;
  Bytes& u8(std::uint8_t v) {
    s.push_back(static_cast<char>(v));
    return *this;
  }
  template <class T>
  Bytes& le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v); }
  Bytes& u32(std::uint32_t v) { return le(v); }
  Bytes& u64(std::uint64_t v) { return le(v); }
  Bytes& str(std::string_view v) {  // also the uint32-length-prefixed byte arrays
    u32(static_cast<std::uint32_t>(v.size()));
    s.append(v);
    return *this;
  }
  Bytes& raw(std::string_view v) {
    s.append(v);
    return *this;
  }
};

std::string record(Opcode op, const std::string& content) {
  return Bytes().u8(op).u64(content.size()).raw(content).s;
}

unsigned long crc(unsigned long c, std::string_view bytes) {
  // zlib's crc32 takes at most 4 GiB a call.
  for (std::size_t off = 0; off < bytes.size(); off += 1u << 30) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - off, 1u << 30);
    c = crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + off), static_cast<uInt>(n));
  }
  return c;
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& profile, std::size_t chunk_bytes)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc), chunk_bytes_(chunk_bytes) {
  if (!out_) throw InputError(path, "cannot write file");
  data_crc_ = crc32(0L, Z_NULL, 0);
  put(kMagic);
  put(record(kHeader, Bytes().str(profile).str("sitenav").s));
}

McapWriter::~McapWriter() = default;

void McapWriter::put(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  pos_ += bytes.size();
  if (in_data_section_) data_crc_ = crc(data_crc_, bytes);
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 is "no schema"
  schema_records_.push_back(record(kSchema, Bytes().u16(id).str(name).str(encoding).str(data).s));
  put(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema, const std::string& topic,
                                     const std::string& message_encoding) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  // No metadata: an empty map (byte length 0).
  channel_records_.push_back(
      record(kChannel, Bytes().u16(id).u16(schema).str(topic).str(message_encoding).u32(0).s));
  put(channel_records_.back());
  sequence_.push_back(0);
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t t, std::string_view data) {
  if (channel >= sequence_.size()) throw std::invalid_argument("McapWriter: unknown channel");
  if (chunk_.empty()) chunk_start_ = chunk_end_ = t;
  chunk_start_ = std::min(chunk_start_, t);
  chunk_end_ = std::max(chunk_end_, t);
  chunk_index_[channel].emplace_back(t, chunk_.size());
  chunk_ +=
      record(kMessage, Bytes().u16(channel).u32(sequence_[channel]++).u64(t).u64(t).raw(data).s);
  if (message_count_ == 0) first_time_ = last_time_ = t;
  first_time_ = std::min(first_time_, t);
  last_time_ = std::max(last_time_, t);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_bytes_) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci{chunk_start_, chunk_end_, pos_, 0, 0, chunk_.size(), {}};
  const std::string chunk =
      record(kChunk, Bytes()
                         .u64(chunk_start_)
                         .u64(chunk_end_)
                         .u64(chunk_.size())
                         .u32(static_cast<std::uint32_t>(crc(crc32(0L, Z_NULL, 0), chunk_)))
                         .str("")  // no compression
                         .u64(chunk_.size())
                         .raw(chunk_)
                         .s);
  put(chunk);
  ci.length = chunk.size();
  const std::uint64_t index_start = pos_;
  for (auto& [channel, entries] : chunk_index_) {  // in channel id order, entries by log time
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Bytes e;
    for (const auto& [t, offset] : entries) e.u64(t).u64(offset);
    ci.index_offsets[channel] = pos_;
    put(record(kMessageIndex, Bytes().u16(channel).str(e.s).s));
  }
  ci.index_length = pos_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
}

std::string McapWriter::summaryGroups(
    std::vector<std::pair<std::uint8_t, std::string>>& groups) const {
  std::string schemas, channels, chunk_indexes;
  for (const auto& r : schema_records_) schemas += r;
  for (const auto& r : channel_records_) channels += r;
  Bytes counts;
  for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
  const std::string statistics =
      record(kStatistics, Bytes()
                              .u64(message_count_)
                              .u16(static_cast<std::uint16_t>(schema_records_.size()))
                              .u32(static_cast<std::uint32_t>(channel_records_.size()))
                              .u32(0)  // attachments
                              .u32(0)  // metadata
                              .u32(static_cast<std::uint32_t>(chunks_.size()))
                              .u64(first_time_)
                              .u64(last_time_)
                              .str(counts.s)
                              .s);
  for (const ChunkIndex& c : chunks_) {
    Bytes offsets;
    for (const auto& [channel, off] : c.index_offsets) offsets.u16(channel).u64(off);
    chunk_indexes += record(kChunkIndex, Bytes()
                                             .u64(c.start_time)
                                             .u64(c.end_time)
                                             .u64(c.offset)
                                             .u64(c.length)
                                             .str(offsets.s)
                                             .u64(c.index_length)
                                             .str("")
                                             .u64(c.size)
                                             .u64(c.size)
                                             .s);
  }
  groups = {{kSchema, schemas},
            {kChannel, channels},
            {kStatistics, statistics},
            {kChunkIndex, chunk_indexes}};
  std::string all;
  for (const auto& g : groups) all += g.second;
  return all;
}

void McapWriter::finish() {
  if (finished_) return;
  flushChunk();
  put(record(kDataEnd, Bytes().u32(static_cast<std::uint32_t>(data_crc_)).s));
  in_data_section_ = false;
  std::vector<std::pair<std::uint8_t, std::string>> groups;
  const std::uint64_t summary_start = pos_;
  const std::string summary = summaryGroups(groups);
  Bytes offsets;
  std::uint64_t at = summary_start;
  for (const auto& [op, bytes] : groups) {
    if (bytes.empty()) continue;
    offsets.raw(record(kSummaryOffset, Bytes().u8(op).u64(at).u64(bytes.size()).s));
    at += bytes.size();
  }
  const std::uint64_t offset_start = summary_start + summary.size();
  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC.
  const std::string footer_head =
      Bytes().u8(kFooter).u64(20).u64(summary_start).u64(offset_start).s;
  unsigned long c = crc32(0L, Z_NULL, 0);
  c = crc(crc(crc(c, summary), offsets.s), footer_head);
  put(summary);
  put(offsets.s);
  put(footer_head);
  put(Bytes().u32(static_cast<std::uint32_t>(c)).s);
  put(kMagic);
  finished_ = true;
  out_.close();
  if (!out_) throw InputError(path_, "write error");
}

}  // namespace sitenav::io
