// SPDX-License-Identifier: MIT
// What a bag reader gives the scan assembler: the topics, the pose messages (tf and odometry)
// and a stream of scans. One implementation per container format. Plain C++17 (see
// bag_messages.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bag_messages.h"

namespace slam2d::bag {

class BagSource {
 public:
  virtual ~BagSource() = default;
  /// The bag's file (or folder), for messages.
  virtual const std::string& path() const = 0;
  /// Every topic with its type, message count and record-time span.
  virtual const std::vector<TopicInfo>& topics() const = 0;
  /// Reads every tf2_msgs/TFMessage on /tf and /tf_static into `tf`, and every
  /// nav_msgs/Odometry on `odom_topic` (none when empty) into `odom`, in the bag's order.
  virtual void ReadPoses(const std::string& odom_topic, std::vector<TransformMessage>& tf,
                         std::vector<OdometryMessage>& odom) = 0;
  /// Starts (or restarts) the stream of `topic`'s sensor_msgs/LaserScan messages.
  virtual void StartScans(const std::string& topic) = 0;
  /// The next scan of the stream in record-time order; false at its end.
  virtual bool NextScan(ScanMessage& scan) = 0;
};

/// A ROS 1 bag (format 2.0), read with rosbag_storage. Throws slam2d::Error naming the file
/// (and the byte offset, where the bag's header tells one) when it cannot be read.
std::unique_ptr<BagSource> OpenRos1Bag(const std::string& path);

/// An MCAP file (ROS 2, CDR messages), or a rosbag2 folder whose storage is one MCAP file.
/// Throws slam2d::Error naming the file and byte offset when it is malformed.
std::unique_ptr<BagSource> OpenMcapBag(const std::string& path);

/// The storage file a rosbag2 folder's metadata.yaml names (one file; split bags are not
/// read). Throws Error naming metadata.yaml when it cannot be used.
std::string Rosbag2StorageFile(const std::string& folder);

}  // namespace slam2d::bag
