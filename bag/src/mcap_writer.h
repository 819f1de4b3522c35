// SPDX-License-Identifier: MIT
// A small MCAP writer (https://mcap.dev/spec, major version 0), the mirror of mcap_reader.h:
// magic, Header, Schema and Channel records, Messages in chunks (none, lz4 frame or zstd;
// uncompressed CRC-32) each followed by its Message Index records, Data End with the data
// section's CRC-32, a summary (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets,
// the Footer with the summary's CRC-32, and the closing magic.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace slam2d::bag {

class McapWriter {
 public:
  /// Writes the magic and the Header to `out`. `compression` is "" (none), "lz4" or "zstd";
  /// a chunk is closed once its records reach `chunk_bytes`.
  McapWriter(std::ostream& out, std::string compression, std::string profile,
             std::size_t chunk_bytes = 1 << 20);

  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(const std::string& topic, std::uint16_t schema_id,
                           const std::string& message_encoding);
  /// Times in ns since the epoch.
  void AddMessage(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time,
                  std::string_view data);
  /// Closes the last chunk and writes the summary and the footer.
  void Finish();

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length = 0, compressed = 0, uncompressed = 0;
  };
  void Emit(std::uint8_t op, const std::string& body, bool data_section);
  void CloseChunk();
  std::string Compress(const std::string& records) const;

  std::ostream& out_;
  std::string compression_;
  std::size_t chunk_bytes_;
  std::uint64_t pos_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schemas_, channels_;  // their record bodies, for the summary
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::uint64_t messages_ = 0, start_time_ = 0, end_time_ = 0;
  // The open chunk: its records and, per channel, (log time, offset in the records).
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
};

}  // namespace slam2d::bag
