// SPDX-License-Identifier: MIT
// ROS 1 bags written with Debian's rosbag_storage (the real library), chunks uncompressed, bz2
// or lz4. Compiled as C++17, as the reader is (ROS 1's generated message headers).
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <limits>

#include "bag_writer.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

ros::Time ToRos(RosTime t, const std::string& path) {
  if (t.sec < 0 || t.sec > std::numeric_limits<std::uint32_t>::max() || t.nsec >= 1000000000u) {
    throw Error(path + ": time " + std::to_string(t.sec) + "." + std::to_string(t.nsec) +
                " s cannot be stored in a ROS 1 bag (ros::Time is unsigned 32-bit seconds)");
  }
  return ros::Time(static_cast<std::uint32_t>(t.sec), t.nsec);
}

void SetPose(const Transform3& t, geometry_msgs::Point& p, geometry_msgs::Quaternion& q) {
  p.x = t.x;
  p.y = t.y;
  p.z = t.z;
  q.x = t.qx;
  q.y = t.qy;
  q.z = t.qz;
  q.w = t.qw;
}

rosbag::CompressionType Compression(const std::string& name, const std::string& path) {
  if (name == "none" || name.empty()) return rosbag::compression::Uncompressed;
  if (name == "bz2") return rosbag::compression::BZ2;
  if (name == "lz4") return rosbag::compression::LZ4;
  throw Error(path + ": unknown compression '" + name + "' for a ROS 1 bag (none, bz2 or lz4)");
}

class Ros1BagWriter final : public BagWriter {
 public:
  Ros1BagWriter(const std::string& file, const std::string& name, const std::string& compression)
      : path_(name) {
    const rosbag::CompressionType c = Compression(compression, name);
    Guard([&] {
      bag_.open(file, rosbag::bagmode::Write);
      bag_.setCompression(c);
    });
  }

  void WriteScan(const ScanMessage& s, RosTime record) override {
    sensor_msgs::LaserScan m;
    m.header.stamp = ToRos(s.stamp, path_);
    m.header.frame_id = s.frame_id;
    m.angle_min = s.angle_min;
    m.angle_max = s.angle_max;
    m.angle_increment = s.angle_increment;
    m.time_increment = s.time_increment;
    m.scan_time = s.scan_time;
    m.range_min = s.range_min;
    m.range_max = s.range_max;
    m.ranges = s.ranges;
    Guard([&] { bag_.write(kScanTopic, ToRos(record, path_), m); });
  }

  void WriteOdometry(const OdometryMessage& o, RosTime record) override {
    nav_msgs::Odometry m;
    m.header.stamp = ToRos(o.stamp, path_);
    m.header.frame_id = o.frame_id;
    m.child_frame_id = o.child_frame_id;
    SetPose(o.pose, m.pose.pose.position, m.pose.pose.orientation);
    Guard([&] { bag_.write(kOdomTopic, ToRos(record, path_), m); });
  }

  void WriteTf(const std::vector<TransformMessage>& transforms, bool is_static,
               RosTime record) override {
    tf2_msgs::TFMessage m;
    for (const TransformMessage& t : transforms) {
      geometry_msgs::TransformStamped s;
      s.header.stamp = ToRos(t.stamp, path_);
      s.header.frame_id = t.parent;
      s.child_frame_id = t.child;
      s.transform.translation.x = t.transform.x;
      s.transform.translation.y = t.transform.y;
      s.transform.translation.z = t.transform.z;
      s.transform.rotation.x = t.transform.qx;
      s.transform.rotation.y = t.transform.qy;
      s.transform.rotation.z = t.transform.qz;
      s.transform.rotation.w = t.transform.qw;
      m.transforms.push_back(s);
    }
    Guard([&] { bag_.write(is_static ? kTfStaticTopic : kTfTopic, ToRos(record, path_), m); });
  }

  void Close() override {
    Guard([&] { bag_.close(); });
  }

 private:
  /// The library's errors become slam2d::Error naming the file.
  template <typename Body>
  void Guard(Body&& body) {
    try {
      body();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(path_ + ": cannot write the ROS 1 bag: " + e.what());
    }
  }

  std::string path_;
  rosbag::Bag bag_;
};

}  // namespace

std::unique_ptr<BagWriter> CreateRos1BagWriter(const std::string& file, const std::string& name,
                                               const std::string& compression) {
  return std::make_unique<Ros1BagWriter>(file, name, compression);
}

}  // namespace slam2d::bag
