#pragma once
/// \file A writer of MCAP files (https://mcap.dev/spec, major version 0), written from the
/// specification: the leading magic and Header; Schema and Channel records; Messages in
/// uncompressed Chunks of about `chunk_bytes`, each followed by one Message Index record per
/// channel (so a reader can seek); Data End with the data section's CRC; a Summary section
/// (Schemas, Channels, Statistics, Chunk Indexes) with one Summary Offset record per group; the
/// Footer with the summary's CRC, and the trailing magic. CRCs are zlib's crc32 (CRC-32/ISO-HDLC,
/// as the specification asks). Messages should be written in log-time order.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sitenav::io {

class McapWriter {
 public:
  /// Creates `path` and writes the magic and the Header (`profile`, library "sitenav").
  /// \throws InputError naming `path` when it cannot be written.
  explicit McapWriter(const std::string& path, const std::string& profile = "",
                      std::size_t chunk_bytes = std::size_t{1} << 20);
  ~McapWriter();  // an unfinished file is left as it is (a reader reports it truncated)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A Schema record (ids from 1). `encoding` e.g. "jsonschema", `data` the schema text.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// A Channel record on `schema` (ids from 0), `message_encoding` e.g. "json".
  std::uint16_t addChannel(std::uint16_t schema, const std::string& topic,
                           const std::string& message_encoding);
  /// One Message: log and publish time `log_time_ns` [ns], the next sequence number of the
  /// channel. \throws std::invalid_argument for an unknown channel.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data);
  /// The last chunk, Data End, the summary, the footer and the magic; closes the file.
  /// \throws InputError naming the file on a write error.
  void finish();

  std::uint64_t messageCount() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void put(std::string_view bytes);  // to the file, counted and (data section) in the CRC
  void flushChunk();
  std::string summaryGroups(std::vector<std::pair<std::uint8_t, std::string>>& groups) const;

  std::string path_;
  std::ofstream out_;
  std::size_t chunk_bytes_;
  std::uint64_t pos_ = 0;        // bytes written
  unsigned long data_crc_ = 0;   // zlib's running CRC of the data section
  bool in_data_section_ = true;  // put() feeds data_crc_
  bool finished_ = false;
  std::vector<std::string> schema_records_, channel_records_;  // for the summary
  // The open chunk: its records, time span and per-channel (log time, offset) index entries.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::vector<std::uint32_t> sequence_;  // per channel
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace sitenav::io
