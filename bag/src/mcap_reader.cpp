// SPDX-License-Identifier: MIT
#include "mcap_reader.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdio>
#include <cstring>

#include "byte_cursor.h"
#include "mcap_records.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

using mcap::kMagic;
using enum mcap::Op;
/// A chunk may claim at most this much decompressed data (bounded memory on bad input).
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;

std::string Hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

void DecompressLz4(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                   const ByteCursor& at) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) at.Fail("lz4: no context");
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  while (hint != 0 && in_pos < n && out_pos <= out.size()) {
    std::size_t in_size = n - in_pos, out_size = out.size() - out_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_size, src + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint)) {
      const std::string why = LZ4F_getErrorName(hint);
      LZ4F_freeDecompressionContext(ctx);
      at.Fail("lz4: " + why);
    }
    in_pos += in_size;
    out_pos += out_size;
    if (in_size == 0 && out_size == 0) break;  // no progress: output full or input short
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0 || out_pos != out.size()) {
    at.Fail("lz4 data gives " + std::to_string(out_pos) + " bytes" +
            (hint != 0 ? " and is cut short" : "") + ", the chunk says " +
            std::to_string(out.size()));
  }
}

void DecompressZstd(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                    const ByteCursor& at) {
  const std::size_t got = ZSTD_decompress(out.data(), out.size(), src, n);
  if (ZSTD_isError(got)) at.Fail(std::string("zstd: ") + ZSTD_getErrorName(got));
  if (got != out.size()) {
    at.Fail("zstd data gives " + std::to_string(got) + " bytes, the chunk says " +
            std::to_string(out.size()));
  }
}

}  // namespace

McapReader::McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw Error(path + ": cannot open");
  in_.seekg(0, std::ios::end);
  size_ = static_cast<std::uint64_t>(in_.tellg());
  in_.seekg(0);
  std::uint8_t magic[8] = {};
  in_.read(reinterpret_cast<char*>(magic), 8);
  if (!in_ || std::memcmp(magic, kMagic, 8) != 0) {
    throw Error(path + ": byte offset 0: not an MCAP file of major version 0 (or cut short)");
  }
  // A file that was cut short (a recording that did not finish) has no trailing magic.
  in_.seekg(static_cast<std::streamoff>(size_ >= 16 ? size_ - 8 : 0));
  in_.read(reinterpret_cast<char*>(magic), 8);
  if (size_ < 16 || !in_ || std::memcmp(magic, kMagic, 8) != 0) {
    throw Error(path + ": byte offset " + std::to_string(size_ >= 8 ? size_ - 8 : 0) +
                ": MCAP file does not end with the magic bytes: truncated (" +
                std::to_string(size_) + " bytes)");
  }
  pos_ = 8;
  if (!NextTopLevel() || op_ != kHeader) {
    throw Error(path + ": byte offset 8: MCAP file does not start with a Header record");
  }
}

bool McapReader::NextTopLevel() {
  if (pos_ + 9 > size_) {
    throw Error(path_ + ": byte offset " + std::to_string(pos_) + ": MCAP file ends (at " +
                std::to_string(size_) + " bytes) before its Footer record: truncated");
  }
  std::uint8_t head[9];
  in_.seekg(static_cast<std::streamoff>(pos_));
  in_.read(reinterpret_cast<char*>(head), 9);
  std::uint64_t len = 0;
  std::memcpy(&len, head + 1, 8);
  if (!in_ || len > size_ - pos_ - 9) {
    char op[8];
    std::snprintf(op, sizeof op, "0x%02x", head[0]);
    throw Error(path_ + ": byte offset " + std::to_string(pos_) + ": MCAP record " + op + " of " +
                std::to_string(len) + " bytes runs past the end of the file (" +
                std::to_string(size_) + " bytes): truncated");
  }
  op_ = head[0];
  record_offset_ = pos_;
  record_.resize(static_cast<std::size_t>(len));
  in_.read(reinterpret_cast<char*>(record_.data()), static_cast<std::streamsize>(len));
  if (!in_) throw Error(path_ + ": byte offset " + std::to_string(pos_ + 9) + ": read error");
  pos_ += 9 + len;
  return true;
}

