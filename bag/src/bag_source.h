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
/// The compression of a ROS 1 bag's first chunk ("none", "bz2", "lz4"; "none" without chunks),
/// from its records; "unknown" when they cannot be read.
std::string Ros1BagCompression(const std::string& path);

/// An MCAP file (ROS 2, CDR messages), or a rosbag2 folder (see OpenRosbag2Folder).
/// Throws slam2d::Error naming the file and byte offset when it is malformed.
std::unique_ptr<BagSource> OpenMcapBag(const std::string& path);
/// A rosbag2 SQLite database (.db3), or a rosbag2 folder (see OpenRosbag2Folder). Throws
/// slam2d::Error naming the file (and the message's row id) when it cannot be read.
std::unique_ptr<BagSource> OpenDb3Bag(const std::string& path);

/// One storage file of a bag: `file` is read, `path` is what path() tells.
std::unique_ptr<BagSource> OpenMcapFile(const std::string& path, const std::string& file);
std::unique_ptr<BagSource> OpenDb3File(const std::string& path, const std::string& file);

/// What a rosbag2 folder's metadata.yaml says about its storage.
struct Rosbag2Storage {
  std::string identifier;          ///< storage_identifier: "mcap" or "sqlite3"
  std::vector<std::string> files;  ///< relative_file_paths, resolved against the folder, in order
};

/// Reads `folder`/metadata.yaml. Throws Error naming it when it cannot be used (no storage
/// file, a file that does not exist, an unknown storage_identifier).
Rosbag2Storage ReadRosbag2Metadata(const std::string& folder);

/// A rosbag2 folder: its storage files (MCAP or SQLite, as storage_identifier says) read as
/// one bag, file after file, as `ros2 bag record` split them.
std::unique_ptr<BagSource> OpenRosbag2Folder(const std::string& folder);

/// `parts` read one after the other as one bag named `path` (a split bag's files).
std::unique_ptr<BagSource> JoinBagSources(std::string path,
                                          std::vector<std::unique_ptr<BagSource>> parts);

}  // namespace slam2d::bag
