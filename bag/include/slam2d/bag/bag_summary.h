// SPDX-License-Identifier: MIT
// What a ROS bag holds, for `slam2d info`: topics, types, counts, rates, frames, the tf tree.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slam2d/bag/log_reader.h"

namespace slam2d {

struct BagTopicSummary {
  std::string topic, type;
  std::size_t count = 0;
  double first_s = 0.0, last_s = 0.0;  ///< record times
  double rate_hz = 0.0;                ///< (count - 1) / (last - first); 0 below two messages
  std::string frame;  ///< LaserScan: header.frame_id; Odometry: "frame_id -> child_frame_id"
};

struct BagTfEdge {
  std::string parent, child;
  bool moving = false;  ///< on /tf (or an odometry topic), not /tf_static
  std::size_t samples = 0;
};

struct BagSummary {
  LogFormat format = LogFormat::kRos1Bag;
  std::vector<BagTopicSummary> topics;
  std::vector<BagTfEdge> tf_edges;  ///< /tf and /tf_static, by child frame
  std::size_t tf_conflicts = 0;     ///< transforms naming a second parent for a frame
};

/// Reads the bag's index, its tf messages and the first message of each scan and odometry
/// topic. Throws Error naming the file when it cannot be read.
BagSummary SummarizeBag(const std::string& path);

/// The tf tree as indented text, one frame per line ("odom\n  base_link (moving, 4020)\n...").
std::string FormatTfTree(const std::vector<BagTfEdge>& edges);

}  // namespace slam2d
