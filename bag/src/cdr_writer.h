// SPDX-License-Identifier: MIT
// Encoders for the three ROS 2 messages slam2d writes, the mirror of cdr.h's decoders: plain
// CDR (XCDR1), little-endian, as rosbag2 stores it: the 4-byte encapsulation header
// {0, 1, 0, 0}, each primitive aligned to its size counted from the byte after that header,
// strings as a uint32 length (with the terminating NUL) and the bytes, sequences as a uint32
// count and the elements, fixed arrays (covariance) as the bare elements.
#pragma once

#include <string>
#include <vector>

#include "bag_messages.h"

namespace slam2d::bag {

/// sensor_msgs/msg/LaserScan (no intensities).
std::string EncodeLaserScan(const ScanMessage& scan);
/// nav_msgs/msg/Odometry: the pose; zero covariance and twist.
std::string EncodeOdometry(const OdometryMessage& odom);
/// tf2_msgs/msg/TFMessage.
std::string EncodeTfMessage(const std::vector<TransformMessage>& transforms);

}  // namespace slam2d::bag
