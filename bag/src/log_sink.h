// SPDX-License-Identifier: MIT
// Where the converter sends a log's records: a bag (through BagWriter) or a CARMEN text log.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>

#include "bag_writer.h"
#include "slam2d/core/carmen.h"

namespace slam2d::bag {

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  /// Each returns false when the output has no place for the record (it is then left out).
  virtual bool Scan(const LaserScan& scan) = 0;
  virtual bool Odometry(const OdometryRecord& odom) = 0;
  virtual bool Param(const ParamRecord& param) = 0;
  virtual void Close() = 0;
};

/// What a bag sink wrote, for rosbag2's metadata.yaml.
struct BagCounts {
  std::map<std::string, std::size_t> messages;  ///< per topic
  RosTime first, last;                          ///< record times
};

/// The messages of each scan, through `writer`; `counts` (if not null) follows what it wrote.
/// The scans of the first scan's laser are written; another laser's are left out (one laser
/// per bag). `name` is the output's name, for errors.
std::unique_ptr<RecordSink> MakeBagSink(std::unique_ptr<BagWriter> writer, const std::string& name,
                                        BagCounts* counts);

/// A CARMEN log in `file` (gzipped when `gzip`): FLASER for a 180-degree front scanner with no
/// offset but robot_frontlaser_offset, else ROBOTLASER1; ODOM and PARAM as they are.
std::unique_ptr<RecordSink> MakeCarmenSink(const std::string& file, const std::string& name,
                                           bool gzip, const std::string& source);

/// The ROS time of a log's timestamp: the digits of its shortest decimal form (to the
/// nanosecond), so that ToSeconds gives the timestamp back for microsecond logs.
RosTime StampFromSeconds(double t, const std::string& name);

/// A planar pose as a Transform3 whose quaternion (0, 0, z, w) is nudged by a few ulps to the
/// one whose yaw 2 atan2(z, w) is the pose's heading exactly.
Transform3 PlanarTransform(double x, double y, double theta);

}  // namespace slam2d::bag
