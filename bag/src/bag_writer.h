// SPDX-License-Identifier: MIT
// What the converter hands a bag writer: the three ROS messages of a laser log, each with its
// record (receive) time. One implementation per container format. Plain C++17 (see
// bag_messages.h): the ROS 1 writer is compiled as C++17.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bag_messages.h"

namespace slam2d::bag {

/// The topics a converted log uses (as the test fixtures' writers do).
inline constexpr const char* kScanTopic = "/scan";
inline constexpr const char* kOdomTopic = "/odom";
inline constexpr const char* kTfTopic = "/tf";
inline constexpr const char* kTfStaticTopic = "/tf_static";

class BagWriter {
 public:
  virtual ~BagWriter() = default;
  virtual void WriteScan(const ScanMessage& scan, RosTime record) = 0;
  virtual void WriteOdometry(const OdometryMessage& odom, RosTime record) = 0;
  /// A tf2_msgs/TFMessage on /tf, or /tf_static when `is_static`.
  virtual void WriteTf(const std::vector<TransformMessage>& transforms, bool is_static,
                       RosTime record) = 0;
  /// Writes the index and closes the file. Throws slam2d::Error when it cannot.
  virtual void Close() = 0;
};

/// A ROS 1 bag written with rosbag_storage into `file`; `compression` is none, bz2 or lz4.
/// Errors throw slam2d::Error naming `name` (the output the user asked for).
std::unique_ptr<BagWriter> CreateRos1BagWriter(const std::string& file, const std::string& name,
                                               const std::string& compression);

/// An MCAP file (profile ros2, CDR messages, ros2msg schemas); `compression` is none, lz4 or
/// zstd.
std::unique_ptr<BagWriter> CreateMcapBagWriter(const std::string& file, const std::string& name,
                                               const std::string& compression);

}  // namespace slam2d::bag
