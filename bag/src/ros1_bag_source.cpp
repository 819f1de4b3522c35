// SPDX-License-Identifier: MIT
// ROS 1 bags through Debian's rosbag_storage (the real library: uncompressed, bz2 and lz4
// chunks). Compiled as C++17: ROS 1's generated message headers use std::allocator<void>::rebind.
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include "bag_source.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

RosTime FromRos(const ros::Time& t) { return {static_cast<std::int64_t>(t.sec), t.nsec}; }

double RecordSeconds(const ros::Time& t) { return ToSeconds(FromRos(t)); }

Transform3 FromRos(const geometry_msgs::Vector3& p, const geometry_msgs::Quaternion& q) {
  return {p.x, p.y, p.z, q.x, q.y, q.z, q.w};
}

Transform3 FromRos(const geometry_msgs::Point& p, const geometry_msgs::Quaternion& q) {
  return {p.x, p.y, p.z, q.x, q.y, q.z, q.w};
}

std::uint64_t FileSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  return in ? static_cast<std::uint64_t>(in.tellg()) : 0;
}

/// The fields of the record at the stream's position ("op", "compression", "index_pos", ...,
/// values as raw bytes), skipping its data; empty when it cannot be read.
std::map<std::string, std::string> NextRecordHeader(std::ifstream& in) {
  std::uint32_t header_len = 0;
  if (!in.read(reinterpret_cast<char*>(&header_len), 4) || header_len > (1u << 20)) return {};
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len)) return {};
  std::map<std::string, std::string> fields;
  for (std::size_t p = 0; p + 4 <= header.size();) {
    std::uint32_t len = 0;
    std::memcpy(&len, header.data() + p, 4);
    p += 4;
    if (len > header.size() - p) return {};
    const std::string field = header.substr(p, len);
    p += len;
    const std::size_t eq = field.find('=');
    if (eq != std::string::npos) fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  std::uint32_t data_len = 0;
  if (!in.read(reinterpret_cast<char*>(&data_len), 4)) return {};
  in.seekg(data_len, std::ios::cur);
  return fields;
}

/// The stream after "#ROSBAG V2.0\n", or a failed stream.
std::ifstream AfterMagic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[13];
  if (!in.read(magic, 13) || std::memcmp(magic, "#ROSBAG V2.0\n", 13) != 0)
    in.setstate(std::ios::failbit);
  return in;
}

/// The index position the bag header record (right after "#ROSBAG V2.0\n") announces, if it
/// can be read: a truncated or unfinished bag is then reported with offsets.
std::optional<std::uint64_t> IndexPosition(const std::string& path) {
  std::ifstream in = AfterMagic(path);
  if (!in) return std::nullopt;
  const std::map<std::string, std::string> header = NextRecordHeader(in);
  const auto it = header.find("index_pos");
  if (it == header.end() || it->second.size() != 8) return std::nullopt;
  std::uint64_t pos = 0;
  std::memcpy(&pos, it->second.data(), 8);
  return pos;
}

std::string DescribeOpenFailure(const std::string& path, const std::string& what) {
  const std::string size = std::to_string(FileSize(path));
  const std::optional<std::uint64_t> index = IndexPosition(path);
  if (!index) {
    return path + ": byte offset 13: ROS 1 bag header record unreadable (file has " + size +
           " bytes): " + what;
  }
  const std::string at = std::to_string(*index);
  if (*index == 0) {
    return path + ": byte offset 0: ROS 1 bag has no index (recording did not finish; " +
           "`rosbag reindex` rebuilds it): " + what;
  }
  if (*index >= FileSize(path)) {
    return path + ": byte offset " + size +
           ": ROS 1 bag is truncated: its index should start at byte " + at + " but the file has " +
           size + " bytes: " + what;
  }
  return path + ": byte offset " + at + ": ROS 1 bag index (from byte " + at + " of " + size +
         ") unreadable, truncated or corrupt: " + what;
}

