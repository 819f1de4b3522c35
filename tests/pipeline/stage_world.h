// SPDX-License-Identifier: MIT
// What the stage tests share: scans of the frontend tests' room world, and a graph of
// keyframes placed at chosen poses.
#pragma once

#include <vector>

#include "keyframe_graph.h"
#include "room_world.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d::pipeline {

/// A 360-beam scan of `world` from T_world_robot, with its odometry at `odometry`.
inline LaserScan RoomScan(const testing::World& world, const Pose2& T_world_robot,
                          const Pose2& odometry, double stamp) {
  LaserScan s = testing::RayCastScan(world, T_world_robot, testing::ScanSpec{});
  s.odometry = odometry;
  s.pose = odometry;
  s.timestamp = stamp;
  return s;
}

/// A keyframe made from a scan taken at `truth` and placed in the graph at `placed`.
inline KeyframeInput RoomKeyframe(const testing::World& world, const Pose2& truth,
                                  const Pose2& placed, std::size_t index, double path_distance,
                                  const PipelineConfig& config) {
  const LaserScan scan = RoomScan(world, truth, placed, static_cast<double>(index));
  KeyframeInput in;
  in.scan_index = index;
  in.timestamp = scan.timestamp;
  in.T_world = placed;
  in.points = Preprocess(scan, config.preprocess);
  in.view = MakeRangeView(scan, 1e9);
  in.path_distance = path_distance;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity() * 1e4;
  information(2, 2) = 1e5;
  in.match_information = information;
  return in;
}

}  // namespace slam2d::pipeline