void McapReader::LoadChunk(std::uint64_t offset) {
  ByteCursor c(record_.data(), record_.size(), path_, offset + 9, "Chunk record");
  c.Skip(16);  // message start and end times
  const auto uncompressed_size = c.Get<std::uint64_t>();
  const auto crc = c.Get<std::uint32_t>();
  const std::string compression(c.String());
  const auto n = c.Get<std::uint64_t>();
  if (n > c.remaining())
    c.Fail("records of " + std::to_string(n) + " bytes run past the record's end");
  if (uncompressed_size > kMaxChunkBytes || uncompressed_size > 1024 * n + 65536) {
    c.Fail("implausible uncompressed size " + std::to_string(uncompressed_size) + " for " +
           std::to_string(n) + " bytes of " + (compression.empty() ? "uncompressed" : compression) +
           " data");
  }
  chunk_.resize(static_cast<std::size_t>(uncompressed_size));
  if (compression.empty()) {
    if (n != uncompressed_size)
      c.Fail("uncompressed chunk of " + std::to_string(n) + " bytes says " +
             std::to_string(uncompressed_size));
    if (n != 0) std::memcpy(chunk_.data(), c.here(), static_cast<std::size_t>(n));
  } else if (compression == "zstd") {
    DecompressZstd(c.here(), static_cast<std::size_t>(n), chunk_, c);
  } else if (compression == "lz4") {
    DecompressLz4(c.here(), static_cast<std::size_t>(n), chunk_, c);
  } else {
    c.Fail("unknown compression '" + compression + "' (slam2d reads none, lz4 and zstd)");
  }
  if (crc != 0) {
    const auto computed =
        static_cast<std::uint32_t>(crc32(0L, chunk_.data(), static_cast<uInt>(chunk_.size())));
    if (computed != crc) {
      throw Error(path_ + ": byte offset " + std::to_string(offset) +
                  ": chunk CRC mismatch: stored " + Hex(crc) + ", computed " + Hex(computed) +
                  " over its " + std::to_string(chunk_.size()) + " decompressed bytes");
    }
  }
  chunk_pos_ = 0;
  chunk_offset_ = offset;
  in_chunk_ = true;
}

bool McapReader::ParseInner(McapRecord& r, std::uint8_t op, std::string_view body,
                            std::uint64_t offset, bool in_chunk) {
  const char* what = op == kSchema    ? "Schema record"
                     : op == kChannel ? "Channel record"
                                      : "Message record";
  // In a chunk, offsets name the chunk (the file has no byte of the record itself).
  ByteCursor c(reinterpret_cast<const std::uint8_t*>(body.data()), body.size(), path_,
               in_chunk ? offset : offset + 9, what);
  r.offset = offset;
  switch (op) {
    case kSchema:
      r.kind = McapRecord::Kind::kSchema;
      r.id = c.Get<std::uint16_t>();
      r.name = c.String();
      r.encoding = c.String();
      r.data = c.String();
      return r.id != 0;  // schema id 0 is reserved ("no schema")
    case kChannel:
      r.kind = McapRecord::Kind::kChannel;
      r.id = c.Get<std::uint16_t>();
      r.schema_id = c.Get<std::uint16_t>();
      r.name = c.String();
      r.encoding = c.String();
      c.Skip(c.Get<std::uint32_t>());  // metadata map
      return true;
    case kMessage:
      r.kind = McapRecord::Kind::kMessage;
      r.id = c.Get<std::uint16_t>();
      c.Skip(4);  // sequence
      r.log_time = c.Get<std::uint64_t>();
      c.Skip(8);  // publish time
      r.data = std::string_view(reinterpret_cast<const char*>(c.here()), c.remaining());
      return true;
    default:
      return false;
  }
}

bool McapReader::Next(McapRecord& r) {
  for (;;) {
    if (in_chunk_) {
      if (chunk_pos_ < chunk_.size()) {
        ByteCursor c(chunk_.data() + chunk_pos_, chunk_.size() - chunk_pos_, path_, chunk_offset_,
                     "record in chunk");
        const auto op = c.Get<std::uint8_t>();
        const auto len = c.Get<std::uint64_t>();
        if (len > c.remaining()) {
          c.Fail("record of " + std::to_string(len) + " bytes at byte " +
                 std::to_string(chunk_pos_) + " of the decompressed chunk runs past its end");
        }
        const std::string_view body(reinterpret_cast<const char*>(c.here()),
                                    static_cast<std::size_t>(len));
        chunk_pos_ += 9 + static_cast<std::size_t>(len);
        if (ParseInner(r, op, body, chunk_offset_, true)) return true;
        continue;
      }
      in_chunk_ = false;
    }
    if (done_) return false;
    NextTopLevel();
    switch (op_) {
      case kChunk:
        LoadChunk(record_offset_);
        break;
      case kSchema:
      case kChannel:
      case kMessage:
        if (ParseInner(
                r, op_,
                std::string_view(reinterpret_cast<const char*>(record_.data()), record_.size()),
                record_offset_, false)) {
          return true;
        }
        break;
      case kDataEnd:
      case kFooter:
        done_ = true;  // the summary repeats what the data section said
        return false;
      default:
        break;  // indexes, attachments, metadata, statistics
    }
  }
}

}  // namespace slam2d::bag
