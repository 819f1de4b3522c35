// SPDX-License-Identifier: MIT
// Decoders for the three ROS 2 messages slam2d reads, from CDR as rosbag2 stores them
// (OMG DDS-XTypes 1.3, section 7.4: XCDR1 "plain CDR", little- or big-endian; plain XCDR2 too).
// A payload starts with a 4-byte encapsulation header; each primitive is aligned to its size
// (XCDR2: at most 4) counted from the byte after that header; strings are a uint32 length
// (with the terminating NUL) and the bytes; sequences a uint32 count and the elements.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bag_messages.h"

namespace slam2d::bag {

/// Where a payload came from, for errors: "FILE: byte offset N: TOPIC message: ..." (a .db3
/// file's messages are told by their row: "FILE: row id N: ...").
struct CdrSource {
  const std::string& file;
  std::uint64_t offset = 0;
  const std::string& topic;
  const char* unit = "byte offset";
};

/// "sensor_msgs/msg/LaserScan" -> "sensor_msgs/LaserScan", the type names BagSource uses.
inline std::string ShortRos2Type(std::string_view ros2) {
  std::string t(ros2);
  if (const auto p = t.find("/msg/"); p != std::string::npos) t.erase(p, 4);
  return t;
}

/// Each decoder throws Error naming the source when the payload is malformed or short.
ScanMessage DecodeLaserScan(std::string_view payload, const CdrSource& source);
OdometryMessage DecodeOdometry(std::string_view payload, const CdrSource& source);
/// Appends the transforms of a tf2_msgs/msg/TFMessage to `out`.
void DecodeTfMessage(std::string_view payload, const CdrSource& source, bool is_static,
                     std::vector<TransformMessage>& out);

}  // namespace slam2d::bag