class Ros1BagSource final : public BagSource {
 public:
  explicit Ros1BagSource(const std::string& path) : path_(path) {
    try {
      bag_.open(path, rosbag::bagmode::Read);
      rosbag::View all(bag_);
      std::map<std::string, TopicInfo> by_topic;
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        TopicInfo& t = by_topic[c->topic];
        t.topic = c->topic;
        t.type = c->datatype;
      }
      for (auto& [name, info] : by_topic) {
        rosbag::View v(bag_, rosbag::TopicQuery(name));
        info.count = v.size();
        if (info.count != 0) {
          info.first_s = RecordSeconds(v.getBeginTime());
          info.last_s = RecordSeconds(v.getEndTime());
        }
        topics_.push_back(info);
      }
    } catch (const std::exception& e) {
      throw Error(DescribeOpenFailure(path, e.what()));
    }
  }

  const std::string& path() const override { return path_; }
  const std::vector<TopicInfo>& topics() const override { return topics_; }

  void ReadPoses(const std::string& odom_topic, std::vector<TransformMessage>& tf,
                 std::vector<OdometryMessage>& odom) override {
    std::vector<std::string> names;
    for (const TopicInfo& t : topics_) {
      if ((t.topic == "/tf" || t.topic == "/tf_static") && t.type == kTfType)
        names.push_back(t.topic);
    }
    if (!odom_topic.empty()) names.push_back(odom_topic);
    if (names.empty()) return;
    rosbag::View view(bag_, rosbag::TopicQuery(names));
    for (const rosbag::MessageInstance& m : view) {
      Guard(m, [&] {
        if (m.getTopic() == odom_topic) {
          odom.push_back(ToOdometry(*Instantiate<nav_msgs::Odometry>(m)));
          return;
        }
        const bool is_static = m.getTopic() == "/tf_static";
        const boost::shared_ptr<tf2_msgs::TFMessage> msg = Instantiate<tf2_msgs::TFMessage>(m);
        for (const geometry_msgs::TransformStamped& t : msg->transforms) {
          tf.push_back({FromRos(t.header.stamp), t.header.frame_id, t.child_frame_id,
                        FromRos(t.transform.translation, t.transform.rotation), is_static});
        }
      });
    }
  }

  void StartScans(const std::string& topic) override {
    scan_view_.emplace(bag_, rosbag::TopicQuery(topic));
    scan_it_ = scan_view_->begin();
  }

  bool NextScan(ScanMessage& out) override {
    if (!scan_view_ || scan_it_ == scan_view_->end()) return false;
    const rosbag::MessageInstance& m = *scan_it_;
    Guard(m, [&] {
      const auto s = Instantiate<sensor_msgs::LaserScan>(m);
      out.stamp = FromRos(s->header.stamp);
      out.frame_id = s->header.frame_id;
      out.angle_min = s->angle_min;
      out.angle_max = s->angle_max;
      out.angle_increment = s->angle_increment;
      out.time_increment = s->time_increment;
      out.scan_time = s->scan_time;
      out.range_min = s->range_min;
      out.range_max = s->range_max;
      out.ranges = std::move(s->ranges);
    });
    const double recorded = RecordSeconds(m.getTime());
    try {
      ++scan_it_;  // may read and decompress the next chunk
    } catch (const std::exception& e) {
      throw Error(path_ + ": the chunk after the message recorded at " + std::to_string(recorded) +
                  " s cannot be read: " + e.what());
    }
    return true;
  }

 private:
  template <typename T>
  boost::shared_ptr<T> Instantiate(const rosbag::MessageInstance& m) {
    boost::shared_ptr<T> msg = m.instantiate<T>();
    if (!msg) {
      throw Error(path_ + ": topic " + m.getTopic() + " holds " + m.getDataType() + ", not " +
                  ros::message_traits::DataType<T>::value());
    }
    return msg;
  }

  /// Runs `body` on one message; the library's errors become slam2d::Error naming the message.
  template <typename Body>
  void Guard(const rosbag::MessageInstance& m, Body&& body) {
    try {
      body();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(path_ + ": message on " + m.getTopic() + " recorded at " +
                  std::to_string(RecordSeconds(m.getTime())) + " s cannot be read: " + e.what());
    }
  }

  static OdometryMessage ToOdometry(const nav_msgs::Odometry& o) {
    return {FromRos(o.header.stamp), o.header.frame_id, o.child_frame_id,
            FromRos(o.pose.pose.position, o.pose.pose.orientation)};
  }

  std::string path_;
  rosbag::Bag bag_;
  std::vector<TopicInfo> topics_;
  std::optional<rosbag::View> scan_view_;
  rosbag::View::iterator scan_it_;
};

}  // namespace

std::string Ros1BagCompression(const std::string& path) {
  std::ifstream in = AfterMagic(path);
  if (!in) return "unknown";
  // The bag header record (op 0x03), then the chunks (op 0x05), then the index records.
  for (;;) {
    const std::map<std::string, std::string> record = NextRecordHeader(in);
    const auto op = record.find("op");
    if (op == record.end() || op->second.size() != 1) return record.empty() ? "none" : "unknown";
    if (op->second[0] == 0x03) continue;
    if (op->second[0] != 0x05) return "none";
    const auto c = record.find("compression");
    return c == record.end() ? "unknown" : c->second;
  }
}

std::unique_ptr<BagSource> OpenRos1Bag(const std::string& path) {
  return std::make_unique<Ros1BagSource>(path);
}

}  // namespace slam2d::bag
