// SPDX-License-Identifier: MIT
// Private: the MCAP format's magic and record opcodes (mcap.dev/spec), shared by the reader
// and the writer.
#pragma once

#include <cstdint>

namespace slam2d::bag::mcap {

/// The 8 bytes that open and close every MCAP file.
inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Record opcodes (the ones slam2d writes or reads).
enum Op : std::uint8_t {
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

}  // namespace slam2d::bag::mcap
