// SPDX-License-Identifier: MIT
// Which topics and frames of a ROS bag make the scan stream: the log reader's options, kept in
// the pipeline's config (section input) so that a config file can name them.
#pragma once

#include <string>

namespace slam2d {

/// Empty = pick automatically: the only sensor_msgs/LaserScan topic; the only nav_msgs/Odometry
/// topic (none: odometry from tf); the odometry's frames (frame_id and child_frame_id), else the
/// lowest moving tf edge above the laser's frame.
struct BagReadOptions {
  std::string scan_topic;
  std::string odom_topic;
  std::string odom_frame;  ///< the odometry's fixed frame, e.g. "odom"
  std::string base_frame;  ///< the robot's frame, e.g. "base_link"
};

}  // namespace slam2d
