// SPDX-License-Identifier: MIT
// One reader for every laser log slam2d takes: CARMEN text logs and ROS bags. The file says
// which it is (magic bytes; a folder with metadata.yaml is a rosbag2), no flag needed.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "slam2d/bag/bag_read_options.h"
#include "slam2d/core/carmen.h"

namespace slam2d {

namespace bag {
class BagScanReader;
}

enum class LogFormat {
  kCarmen,   ///< CARMEN text log (.clf, .log, .gfs.log, optionally gzipped)
  kRos1Bag,  ///< ROS 1 bag, format 2.0 ("#ROSBAG V2.0")
  kMcap,     ///< MCAP ("\x89MCAP0\r\n"), as rosbag2 writes since ROS 2 Iron
  kSqlite,   ///< rosbag2's SQLite storage ("SQLite format 3\0", .db3), the default before Iron
};

std::string_view ToString(LogFormat format);

/// The format of `path` from its first bytes; a directory holding metadata.yaml is a rosbag2
/// bag of the storage its storage_identifier names (each file checked). Anything else is taken for a CARMEN log (its reader reports errors).
LogFormat DetectLogFormat(const std::string& path);

struct LogReadOptions {
  CarmenReadOptions carmen;
  BagReadOptions bag;
};

/// Streams a log's records. CARMEN logs give every record type (see CarmenReader; a bad line
/// throws ParseError and the reader goes on); bags give only the LaserScans of the scan topic,
/// placed as CARMEN's raw logs place them: pose = odometry = the odometry at the scan's stamp
/// (odom -> base), sensor_offset = base -> laser. Bag errors throw Error naming the file.
class LogReader {
 public:
  explicit LogReader(const std::string& path, const LogReadOptions& options = {});
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  /// The next record, or nullopt at the end of the log.
  std::optional<CarmenRecord> Next();

  LogFormat format() const { return format_; }
  const std::string& path() const { return path_; }
  /// The CARMEN reader (nullptr for a bag).
  const CarmenReader* carmen() const { return carmen_.get(); }
  /// Messages on the scan topic (bags), 0 for a CARMEN log.
  std::size_t scanMessages() const;
  /// Scans a bag reader skipped (no pose at their stamp, or ranges not matching the angles)
  /// and the first few reasons.
  std::size_t skippedScans() const;
  std::vector<std::string> warnings() const;
  /// The format as report.json names it: ToString(format()), but "rosbag2_mcap" for a
  /// rosbag2 folder of MCAP files.
  std::string formatName() const;
  /// A ROS 1 bag's chunk compression ("none", "bz2", "lz4"); empty for the other formats.
  std::string compression() const;
  /// The topics and frames a bag reader picked (odom_topic empty: odometry from tf); all
  /// empty for a CARMEN log.
  BagReadOptions chosen() const;
  /// For bags: "scan topic /scan, odometry /odom (odom -> base_link)".
  std::string description() const;

 private:
  std::string path_;
  LogFormat format_;
  std::unique_ptr<CarmenReader> carmen_;
  std::unique_ptr<bag::BagScanReader> bag_;
};

}  // namespace slam2d
