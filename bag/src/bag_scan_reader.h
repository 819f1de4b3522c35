// SPDX-License-Identifier: MIT
// Turns a bag's messages into slam2d's scan stream: each sensor_msgs/LaserScan placed by the
// odometry at its stamp (odom -> base, interpolated) and by its laser's extrinsic
// (base -> laser, the sensor offset).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bag_source.h"
#include "slam2d/bag/bag_read_options.h"
#include "slam2d/core/laser_scan.h"
#include "tf_tree.h"

namespace slam2d::bag {

/// The topics and frames a reader picked.
struct BagSelection {
  std::string scan_topic, odom_topic, odom_frame, base_frame;
  /// False when the bag has no odometry topic and no moving tf above the laser: the scans
  /// come without odometry (LaserScan::has_odometry), placed on base_frame, the root of the
  /// laser's tf chain.
  bool has_odometry = true;
};

/// Picks the scan and odometry topics (see BagReadOptions); throws Error naming the bag when
/// a choice is ambiguous, a named topic is absent or has the wrong type.
BagSelection SelectTopics(const BagSource& source, const BagReadOptions& options);

class BagScanReader {
 public:
  BagScanReader(std::unique_ptr<BagSource> source, const BagReadOptions& options);
  /// The next scan with odometry and extrinsic; nullopt at the end. Scans that cannot be placed
  /// (no tf to the odometry frame at their stamp) or whose beam count does not match their
  /// angles are skipped and counted.
  std::optional<LaserScan> Next();

  const BagSelection& selection() const { return selection_; }
  std::size_t scanMessages() const { return scan_messages_; }
  /// Messages on the scan topic, as the bag's index tells.
  std::size_t topicMessages() const;
  std::size_t skippedNoPose() const { return skipped_no_pose_; }
  std::size_t skippedBadSize() const { return skipped_bad_size_; }
  /// The first few skipped scans, "FILE: TOPIC scan at T s: why".
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void ResolveFrames(const ScanMessage& first);
  void Warn(const ScanMessage& scan, const std::string& why);

  std::unique_ptr<BagSource> source_;
  BagSelection selection_;
  TfTree tf_;
  bool pending_ = false;  // message_ holds a scan read ahead
  std::size_t scan_messages_ = 0, skipped_no_pose_ = 0, skipped_bad_size_ = 0;
  std::vector<std::string> warnings_;
  ScanMessage message_;
};

}  // namespace slam2d::bag
