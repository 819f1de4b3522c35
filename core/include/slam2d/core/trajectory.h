// SPDX-License-Identifier: MIT
// A timestamped trajectory and its TUM text format.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d {

struct StampedPose {
  double timestamp = 0.0;  ///< s
  Pose2 pose;              ///< T_world_robot
};
using Trajectory = std::vector<StampedPose>;

/// Reads a TUM trajectory (`stamp x y z qx qy qz qw`, '#' comments); the heading is the yaw
/// of the quaternion, z/roll/pitch are ignored. Throws ParseError on bad lines.
Trajectory ReadTum(const std::string& path);
/// Writes a TUM trajectory atomically (temporary file, then rename), stamps with 6 decimals.
void WriteTum(const std::string& path, const Trajectory& trajectory);

/// Pose at `t`: an exact stamp match, else linear/shortest-arc interpolation between the
/// neighbouring stamps. Expects stamps sorted ascending; nullopt outside [front, back] or when
/// the gap between neighbours exceeds `max_gap` seconds.
std::optional<Pose2> PoseAt(const Trajectory& sorted, double t, double max_gap = 1e9);

}  // namespace slam2d
