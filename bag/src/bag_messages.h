// SPDX-License-Identifier: MIT
// The few ROS messages slam2d reads, as plain structs that every bag reader fills (ROS 1 through
// rosbag_storage, ROS 2 through the CDR decoder). Plain C++17: the ROS 1 reader is compiled as
// C++17 because ROS 1's generated message headers do not compile as C++20.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace slam2d::bag {

/// A ROS time (builtin_interfaces/Time, ros::Time).
struct RosTime {
  std::int64_t sec = 0;
  std::uint32_t nsec = 0;
};

/// Seconds since the epoch. A stamp at a whole microsecond converts to the double nearest to
/// its decimal microseconds (the value strtod gives for "SEC.UUUUUU"), so a log converted from
/// a text format keeps its timestamps exactly.
double ToSeconds(RosTime t);

/// geometry_msgs/Transform or geometry_msgs/Pose: translation (m) and unit quaternion.
struct Transform3 {
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};

/// sensor_msgs/LaserScan.
struct ScanMessage {
  RosTime stamp;
  std::string frame_id;
  float angle_min = 0.0f, angle_max = 0.0f, angle_increment = 0.0f;
  float time_increment = 0.0f, scan_time = 0.0f;
  float range_min = 0.0f, range_max = 0.0f;
  std::vector<float> ranges;
};

/// One geometry_msgs/TransformStamped of a tf2_msgs/TFMessage: T_parent_child.
struct TransformMessage {
  RosTime stamp;
  std::string parent;  ///< header.frame_id
  std::string child;   ///< child_frame_id
  Transform3 transform;
  bool is_static = false;  ///< from /tf_static
};

/// nav_msgs/Odometry (the pose part): T_frame_child.
struct OdometryMessage {
  RosTime stamp;
  std::string frame_id;
  std::string child_frame_id;
  Transform3 pose;
};

/// One topic of a bag, as its index or summary tells.
struct TopicInfo {
  std::string topic;
  std::string type;  ///< "sensor_msgs/LaserScan" (ROS 2's "sensor_msgs/msg/LaserScan" is shortened)
  std::size_t count = 0;
  double first_s = 0.0, last_s = 0.0;  ///< record (receive) times
};

inline constexpr const char* kLaserScanType = "sensor_msgs/LaserScan";
inline constexpr const char* kOdometryType = "nav_msgs/Odometry";
inline constexpr const char* kTfType = "tf2_msgs/TFMessage";

}  // namespace slam2d::bag
