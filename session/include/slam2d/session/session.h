// SPDX-License-Identifier: MIT
// What a mapping run leaves for later runs: its keyframes with their scans, the keyframe
// graph, the configuration that made it and the laser it was made with.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose_graph.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// The format version this build writes (and the newest it reads). docs/session.md.
inline constexpr std::uint32_t kSessionFormatVersion = 1;

/// The laser a session was mapped with: a log localised in it must have the same.
struct LaserGeometry {
  std::uint32_t beams = 0;
  double angle_min = 0.0;        ///< rad, bearing of beam 0
  double angle_increment = 0.0;  ///< rad
  double max_range = 0.0;        ///< m, the log's "no return" range (0 = unknown)

  bool operator==(const LaserGeometry&) const = default;
};

/// The geometry of `scan`.
LaserGeometry GeometryOf(const LaserScan& scan);
/// Empty when `log` (a scan's geometry) matches `session` (beam count exactly, angles within
/// 1e-6 rad, max range within 1 cm where both are known); else what differs, in words.
std::string GeometryMismatch(const LaserGeometry& session, const LaserGeometry& log);

/// One keyframe as the mapping run left it (map frame: its first keyframe's).
struct SessionKeyframe {
  NodeId id;
  std::size_t scan_index = 0;  ///< of its scan in the mapped log
  double timestamp = 0.0;      ///< s, its scan's
  Pose2 pose;                  ///< T_map_keyframe, optimised
  double path_distance = 0.0;  ///< m travelled up to it
  PointCloud2 points;          ///< robot frame, preprocessed (loop closure's and the map's)
  PointCloud2 moved_points;    ///< robot frame: its points that earlier keyframes saw through
  RangeView view;              ///< its beams (the free-space and dynamic checks')
  /// Covariance of the chain edge into it (its frame; zero for the first keyframe).
  Eigen::Matrix3d edge_cov = Eigen::Matrix3d::Zero();
};

/// A saved session. Loop closure rebuilds its grids from the keyframes' points and poses with
/// the configuration's likelihood-grid options, so the grids themselves are not stored.
struct Session {
  std::uint32_t version = kSessionFormatVersion;
  LaserGeometry laser;
  std::string config_yaml;  ///< the configuration as `slam2d run --print-config` prints it
  std::vector<SessionKeyframe> keyframes;  ///< in the order made (node id = index)
  std::vector<Edge> edges;                 ///< every edge of the graph, with its information
  std::vector<NodeId> fixed;               ///< nodes held fixed (the first keyframe)
};

/// The keyframes' points (without moved points) in the map frame, in keyframe order.
PointCloud2 SessionMapPoints(const Session& session);

}  // namespace slam2d
