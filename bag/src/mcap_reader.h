// SPDX-License-Identifier: MIT
// A small MCAP record reader (https://mcap.dev/spec, major version 0): the data section's
// Schema, Channel and Message records, inside chunks too (none, lz4 or zstd, CRC-32 checked).
// Records are read in file order, one chunk in memory at a time; the summary is not needed.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace slam2d::bag {

struct McapRecord {
  enum class Kind { kSchema, kChannel, kMessage };
  Kind kind = Kind::kMessage;
  std::uint16_t id = 0;         ///< schema id, channel id, or the message's channel id
  std::uint16_t schema_id = 0;  ///< Channel
  std::string_view name;        ///< Schema name, Channel topic
  std::string_view encoding;    ///< Schema encoding, Channel message encoding
  std::uint64_t log_time = 0;   ///< Message, ns
  std::string_view data;        ///< Schema data, Message payload; valid until the next Next()
  std::uint64_t offset = 0;     ///< the record's byte offset in the file (in a chunk: the chunk's)
};

class McapReader {
 public:
  /// Opens `path` and checks the leading magic and the Header record. Throws Error naming the
  /// file and byte offset on anything malformed, here and in Next().
  explicit McapReader(const std::string& path);
  /// The next Schema, Channel or Message record; false after the data section.
  bool Next(McapRecord& record);
  const std::string& path() const { return path_; }

 private:
  bool NextTopLevel();
  void LoadChunk(std::uint64_t offset);
  bool ParseInner(McapRecord& record, std::uint8_t op, std::string_view body, std::uint64_t offset,
                  bool in_chunk);

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;  // offset of the next top-level record
  bool done_ = false;
  std::uint8_t op_ = 0;
  std::uint64_t record_offset_ = 0;
  std::vector<std::uint8_t> record_;  // the current top-level record's content
  std::vector<std::uint8_t> chunk_;   // the current chunk's decompressed records
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool in_chunk_ = false;
};

}  // namespace slam2d::bag
