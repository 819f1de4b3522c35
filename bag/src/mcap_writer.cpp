// SPDX-License-Identifier: MIT
#include "mcap_writer.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <bit>
#include <cstring>

#include "mcap_records.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

static_assert(std::endian::native == std::endian::little, "MCAP is little-endian");

using mcap::kMagic;
using enum mcap::Op;

template <typename T>
void Put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}
void PutString(std::string& s, std::string_view v) {
  Put(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
std::string Record(std::uint8_t op, const std::string& body) {
  std::string r(1, static_cast<char>(op));
  Put(r, static_cast<std::uint64_t>(body.size()));
  return r + body;
}
std::uint32_t Crc(std::uint32_t crc, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(std::ostream& out, std::string compression, std::string profile,
                       std::size_t chunk_bytes)
    : out_(out), compression_(std::move(compression)), chunk_bytes_(chunk_bytes) {
  if (compression_ != "" && compression_ != "lz4" && compression_ != "zstd")
    throw Error("unknown MCAP compression '" + compression_ + "' (none, lz4 or zstd)");
  out_.write(kMagic, 8);
  pos_ = 8;
  data_crc_ = Crc(0, std::string_view(kMagic, 8));
  std::string header;
  PutString(header, profile);
  PutString(header, "slam2d");
  Emit(kHeader, header, true);
}

void McapWriter::Emit(std::uint8_t op, const std::string& body, bool data_section) {
  const std::string r = Record(op, body);
  out_.write(r.data(), static_cast<std::streamsize>(r.size()));
  pos_ += r.size();
  if (data_section) data_crc_ = Crc(data_crc_, r);
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  std::string b;
  Put(b, id);
  PutString(b, name);
  PutString(b, encoding);
  PutString(b, data);
  CloseChunk();
  Emit(kSchema, b, true);
  schemas_.push_back(b);
  return id;
}

std::uint16_t McapWriter::AddChannel(const std::string& topic, std::uint16_t schema_id,
                                     const std::string& message_encoding) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  std::string b;
  Put(b, id);
  Put(b, schema_id);
  PutString(b, topic);
  PutString(b, message_encoding);
  Put(b, std::uint32_t{0});  // metadata: an empty map
  CloseChunk();
  Emit(kChannel, b, true);
  channels_.push_back(b);
  counts_[id] = 0;
  return id;
}

void McapWriter::AddMessage(std::uint16_t channel, std::uint64_t log_time,
                            std::uint64_t publish_time, std::string_view data) {
  std::string b;
  Put(b, channel);
  Put(b, ++sequence_[channel]);
  Put(b, log_time);
  Put(b, publish_time);
  b.append(data);
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  chunk_ += Record(kMessage, b);
  if (messages_ == 0) start_time_ = end_time_ = log_time;
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++messages_;
  ++counts_[channel];
  if (chunk_.size() >= chunk_bytes_) CloseChunk();
}

std::string McapWriter::Compress(const std::string& records) const {
  if (compression_.empty()) return records;
  std::string out;
  if (compression_ == "zstd") {
    out.resize(ZSTD_compressBound(records.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), 3);
    if (ZSTD_isError(n)) throw Error(std::string("MCAP: zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = records.size();
  out.resize(LZ4F_compressFrameBound(records.size(), &prefs));
  const std::size_t n =
      LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), &prefs);
  if (LZ4F_isError(n)) throw Error(std::string("MCAP: lz4: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

void McapWriter::CloseChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = pos_;
  ci.uncompressed = chunk_.size();
  const std::string data = Compress(chunk_);
  ci.compressed = data.size();
  std::string b;
  Put(b, chunk_start_);
  Put(b, chunk_end_);
  Put(b, static_cast<std::uint64_t>(chunk_.size()));
  Put(b, Crc(0, chunk_));
  PutString(b, compression_);
  Put(b, static_cast<std::uint64_t>(data.size()));
  b += data;
  Emit(kChunk, b, true);
  ci.length = pos_ - ci.offset;
  const std::uint64_t index_start = pos_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    Put(m, channel);
    Put(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      Put(m, time);
      Put(m, offset);
    }
    ci.index_offsets[channel] = pos_;
    Emit(kMessageIndex, m, true);
  }
  ci.index_length = pos_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::Finish() {
  CloseChunk();
  std::string end;
  Put(end, data_crc_);
  Emit(kDataEnd, end, false);
  const std::uint64_t summary_start = pos_;
  std::string summary;  // everything from summary_start on, for its CRC
  std::vector<std::string> offsets;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& bodies) {
    if (bodies.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const std::string& b : bodies) summary += Record(op, b);
    std::string o;
    Put(o, op);
    Put(o, start);
    Put(o, summary_start + summary.size() - start);
    offsets.push_back(o);
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  std::string stats;
  Put(stats, messages_);
  Put(stats, static_cast<std::uint16_t>(schemas_.size()));
  Put(stats, static_cast<std::uint32_t>(channels_.size()));
  Put(stats, std::uint32_t{0});  // attachments
  Put(stats, std::uint32_t{0});  // metadata
  Put(stats, static_cast<std::uint32_t>(chunks_.size()));
  Put(stats, start_time_);
  Put(stats, end_time_);
  Put(stats, static_cast<std::uint32_t>(counts_.size() * 10));
  for (const auto& [channel, n] : counts_) {
    Put(stats, channel);
    Put(stats, n);
  }
  group(kStatistics, {stats});
  std::vector<std::string> indexes;
  for (const ChunkIndex& c : chunks_) {
    std::string b;
    for (std::uint64_t v : {c.start_time, c.end_time, c.offset, c.length}) Put(b, v);
    Put(b, static_cast<std::uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [channel, offset] : c.index_offsets) {
      Put(b, channel);
      Put(b, offset);
    }
    Put(b, c.index_length);
    PutString(b, compression_);
    Put(b, c.compressed);
    Put(b, c.uncompressed);
    indexes.push_back(b);
  }
  group(kChunkIndex, indexes);
  const std::uint64_t offsets_start = summary_start + summary.size();
  for (const std::string& o : offsets) summary += Record(kSummaryOffset, o);
  std::string footer(1, static_cast<char>(kFooter));
  Put(footer, std::uint64_t{8 + 8 + 4});
  Put(footer, summary_start);
  Put(footer, offsets_start);
  Put(footer, Crc(Crc(0, summary), footer));
  summary += footer;
  out_.write(summary.data(), static_cast<std::streamsize>(summary.size()));
  out_.write(kMagic, 8);
  pos_ += summary.size() + 8;
}

}  // namespace slam2d::bag
