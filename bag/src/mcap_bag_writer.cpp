// SPDX-License-Identifier: MIT
// MCAP bags as rosbag2 writes them: profile "ros2", CDR messages, ros2msg schemas (the message
// definition, then each dependency after a line of '=' and "MSG: <type>").
#include <cerrno>
#include <cstring>
#include <fstream>

#include "bag_writer.h"
#include "cdr_writer.h"
#include "mcap_writer.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

const char* const kSep =
    "\n================================================================================\nMSG: ";
const std::string kTime = "builtin_interfaces/Time\nint32 sec\nuint32 nanosec";
const std::string kHeader = "std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id";
const std::string kVector3 = "geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z";
const std::string kPoint = "geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z";
const std::string kQuaternion =
    "geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1";

std::string Definition(const std::string& main, std::initializer_list<std::string> deps) {
  std::string s = main;
  for (const std::string& d : deps) s += kSep + d;
  return s;
}

std::string LaserScanDefinition() {
  return Definition(
      "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
      "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
      "float32[] ranges\nfloat32[] intensities",
      {kHeader, kTime});
}

std::string OdometryDefinition() {
  return Definition(
      "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
      "geometry_msgs/TwistWithCovariance twist",
      {kHeader, kTime,
       "geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance",
       "geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
       kPoint, kQuaternion,
       "geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance",
       "geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
       kVector3});
}

std::string TfDefinition() {
  return Definition(
      "geometry_msgs/TransformStamped[] transforms",
      {"geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
       "geometry_msgs/Transform transform",
       kHeader, kTime,
       "geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\n"
       "geometry_msgs/Quaternion rotation",
       kVector3, kQuaternion});
}

std::uint64_t Nanos(RosTime t) {
  return static_cast<std::uint64_t>(t.sec) * 1000000000ull + t.nsec;
}

class McapBagWriter final : public BagWriter {
 public:
  McapBagWriter(const std::string& file, const std::string& name, const std::string& compression)
      : name_(name), out_(file, std::ios::binary | std::ios::trunc) {
    if (!out_) throw Error("cannot write " + name + ": " + std::strerror(errno));
    const std::string c = compression == "none" ? "" : compression;
    if (c != "" && c != "lz4" && c != "zstd") {
      throw Error(name + ": unknown compression '" + compression +
                  "' for an MCAP file (none, lz4 or zstd)");
    }
    mcap_ = std::make_unique<McapWriter>(out_, c, "ros2");
    const std::uint16_t scan =
        mcap_->AddSchema("sensor_msgs/msg/LaserScan", "ros2msg", LaserScanDefinition());
    const std::uint16_t odom =
        mcap_->AddSchema("nav_msgs/msg/Odometry", "ros2msg", OdometryDefinition());
    const std::uint16_t tf = mcap_->AddSchema("tf2_msgs/msg/TFMessage", "ros2msg", TfDefinition());
    scan_ = mcap_->AddChannel(kScanTopic, scan, "cdr");
    odom_ = mcap_->AddChannel(kOdomTopic, odom, "cdr");
    tf_ = mcap_->AddChannel(kTfTopic, tf, "cdr");
    tf_static_ = mcap_->AddChannel(kTfStaticTopic, tf, "cdr");
  }

  void WriteScan(const ScanMessage& s, RosTime record) override {
    Add(scan_, record, EncodeLaserScan(s));
  }
  void WriteOdometry(const OdometryMessage& o, RosTime record) override {
    Add(odom_, record, EncodeOdometry(o));
  }
  void WriteTf(const std::vector<TransformMessage>& t, bool is_static, RosTime record) override {
    Add(is_static ? tf_static_ : tf_, record, EncodeTfMessage(t));
  }
  void Close() override {
    mcap_->Finish();
    out_.flush();
    if (!out_) throw Error("cannot write " + name_ + ": write failed (disk full?)");
    out_.close();
  }

 private:
  void Add(std::uint16_t channel, RosTime record, const std::string& payload) {
    if (record.sec < 0) {
      throw Error(name_ + ": time " + std::to_string(record.sec) +
                  " s is before 1970, which MCAP's unsigned nanoseconds cannot hold");
    }
    mcap_->AddMessage(channel, Nanos(record), Nanos(record), payload);
    if (!out_) throw Error("cannot write " + name_ + ": write failed (disk full?)");
  }

  std::string name_;
  std::ofstream out_;
  std::unique_ptr<McapWriter> mcap_;
  std::uint16_t scan_ = 0, odom_ = 0, tf_ = 0, tf_static_ = 0;
};

}  // namespace

std::unique_ptr<BagWriter> CreateMcapBagWriter(const std::string& file, const std::string& name,
                                               const std::string& compression) {
  return std::make_unique<McapBagWriter>(file, name, compression);
}

}  // namespace slam2d::bag
