// SPDX-License-Identifier: MIT
// Converts a laser log between the formats slam2d reads: CARMEN text logs, ROS 1 bags, MCAP
// files and rosbag2 folders. A bag gets sensor_msgs/LaserScan on /scan (frame "laser"),
// nav_msgs/Odometry on /odom and tf2_msgs/TFMessage on /tf (odom -> base_link) at each scan's
// stamp, and base_link -> laser on /tf_static; stamps and headings are encoded so that reading
// the bag back gives the log's values exactly.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "slam2d/bag/log_reader.h"

namespace slam2d {

enum class ConvertFormat {
  kRos1Bag,  ///< OUT.bag, written with rosbag_storage
  kMcap,     ///< OUT.mcap
  kRosbag2,  ///< OUT/ (or --rosbag2): a folder with metadata.yaml and OUT_0.mcap
  kCarmen,   ///< OUT.clf, OUT.log, OUT.clf.gz or OUT.log.gz
};

std::string_view ToString(ConvertFormat format);

/// The format OUT's name asks for (`rosbag2`: a rosbag2 folder whatever the name). Throws
/// Error naming OUT when its extension is none of the above.
ConvertFormat OutputFormatFor(const std::string& out, bool rosbag2 = false);

struct ConvertOptions {
  /// Chunk compression: "none", "bz2" or "lz4" for ROS 1 bags, "none", "lz4" or "zstd" for MCAP
  /// (and rosbag2); empty = none.
  std::string compression;
  bool rosbag2 = false;  ///< write a rosbag2 folder whatever OUT's name
};

struct ConvertStats {
  ConvertFormat format = ConvertFormat::kCarmen;
  std::string output;              ///< the file or folder written
  std::size_t scans = 0;           ///< laser scans written
  std::size_t odometry = 0;        ///< ODOM records written (CARMEN output)
  std::size_t params = 0;          ///< PARAM records written (CARMEN output)
  std::size_t left_out = 0;        ///< records the output cannot hold (see notes)
  std::vector<std::string> notes;  ///< what was left out, and why
};

/// Reads `in` (any log LogReader reads) and writes it to `out`. The output appears only when
/// complete: it is written to a temporary beside it and renamed. Throws Error (ParseError for
/// a bad CARMEN line) naming the file and line or byte offset; then nothing is written.
ConvertStats ConvertLog(const std::string& in, const LogReadOptions& read, const std::string& out,
                        const ConvertOptions& options = {});

}  // namespace slam2d
